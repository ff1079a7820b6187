#!/usr/bin/env bash
# scripts/reproduce-dynamics cannot rot: a reduced run (--quick: 2 seeds, 20 and 100 rounds) writes the
# data, the figure and the block of a copy of docs/dynamics.md; the committed block is what the committed
# data in docs/dynamics/data render to; rounds.py refuses a run that has no rounds, in one line.
# Usage: reproduce_dynamics_test.sh BUILD/uavsim SOURCE_DIR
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
for row in "double-q, frozen" "double-q, online with replanning" "optimal, rebuilt for each round's priorities"; do
  [[ $(grep -c "^| $row | " "$md") -ge 1 ]] || fail "dynamics.md: no row '$row'"
done
grep -q 'over 100 rounds with drains 12 times slower' "$md" || fail "dynamics.md: no long mission"
[[ $(md5sum <"$source_dir/docs/dynamics.md") == "$doc_before" ]] || fail "a run into another --out changed docs/dynamics.md"

# The committed block is what its committed data render to.
(cd "$source_dir/scripts/plots" && /usr/bin/python3 dynamics.py render --results "$source_dir/docs/dynamics" \
  --doc "$source_dir/docs/dynamics.md" --check) || fail "docs/dynamics.md is out of date with docs/dynamics/data"

# rounds.py on a run without rounds: one line naming the file, no figure.
"$uavsim" --training.episodes=0 --policy=greedy --output="$work/episodes" >/dev/null || fail "an episodes run exited $?"
err=$("$source_dir/scripts/plots/rounds.py" --run "G=$work/episodes:greedy" --out "$work/fig" 2>&1)
[[ $? -ne 0 && $(wc -l <<<"$err") -eq 1 && $err == *"$work/episodes/rounds.csv: no such file"* ]] ||
  fail "rounds.py on an episodes run: $err"
[[ ! -e "$work/fig.png" ]] || fail "rounds.py wrote a figure for a run without rounds"
err=$("$source_dir/scripts/plots/rounds.py" --run "G=$work/out/data:greedy" --out "$work/fig" 2>&1)
[[ $? -ne 0 && $err == *"no such file"* ]] || fail "rounds.py on a directory without rounds.csv: $err"

finish "dynamics reproduction"
