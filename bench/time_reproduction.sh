#!/usr/bin/env bash
# Times what the paper's reproduction runs, as plain uavsim runs: for each of 10 seeds, scenario 1 with
# greedy and double-q, and scenario 2 with greedy and double-q under each of the three weight sets
# (DQL1 w1 = 30000, DQL2 w2 = 750, DQL3 w3 = 100); 8000 training episodes each (40 runs). Serially, then
# through GNU parallel on every core, for each training engine. Prints a markdown table.
# Usage: time_reproduction.sh BUILD/uavsim WORK_DIR
set -euo pipefail
uavsim=$1
work=$2
here=$(cd "$(dirname "$0")/.." && pwd)
rm -rf "$work"
mkdir -p "$work"
jobs=$(nproc)
elapsed() { awk -v a="$1" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.2f", b - a }'; }

echo "| training engine | runs | serial, wall s | GNU parallel --jobs $jobs, wall s |"
echo "|---|---:|---:|---:|"
for engine in simulation model; do
  for mode in serial parallel; do
    commands=$work/$engine-$mode.txt
    for seed in 1 2 3 4 5 6 7 8 9 10; do
      for run in "s1 paper-scenario1.ini" "dql1 paper-scenario2.ini --revenue.w1=30000" \
                 "dql2 paper-scenario2.ini --revenue.w2=750" "dql3 paper-scenario2.ini --revenue.w3=100"; do
        read -r name file weights <<<"$run"
        echo "$uavsim $here/scenarios/$file ${weights:-} --seed=$seed --policy=greedy,double-q" \
             "--training.engine=$engine --output=$work/$engine-$mode/$name-$seed"
      done
    done > "$commands"
    start=$EPOCHREALTIME
    if [[ $mode == serial ]]; then
      bash -e "$commands" > /dev/null
      serial=$(elapsed "$start")
    else
      parallel --jobs "$jobs" --halt now,fail=1 < "$commands" > /dev/null
      par=$(elapsed "$start")
    fi
  done
  printf '| %s | %d | %s | %s |\n' "$engine" "$(wc -l < "$commands")" "$serial" "$par"
done
