#!/usr/bin/env bash
# scripts/reproduce-radio --quick into a temporary directory: it writes its data and the block of
# docs/radio.md, leaves the committed docs/radio.md alone, and its rows are the committed data's rows for the
# same runs (docs/radio/data, written by a full run): the committed numbers come from runs. It also checks
# the trade-off the page reports: with megabytes a node, collecting in flight saves energy.
# Usage: reproduce_radio_test.sh BUILD/uavsim SOURCE_DIR
set -uo pipefail
uavsim=$1
source_dir=$2
source "$(dirname "$0")/test_support.sh"

before=$(sha256sum "$source_dir/docs/radio.md")
/usr/bin/python3 "$source_dir/scripts/reproduce-radio" --quick --jobs=2 --uavsim="$uavsim" --out="$work/out" \
  --work="$work/runs" >/dev/null || fail "scripts/reproduce-radio --quick exited $?"
[[ $(sha256sum "$source_dir/docs/radio.md") == "$before" ]] || fail "a run into another directory rewrote docs/radio.md"
grep -q '| 5 | ils |' "$work/out/radio.md" || fail "radio.md's block has no in-flight row"
/usr/bin/python3 - "$work/out/data" "$source_dir/docs/radio/data" <<'PY' || fail "the quick run's rows differ from docs/radio/data"
import csv, sys
quick, committed = sys.argv[1], sys.argv[2]
def rows(d, f):
    return list(csv.DictReader(open(f"{d}/{f}")))
for f, key in (("in_flight.csv", ("field_seed", "data_mb", "in_flight_range_m", "policy")),
               ("random_channel.csv", ("field_seed", "channel_seed", "policy")),
               ("fleet_channels.csv", ("field_seed", "channels"))):
    full = {tuple(r[k] for k in key): r for r in rows(committed, f)}
    shared = 0
    for r in rows(quick, f):
        k = tuple(r[x] for x in key)
        if k in full:
            assert r == full[k], (f, r, full[k])
            shared += 1
    assert shared > 0, f"{f}: no row in common"
# With 5 MB a node or more, collecting in flight costs less energy on average over the fields, for each
# policy (a hover of 5 MB lasts some 2 s at 18 Mbit/s, and 20 s of flight within 100 m can carry it all).
flight = rows(committed, "in_flight.csv")
for policy in ("greedy", "ils"):
    for mb in sorted({r["data_mb"] for r in flight if float(r["data_mb"]) >= 5}):
        energy = {rm: [float(r["energy_j"]) for r in flight if r["policy"] == policy and r["data_mb"] == mb and
                       r["in_flight_range_m"] == rm] for rm in ("0", "100")}
        assert sum(energy["100"]) < sum(energy["0"]), (policy, mb, energy)
PY
finish reproduce_radio
