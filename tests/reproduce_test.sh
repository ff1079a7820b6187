#!/usr/bin/env bash
# scripts/reproduce-paper cannot rot: a reduced reproduction (--quick: 3 seeds, 1000 episodes) writes every
# figure and the table, and the committed docs/results/results.md and README's results block are what
# the committed data in docs/results/data render to.
# Usage: reproduce_test.sh BUILD/uavsim SOURCE_DIR
set -uo pipefail
uavsim=$1
source_dir=$2
source "$(dirname "$0")/test_support.sh"

readme_before=$(md5sum <"$source_dir/README.md")
"$source_dir/scripts/reproduce-paper" --quick --jobs=2 --uavsim="$uavsim" --out="$work/results" --work="$work/runs" \
  2>"$work/err.txt" || fail "reproduce-paper --quick exited $?: $(cat "$work/err.txt")"
for f in fig2-learning-curves fig3-trajectories-scenario1 fig4-trajectories-scenario2 fig5-delay-energy; do
  [[ $(head -c 8 "$work/results/$f.png" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || fail "$f.png is not a PNG"
  grep -q '<svg' "$work/results/$f.svg" || fail "$f.svg is not an SVG"
done
for f in scenario1-runs.csv scenario1-summary.csv scenario2-runs.csv scenario2-summary.csv random-runs.csv \
  scenario1-learning.csv scenario1-layout.csv scenario2-layout.csv; do
  [[ -s "$work/results/data/$f" ]] || fail "data/$f missing"
done
md=$work/results/results.md
grep -q 'mean over 3 seeds' "$md" || fail "results.md: not over 3 seeds"
grep -q 'double-q trained for 1000 episodes' "$md" || fail "results.md: episodes"
grep -q '^| DQL1 | .* | 33.5 | ' "$md" || fail "results.md: no DQL1 row with the paper's energy"
grep -q '^| shortest tour | ' "$md" || fail "results.md: no shortest tour row"
[[ $(grep -o -e "\*\*holds\*\*" -e "\*\*does not hold\*\*" "$md" | wc -l) -ge 9 ]] || fail "results.md: claims not checked"
[[ $(md5sum <"$source_dir/README.md") == "$readme_before" ]] || fail "a reproduction into another --out changed README.md"

# The committed results are what their committed data render to.
(cd "$source_dir/scripts/plots" && /usr/bin/python3 paper.py render --results "$source_dir/docs/results" \
  --readme "$source_dir/README.md" --check) || fail "docs/results/results.md or README.md is out of date"

finish reproduction
