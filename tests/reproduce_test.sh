#!/usr/bin/env bash
# The committed reproduction of the paper is what uavsim gives: scripts/reproduce-paper runs again, in
# full (10 seeds, 8000 episodes, 10 random layouts; about 30 s on 2 cores), into a temporary directory,
# and every file of its data is compared with docs/results/data (tests/compare_data.py):
# - greedy, optimal (the shortest tour of scenario 2, the optimum of the random layouts), the generated
#   layouts and the scenarios' layouts: exactly, as text (numbers are written in shortest round-trip form);
#   only the path of a generated layout in the `scenario` column is normalised;
# - double-q's rows and scenario 1's learning-curve crossovers: the same service order and every number
#   within a relative 1e-6 of the committed one, on the same seeds. On one build the runs are
#   deterministic and agree exactly; the tolerance leaves room for another compiler's or libm's last digits,
#   not for a change in what is learned (a different order, or a number off in its sixth digit, fails).
# Then the figures and tables of the rerun exist, and the committed docs/results/results.md and README's
# results block are what the committed data render to (paper.py render --check).
# Usage: reproduce_test.sh BUILD/uavsim SOURCE_DIR
set -uo pipefail
uavsim=$1
source_dir=$2
source "$(dirname "$0")/test_support.sh"

readme_before=$(md5sum <"$source_dir/README.md")
"$source_dir/scripts/reproduce-paper" --jobs=2 --uavsim="$uavsim" --out="$work/results" --work="$work/runs" \
  2>"$work/err.txt" || fail "reproduce-paper exited $?: $(cat "$work/err.txt")"
for f in fig2-learning-curves fig3-trajectories-scenario1 fig4-trajectories-scenario2 fig5-delay-energy; do
  [[ $(head -c 8 "$work/results/$f.png" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || fail "$f.png is not a PNG"
  grep -q '<svg' "$work/results/$f.svg" || fail "$f.svg is not an SVG"
done
[[ $(grep -o -e "\*\*holds\*\*" -e "\*\*does not hold\*\*" "$work/results/results.md" | wc -l) -ge 9 ]] ||
  fail "results.md: claims not checked"
[[ $(md5sum <"$source_dir/README.md") == "$readme_before" ]] || fail "a reproduction into another --out changed README.md"

# The rerun's data against the committed data: every file the committed reproduction holds.
committed=$source_dir/docs/results/data
files=$(cd "$committed" && find . -type f | sed 's|^\./||' | sort)
[[ -n $files ]] || fail "no committed data in $committed"
# shellcheck disable=SC2086
/usr/bin/python3 "$source_dir/tests/compare_data.py" "$committed" "$work/results/data" $files \
  --learners=double-q --learner-files=scenario1-learning.csv --rel-tol=1e-6 >"$work/compare.txt" &&
  cat "$work/compare.txt" || fail "the rerun differs from docs/results/data: $(cat "$work/compare.txt")"
rerun_files=$(cd "$work/results/data" && find . -type f | sed 's|^\./||' | sort)
[[ $rerun_files == "$files" ]] || fail "the rerun wrote other files than docs/results/data holds: $rerun_files"

# The committed results are what their committed data render to.
(cd "$source_dir/scripts/plots" && /usr/bin/python3 paper.py render --results "$source_dir/docs/results" \
  --readme "$source_dir/README.md" --check) || fail "docs/results/results.md or README.md is out of date"

finish reproduction
