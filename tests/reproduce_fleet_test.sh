#!/usr/bin/env bash
# scripts/reproduce-fleet --quick into a temporary directory (a few seconds): it writes its data and the
# block of docs/fleet.md, leaves the committed docs/fleet.md alone, and its rows are the committed data's
# rows for the same runs (docs/fleet/data, written by a full run): the committed numbers come from runs.
# Usage: reproduce_fleet_test.sh BUILD/uavsim SOURCE_DIR
set -uo pipefail
uavsim=$1
source_dir=$2
source "$(dirname "$0")/test_support.sh"

before=$(sha256sum "$source_dir/docs/fleet.md")
/usr/bin/python3 "$source_dir/scripts/reproduce-fleet" --quick --jobs=2 --uavsim="$uavsim" --out="$work/out" \
  --work="$work/runs" >/dev/null || fail "scripts/reproduce-fleet --quick exited $?"
[[ $(sha256sum "$source_dir/docs/fleet.md") == "$before" ]] || fail "a run into another directory rewrote docs/fleet.md"
grep -q '| greedy | shared | 2 |' "$work/out/fleet.md" || fail "fleet.md's block has no fleet row"
/usr/bin/python3 - "$work/out/data" "$source_dir/docs/fleet/data" <<'PY' || fail "the quick run's rows differ from docs/fleet/data"
import csv, sys
quick, committed = sys.argv[1], sys.argv[2]
def rows(d, f):
    return list(csv.DictReader(open(f"{d}/{f}")))
# Every run of the quick study that the full one also made gives the same row, to the byte.
for f, key in (("fleet.csv", ("nodes", "field_seed", "uavs", "mode", "policy")), ("a2g_rate.csv", ("environment", "altitude_m")),
               ("range.csv", ("uavs", "range_m"))):
    full = {tuple(r[k] for k in key): r for r in rows(committed, f)}
    shared = 0
    for r in rows(quick, f):
        k = tuple(r[x] for x in key)
        if k in full:
            assert r == full[k], (f, r, full[k])
            shared += 1
    assert shared > 0, f"{f}: no row in common"
# The rate the runs report is the formula's.
for r in rows(committed, "a2g_rate.csv"):
    assert abs(float(r["rate_below_bps"]) - float(r["formula_bps"])) <= 1e-9 * float(r["formula_bps"]), r
PY
finish reproduce_fleet
