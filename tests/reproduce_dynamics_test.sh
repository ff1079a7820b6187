#!/usr/bin/env bash
# scripts/reproduce-dynamics cannot rot, and its committed data is what uavsim gives:
# - a reduced run (--quick: 2 seeds, 20 and 100 rounds) writes the data, the figure and the block of a copy
#   of docs/dynamics.md; the committed block is what the committed data in docs/dynamics/data render to;
# - the sweep's own cases run again with --cases (the script's command lines), and their rows are compared
#   with docs/dynamics/data (tests/compare_data.py): greedy and the optimum of the fault-free plan over all
#   10 seeds, runs.csv, summary.csv and their rounds, exactly as text; the learners (double-q frozen, from the
#   rounds alone, with 2000 and 8000 replanning episodes; q-learning) on seeds 1-2 of the 150-round mission,
#   and the 2000-round mission's frozen and rounds-only double-q on seed 1, with the same service counts and
#   every number within a relative 1e-6 (deterministic on one build; the tolerance is for another compiler's
#   last digits). Not rerun: long-replanning (about 10 s a seed), and the learners' other seeds.
# - rounds.py refuses a run that has no rounds, in one line.
set -uo pipefail
uavsim=$1
source_dir=$2
source "$(dirname "$0")/test_support.sh"

doc_before=$(md5sum <"$source_dir/docs/dynamics.md")
"$source_dir/scripts/reproduce-dynamics" --quick --jobs=2 --uavsim="$uavsim" --out="$work/out" --work="$work/runs" \
  2>"$work/err.txt" || fail "reproduce-dynamics --quick exited $?: $(cat "$work/err.txt")"
[[ $(head -c 8 "$work/out/rounds.png" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || fail "rounds.png is not a PNG"
grep -q '<svg' "$work/out/rounds.svg" || fail "rounds.svg is not an SVG"
for f in runs.csv summary.csv cases.csv rounds-frozen.csv rounds-replanning.csv rounds-greedy.csv; do
  [[ -s "$work/out/data/$f" ]] || fail "data/$f missing"
done
[[ $(wc -l <"$work/out/data/rounds-frozen.csv") -eq 21 ]] ||
  fail "rounds-frozen.csv: expected a header and 20 rounds"
md=$work/out/dynamics.md
grep -q '^Mean over 2 seeds (1-2)' "$md" || fail "dynamics.md: not over 2 seeds"
for row in "double-q, frozen" "double-q, online with replanning" "optimal: each round's fault-free plan, solved exactly"; do
  [[ $(grep -c "^| $row | " "$md") -ge 1 ]] || fail "dynamics.md: no row '$row'"
done
grep -q 'over 100 rounds with drains 12 times slower' "$md" || fail "dynamics.md: no long mission"
[[ $(md5sum <"$source_dir/docs/dynamics.md") == "$doc_before" ]] || fail "a run into another --out changed docs/dynamics.md"

# The committed block is what its committed data render to.
(cd "$source_dir/scripts/plots" && /usr/bin/python3 dynamics.py render --results "$source_dir/docs/dynamics" \
  --doc "$source_dir/docs/dynamics.md" --check) || fail "docs/dynamics.md is out of date with docs/dynamics/data"

# The committed data against reruns of the same cases on the same seeds.
committed=$source_dir/docs/dynamics/data
rerun() {  # NAME SEEDS CASES: scripts/reproduce-dynamics --cases into $work/NAME
  "$source_dir/scripts/reproduce-dynamics" --jobs=2 --uavsim="$uavsim" --seeds="$2" --cases="$3" --out="$work/$1" \
    --work="$work/$1-runs" 2>"$work/$1-err.txt" || fail "reproduce-dynamics --cases=$3 exited $?: $(cat "$work/$1-err.txt")"
}
compare() {  # NAME FILE...: the rerun NAME's data against the committed data
  local name=$1
  shift
  /usr/bin/python3 "$source_dir/tests/compare_data.py" "$committed" "$work/$name/data" "$@" --subset \
    --learners=double-q,q-learning --rel-tol=1e-6 >"$work/$name-compare.txt" &&
    echo "$name: $(tail -1 "$work/$name-compare.txt")" ||
    fail "the rerun of $name differs from docs/dynamics/data: $(cat "$work/$name-compare.txt")"
}
rerun deterministic 10 greedy,optimal
compare deterministic runs.csv summary.csv cases.csv rounds-greedy.csv rounds-optimal.csv
rerun learners 2 frozen,rounds-only,replanning,replanning-8000,q-learning
compare learners runs.csv cases.csv rounds-frozen.csv rounds-rounds-only.csv rounds-replanning.csv
rerun long 1 long-frozen,long-rounds-only
compare long runs.csv cases.csv
[[ $(grep -c ',greedy,\|,optimal,' "$work/deterministic/data/runs.csv") -eq 20 ]] ||
  fail "the deterministic rerun does not hold 10 seeds of greedy and of the optimum"

# rounds.py on a run without rounds: one line naming the file, no figure.
"$uavsim" --training.episodes=0 --policy=greedy --output="$work/episodes" >/dev/null || fail "an episodes run exited $?"
err=$("$source_dir/scripts/plots/rounds.py" --run "G=$work/episodes:greedy" --out "$work/fig" 2>&1)
[[ $? -ne 0 && $(wc -l <<<"$err") -eq 1 && $err == *"$work/episodes/rounds.csv: no such file"* ]] ||
  fail "rounds.py on an episodes run: $err"
[[ ! -e "$work/fig.png" ]] || fail "rounds.py wrote a figure for a run without rounds"
err=$("$source_dir/scripts/plots/rounds.py" --run "G=$work/out/data:greedy" --out "$work/fig" 2>&1)
[[ $? -ne 0 && $err == *"no such file"* ]] || fail "rounds.py on a directory without rounds.csv: $err"

finish "dynamics reproduction"
