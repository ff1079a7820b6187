#!/usr/bin/env bash
# docs/scaling.md is what uavsim gives: scripts/reproduce-scaling runs reduced (--quick: the first layout of
# each placement at n = 10 and 20, one field of each size for 3 rounds) into a temporary directory with the
# shipped model, and
# - the layouts it generates are the committed ones (docs/scaling/data/layouts), byte for byte;
# - every row of its runs.csv (greedy, ddqn on two views and alone, ddqn's search at widths 4 and 16, ils,
#   double-q, optimal on those layouts) is the committed row of docs/scaling/data/runs.csv for the same layout and policy: the returns,
#   the reference and the gap within a relative 1e-9 (the runs are deterministic; the decision times are wall
#   clock and not compared);
# - its block renders, with the floors checked and the figures drawn;
# and the committed docs/scaling.md block is what the committed data render to (scaling.py render --check).
# Usage: reproduce_scaling_test.sh BUILD/uavsim SOURCE_DIR
set -uo pipefail
uavsim=$1
source_dir=$2
source "$(dirname "$0")/test_support.sh"

committed=$source_dir/docs/scaling
[[ -f $source_dir/models/ddqn.json ]] || fail "no shipped model models/ddqn.json"
"$source_dir/scripts/reproduce-scaling" --quick --jobs=2 --uavsim="$uavsim" --model="$source_dir/models/ddqn.json" \
  --work="$work/runs" --out="$work/results" 2>"$work/err.txt" || fail "reproduce-scaling exited $?: $(cat "$work/err.txt")"

for f in "$work"/results/data/layouts/n*.ini; do
  cmp -s "$f" "$committed/data/layouts/$(basename "$f")" || fail "layout $(basename "$f") differs from the committed one"
done
/usr/bin/python3 - "$committed/data/runs.csv" "$work/results/data/runs.csv" >"$work/compare.txt" 2>&1 <<'EOF' ||
import csv, sys
committed = {(r["nodes"], r["placement"], r["seed"], r["policy"]): r for r in csv.DictReader(open(sys.argv[1]))}
rerun = list(csv.DictReader(open(sys.argv[2])))
bad = []
for r in rerun:
    key = (r["nodes"], r["placement"], r["seed"], r["policy"])
    c = committed.get(key)
    if c is None:
        bad.append(f"{key}: not in the committed data")
        continue
    for column in ("discounted_return", "reference_return", "gap"):
        a, b = float(r[column]), float(c[column])
        if abs(a - b) > 1e-9 * max(1.0, abs(b)):
            bad.append(f"{key} {column}: rerun {a!r}, committed {b!r}")
    if r["reference"] != c["reference"]:
        bad.append(f"{key} reference: {r['reference']} against {c['reference']}")
if len(rerun) < 16:
    bad.append(f"only {len(rerun)} rows rerun")
print("\n".join(bad) if bad else f"{len(rerun)} rows agree")
sys.exit(1 if bad else 0)
EOF
  fail "the rerun differs from docs/scaling/data: $(cat "$work/compare.txt")"

block=$(sed -n '/scaling:begin/,/scaling:end/p' "$work/results/scaling.md")
grep -q "| ddqn (shipped model, 2 views) |" <<<"$block" || fail "the rerun's block has no ddqn row"
grep -q "| ddqn, search width 16 |" <<<"$block" || fail "the rerun's block has no row of ddqn's search"
grep -q "ddqn, search width 16, mean gap to the exact optimum at n = 20" <<<"$block" ||
  fail "the rerun's block checks no floor of ddqn's search"
[[ $(head -c 8 "$work/results/pareto.png" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || fail "pareto.png is not a PNG"
grep -q "Against the floors" <<<"$block" || fail "the rerun's block checks no floor"
for row in "| 50 | ddqn | 1 |" "| 50 | ils | 1 | 0.00%" "| 20 | double-q | 1 |" "| 20 | ddqn-single | 1 |"; do
  grep -qF "$row" <<<"$block" || fail "the rerun's rounds table has no row '$row'"
done
for f in gap training; do
  [[ $(head -c 8 "$work/results/$f.png" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || fail "$f.png is not a PNG"
done
(cd "$source_dir/scripts/plots" && /usr/bin/python3 scaling.py render --results "$committed" --doc "$source_dir/docs/scaling.md" \
  --check) >"$work/check.txt" 2>&1 || fail "docs/scaling.md is not what docs/scaling/data renders to: $(cat "$work/check.txt")"
finish "reproduce_scaling"
