#!/usr/bin/env bash
# A node given more data_bytes than its buffer_bytes (docs/dynamics.md): the run goes on, the first upload
# carries the buffer's worth, and stderr says once how much was lost at the start (not with --quiet).
# Usage: data_over_buffer_test.sh BUILD/uavsim
set -uo pipefail
uavsim=$1
source "$(dirname "$0")/test_support.sh"

# Node 1 over its 1 MiB buffer by 2000000 - 1048576 = 951424 bytes, node 2 at exactly 4096 (not over).
args=(--policy=greedy "--nodes.node=100 0 1 data_bytes=2000000" "--nodes.node=0 100 2 data_bytes=4096 buffer_bytes=4096")
"$uavsim" "${args[@]}" --output="$work/a" 2>"$work/err.txt" || fail "the run exited $?"
expected="uavsim: 1 node has data_bytes over buffer_bytes (node-1 2e+06 > 1048576): 951424 bytes are lost at the start (counted as lost)"
[[ $(cat "$work/err.txt") == "$expected" ]] || fail "stderr: '$(cat "$work/err.txt")', expected '$expected'"
/usr/bin/python3 - "$work/a/trajectory.csv" <<'PY' || fail "the uploads are not the buffers' worth"
import csv, sys
uploaded = {r["to"]: float(r["uploaded_bytes"]) for r in csv.DictReader(open(sys.argv[1]))}
assert uploaded == {"1": 1048576.0, "2": 4096.0}, uploaded
PY
"$uavsim" "${args[@]}" --quiet --output="$work/b" 2>"$work/err.txt" || fail "the quiet run exited $?"
[[ ! -s $work/err.txt ]] || fail "--quiet printed: $(cat "$work/err.txt")"
finish data_over_buffer
