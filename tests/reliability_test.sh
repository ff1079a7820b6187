#!/usr/bin/env bash
# The command at the edges (issue 27): outputs that are not regular files, output sets on a full disk,
# model files that overflow, errors that name the right key, interruption during a plan, the sweep's jobs.
# Usage: reliability_test.sh BUILD/uavsim SOURCE_DIR SECTION, SECTION one of files, full-disk, models,
# errors, interrupt, node-off, fleet, fleet-ils, sweep. full-disk exits 77 (skipped) where a tmpfs cannot be mounted.
set -uo pipefail
uavsim=$1
source_dir=$2
only=$3
section() { [[ $only == "$1" ]]; }
source "$(dirname "$0")/test_support.sh"
quick=(--training.episodes=200 --training.epsilon_hold=50 --training.epsilon_zero=150)
tiny=(--nodes=5-8 --ddqn.steps=600 --ddqn.validate_every=300 --ddqn.learning_starts=200 --ddqn.batch=16
      --ddqn.encoder_width=16 --ddqn.context_width=16 --ddqn.scorer_width=16 --uav.battery_j=1e12 --quiet)

if section files; then
# Outputs that exist and are not regular files are refused (exit 2, one line) and left as they were.
mkfifo "$work/fifo"
/usr/bin/python3 -c 'import socket, sys; socket.socket(socket.AF_UNIX).bind(sys.argv[1])' "$work/socket"
mkdir "$work/dir"
ln -s /dev/null "$work/to-null"
specials=("$work/fifo" "$work/socket" "$work/to-null")
if mknod "$work/char" c 1 3 2>/dev/null; then specials+=("$work/char"); fi  # a copy of /dev/null (root only)
for special in "${specials[@]}"; do
  before=$(stat -L -c %F "$special")
  expect_bad "exists and is a" "" "$uavsim" generate --nodes=5 --output="$special"
  expect_bad "exists and is a" "" "$uavsim" --policy=greedy --policy-out="$special"
  [[ $(stat -L -c %F "$special") == "$before" ]] || fail "$special became a $(stat -L -c %F "$special")"
done
[[ -L "$work/to-null" ]] || fail "the symbolic link to /dev/null was replaced"
expect_bad "$work/dir exists and is a directory" "" "$uavsim" generate --nodes=5 --output="$work/dir"
# A directory where one of a run's files goes: refused before the run, nothing written beside it.
mkdir -p "$work/run/summary.json"
expect_bad "$work/run/summary.json exists and is a directory" "$work/run/episodes.csv" "$uavsim" --policy=greedy \
  --output="$work/run"
mkdir -p "$work/train/checkpoints/best.json"
expect_bad "$work/train/checkpoints/best.json exists and is a directory" "$work/m.json" "$uavsim" train "${tiny[@]}" \
  --model-out="$work/m.json" --output="$work/train"
mkdir -p "$work/sweep/runs.csv"
expect_bad "$work/sweep/runs.csv exists and is a directory" "$work/sweep/sweep.json" "$uavsim" sweep --output="$work/sweep"
# train --model-out into a missing directory fails at once, before training (10 million steps would take hours).
start=$SECONDS
expect_bad "--model-out=$work/missing/m.json: the directory $work/missing does not exist" "$work/missing" \
  "$uavsim" train --nodes=5-8 --ddqn.steps=10000000 --model-out="$work/missing/m.json"
((SECONDS - start < 10)) || fail "train --model-out into a missing directory took $((SECONDS - start)) s"
expect_bad "--policy-out=$work/missing/p.json: the directory $work/missing does not exist" "$work/missing" \
  "$uavsim" --policy=greedy --policy-out="$work/missing/p.json"
# Where nothing can be created (/proc/x and /proc/self/x alike), exit 2 before the run.
for where in /proc/x /proc/self/x; do
  expect_bad "--output=$where: /proc" "" "$uavsim" --policy=greedy --output="$where"
done
[[ -z $(find "$work" -name '*.tmp-*') ]] || fail "temporary files left: $(find "$work" -name '*.tmp-*')"
fi

if section full-disk; then
# On a full disk (a small tmpfs) a run, a train and a sweep leave all of their output set or none of it.
disk=$work/disk
mkdir "$disk"
mount_disk() {  # SIZE_BYTES: a fresh tmpfs of that size at $disk
  umount "$disk" 2>/dev/null
  mount -t tmpfs -o size="$1" tmpfs "$disk"
}
if ! mount -t tmpfs -o size=1m tmpfs "$disk" 2>/dev/null; then
  echo "SKIP: cannot mount a tmpfs (needs root)"
  exit 77
fi
trap 'umount "$disk" 2>/dev/null; rm -rf "$work"' EXIT
pages() { echo $(( ($1 + 4095) / 4096 * 4096 )); }
size_of() { stat -c %s "$1"; }
# One-line error, exit 1, and no file of the set (nor a temporary) left under DIR.
expect_none() {  # WHAT DIR COMMAND...
  local what=$1 dir=$2
  shift 2
  local err status
  err=$("$@" 2>&1 >/dev/null)
  status=$?
  [[ $status -eq 1 ]] || fail "$what on a full disk exited $status, expected 1 ($err)"
  [[ $(wc -l <<<"$err") -eq 1 ]] || fail "$what: stderr is not one line: $err"
  grep -q "No space left on device" <<<"$err" || fail "$what: '$err' does not say the disk is full"
  local left
  left=$(cd "$dir" && find . -mindepth 1 | sort | tr '\n' ' ')
  [[ -z $left ]] || fail "$what left on the full disk: $left"
}

# A run: episodes.csv fits, trajectory.csv and summary.json do not.
run=("$uavsim" --policy=greedy,q-learning --training.episodes=2000 --training.epsilon_hold=100 --training.epsilon_zero=1500)
"${run[@]}" --output="$work/run" || fail "the run on a roomy disk exited $?"
room=$(pages "$(size_of "$work/run/episodes.csv")")
(( room < $(pages "$(size_of "$work/run/episodes.csv")") + $(pages "$(size_of "$work/run/trajectory.csv")") + $(pages "$(size_of "$work/run/summary.json")") )) ||
  fail "the test's disk would hold the whole run"
mount_disk $((room + 4096))
expect_none "uavsim" "$disk" "${run[@]}" --output="$disk/out"
# With the disk large enough the same run writes all of it.
mount_disk 1m
"${run[@]}" --output="$disk/out" || fail "the run on a large enough disk exited $?"
for f in episodes.csv trajectory.csv; do cmp -s "$work/run/$f" "$disk/out/$f" || fail "the run's $f differs on the tmpfs"; done
[[ -s "$disk/out/summary.json" ]] || fail "the run on a large enough disk wrote no summary.json"

# A train: training.csv and the checkpoints are written while it runs; the disk fills before the model.
"$uavsim" train "${tiny[@]}" --seed=3 --model-out="$work/m.json" --output="$work/train" || fail "train exited $?"
total=$(du -sb --apparent-size "$work/train" | cut -f1)
mount_disk "$(pages $(( total / 2 )))"
expect_none "uavsim train" "$disk" "$uavsim" train "${tiny[@]}" --seed=3 --model-out="$disk/m.json" --output="$disk/train"
# The model file is one of the set: a disk that holds the --output files but not the model leaves neither.
mount_disk "$(pages $(( total - $(size_of "$work/m.json") / 2 )))"
expect_none "uavsim train (the model last)" "$disk" "$uavsim" train "${tiny[@]}" --seed=3 --model-out="$disk/m.json" \
  --output="$disk/train"

# A sweep's gathered files: runs.csv and summary.csv together or not at all. The sweep runs on the tmpfs;
# then a filler leaves room for runs.csv alone, and --gather-only gathers again.
mount_disk 4m
sweep=("$uavsim" sweep --policy=greedy --seeds=1-2 --jobs=1 --quiet --output="$disk/sweep")
"${sweep[@]}" >/dev/null || fail "sweep exited $?"
gathered=$(pages "$(size_of "$disk/sweep/runs.csv")")
rm "$disk/sweep/runs.csv" "$disk/sweep/summary.csv"
avail=$(df -B1 --output=avail "$disk" | tail -1)
dd if=/dev/zero of="$disk/filler" bs=4096 count=$(( (avail - gathered) / 4096 )) 2>/dev/null
err=$("${sweep[@]}" --gather-only 2>&1 >/dev/null)
status=$?
[[ $status -eq 1 && $(wc -l <<<"$err") -eq 1 ]] || fail "sweep --gather-only on a full disk exited $status ($err)"
grep -q "No space left on device" <<<"$err" || fail "sweep: '$err' does not say the disk is full"
[[ ! -e "$disk/sweep/runs.csv" && ! -e "$disk/sweep/summary.csv" ]] ||
  fail "sweep on a full disk left $(ls "$disk/sweep")"
[[ -z $(find "$disk" -name '*.tmp-*') ]] || fail "temporary files left: $(find "$disk" -name '*.tmp-*')"
rm "$disk/filler"
"${sweep[@]}" --gather-only >/dev/null || fail "sweep --gather-only with room exited $?"
[[ -s "$disk/sweep/runs.csv" && -s "$disk/sweep/summary.csv" ]] || fail "sweep with room gathered $(ls "$disk/sweep")"
fi

if section models; then
# A model whose parameters are all 1e38 (finite, but its forward pass overflows) is refused when loaded.
/usr/bin/python3 - "$source_dir/models/ddqn.json" "$work/huge.json" <<'PY'
import json, sys
model = json.load(open(sys.argv[1]))
model["parameters"] = " ".join(["1e38"] * model["parameter_count"])
json.dump(model, open(sys.argv[2], "w"))
PY
expect_bad "$work/huge.json: its network's output overflows" "" "$uavsim" "$source_dir/scenarios/paper-scenario1.ini" \
  --policy=ddqn --ddqn.model="$work/huge.json"
expect_bad "--init-model=$work/huge.json: its network's output overflows" "$work/m.json" "$uavsim" train --nodes=5-8 \
  --init-model="$work/huge.json" --model-out="$work/m.json"
# training.csv: no update before the first row (learning starts at step 200, the first row is at 100), so
# no loss: an empty field, not nan.
"$uavsim" train "${tiny[@]/--ddqn.validate_every=300/--ddqn.validate_every=100}" --model-out="$work/m.json" \
  --output="$work/train" 2>/dev/null ||
  fail "train exited $?"
/usr/bin/python3 - "$work/train/training.csv" <<'PY' || fail "training.csv's fields without a value"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert rows[0]["updates"] == "0" and rows[0]["loss"] == "" and rows[0]["margin_loss"] == "", rows[0]
assert all(r["loss"] != "" for r in rows if int(r["updates"]) > 0), rows
assert "nan" not in open(sys.argv[1]).read()
PY
# A truncated model: one short line naming where it ends; a directory: said so.
head -c 20000 "$source_dir/models/ddqn.json" >"$work/cut.json"
err=$("$uavsim" "$source_dir/scenarios/paper-scenario1.ini" --policy=ddqn --ddqn.model="$work/cut.json" 2>&1 >/dev/null)
[[ $? -eq 2 && ${#err} -lt 300 ]] || fail "a truncated model: ${#err} characters: ${err:0:300}"
grep -q "the file is cut short" <<<"$err" || fail "a truncated model: $err"
expect_bad "$work: is a directory, not a model file" "" "$uavsim" "$source_dir/scenarios/paper-scenario1.ini" \
  --policy=ddqn --ddqn.model="$work"
fi

if section errors; then
# Errors that name what is wrong.
expect_bad "fleet.base = '1e+308 1e+308': the distance from it to node-" "" "$uavsim" --fleet.uavs=2 \
  "--fleet.base=1e308 1e308" "--fleet.base=0 0"
expect_bad "uav.altitude_m = '1e+300': the a2g channel gives the node below a rate of 0 bit/s from this altitude" "" \
  "$uavsim" --radio.model=a2g --uav.altitude_m=1e300
expect_bad "--nodes=-1: must be MIN-MAX or N" "$work/m.json" "$uavsim" train --nodes=-1 --model-out="$work/m.json"
fi

if section interrupt; then
# SIGINT during a long plan: ils on 1000 nodes with no time limit stops within 2 s, exit 130, the run
# marked interrupted and no evaluation (its plan was cut short).
"$uavsim" generate --nodes=1000 --cells=auto --seed=1 --output="$work/n1000.ini" || fail "generate exited $?"
plan_interrupt() {  # DIR ARGS...: starts the run, signals it once it has planned for 1 s of CPU, checks it
  local dir=$1
  shift
  "$uavsim" "$work/n1000.ini" --policy=ils --ils.time_limit_s=0 --uav.battery_j=1e12 --quiet --output="$dir" "$@" \
    2>"$work/log" &
  local pid=$! tries=0
  # The plan is the only long work: once the process has used 1 s of CPU, it is planning.
  until (( $(awk '{print $14 + $15}' "/proc/$pid/stat" 2>/dev/null || echo 1000) >= 100 )); do
    [[ -e /proc/$pid ]] || break
    ((++tries < 1200)) || { kill -KILL "$pid"; fail "interrupt: the plan did not start"; return; }
    sleep 0.05
  done
  local start_ns
  start_ns=$(date +%s%N)
  kill -INT "$pid"
  wait "$pid"
  local status=$? took_ms=$((($(date +%s%N) - start_ns) / 1000000))
  [[ $status -eq 130 ]] || fail "SIGINT during ils $*: exit status $status ($(cat "$work/log"))"
  ((took_ms <= 2000)) || fail "SIGINT during ils $*: stopped after $took_ms ms"
  /usr/bin/python3 - "$dir/summary.json" <<'PY' || fail "SIGINT during ils $*: summary.json"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["interrupted"] is True
(run,) = s["runs"]
assert run["policy"] == "ils" and run["interrupted"] is True and run["evaluation"] is None, run
PY
}
plan_interrupt "$work/ils"
plan_interrupt "$work/ils-fleet" --fleet.uavs=2 --fleet.mode=shared
fi

if section node-off; then
# A node powered off (faults' node_off) neither drains its battery nor senses: node 3, off for the first 10 s
# of the mission, has generated 10 s x 800 bit/s = 1000 bytes less than node 1 at the same end; node 5,
# off throughout, none.
"$uavsim" --policy=greedy --mission.mode=rounds --mission.rounds=2 --nodes.generation_bps=800 \
  "--faults.node_off=3 0 10" "--faults.node_off=5 0 1e9" --output="$work/off" || fail "node_off run exited $?"
/usr/bin/python3 - "$work/off/summary.json" <<'PY' || fail "node_off: generation"
import json, sys
s = json.load(open(sys.argv[1]))
nodes = s["runs"][0]["nodes_at_end"]
g = [n["generated_bytes"] for n in nodes]
assert g[0] > 2000, g
assert abs(g[2] - (g[0] - 1000)) < 1e-6, g
assert g[4] == 0, g
PY
fi

if section fleet; then
# A fleet's records: the episodes counted once; the base the one UAV flew from; uploaded_bytes with the
# nodes collected in range, so that it sums to what the nodes delivered.
"$uavsim" --fleet.uavs=3 --policy=double-q --training.episodes=50 --output="$work/k3" || fail "fleet run exited $?"
/usr/bin/python3 - "$work/k3" <<'PY' || fail "a fleet's episodes"
import csv, json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
assert s["runs"][0]["episodes"] == 50, s["runs"][0]["episodes"]
rows = list(csv.DictReader(open(sys.argv[1] + "/episodes.csv")))
assert len(rows) == 150 and {r["uav"] for r in rows} == {"1", "2", "3"}, len(rows)
PY
"$uavsim" --policy=greedy "--fleet.base=100 50" --output="$work/based" || fail "one UAV with a base exited $?"
/usr/bin/python3 - "$work/based" <<'PY' || fail "one UAV's base"
import csv, json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
assert s["start_m"] == [100, 50], s["start_m"]
legs = list(csv.DictReader(open(sys.argv[1] + "/trajectory.csv")))
first = legs[0]
x, y = float(first["x"]), float(first["y"])
assert abs(float(first["distance_m"]) - ((x - 100) ** 2 + (y - 50) ** 2) ** 0.5) < 1e-6, first  # flown from the base
PY
"$uavsim" generate --nodes=50 --cells=auto --seed=5 --output="$work/n50.ini" || fail "generate exited $?"
"$uavsim" "$work/n50.ini" --policy=greedy --fleet.uavs=2 --radio.range_m=60 --nodes.data_bytes=10000 --output="$work/range" ||
  fail "a fleet with the shared medium exited $?"
/usr/bin/python3 - "$work/range" <<'PY' || fail "uploaded_bytes against the data delivered"
import csv, json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
legs = list(csv.DictReader(open(sys.argv[1] + "/trajectory.csv")))
assert any(l["in_range"] for l in legs), "no node collected in range: the check would show nothing"
uploaded = sum(float(l["uploaded_bytes"]) for l in legs)
nodes = s["runs"][0]["nodes_at_end"]
delivered = sum(n["delivered_bytes"] for n in nodes)
held = sum(n["initial_bytes"] + n["generated_bytes"] for n in nodes)
assert abs(uploaded - delivered) < 1e-6 * delivered, (uploaded, delivered)
assert abs(held - (delivered + sum(n["lost_bytes"] + n["buffered_bytes"] for n in nodes))) < 1e-6 * held
PY
# What the UAVs of a fleet have in common is held once: 16 UAVs on 2000 nodes (greedy, partition mode) peak
# at most 1.5x the memory of one UAV. Each UAV holding its own (n + 1) x n distances (32 MB at n = 2000),
# 16 of them took 6x. The peak of each run is its own process's (a fresh python's children).
"$uavsim" generate --nodes=2000 --cells=auto --seed=1 --output="$work/n2000.ini" || fail "generate exited $?"
peak_kb() {
  /usr/bin/python3 -c 'import resource, subprocess, sys
subprocess.run(sys.argv[1:], check=True, stdout=subprocess.DEVNULL)
print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)' "$uavsim" "$work/n2000.ini" --policy=greedy \
    --fleet.mode=partition --uav.battery_j=1e12 "$@"
}
if ldd "$uavsim" 2>/dev/null | grep -q libasan; then
  echo "reliability fleet: peak memory not compared under AddressSanitizer (its shadow memory and quarantine)"
else
  one=$(peak_kb --fleet.uavs=1) || fail "one UAV on 2000 nodes failed"
  sixteen=$(peak_kb --fleet.uavs=16) || fail "16 UAVs on 2000 nodes failed"
  ((sixteen * 2 <= one * 3)) || fail "16 UAVs on 2000 nodes peaked at $sixteen kB, more than 1.5 x one UAV's $one kB"
fi
fi

if section fleet-ils; then
# A shared fleet with ils plans once per UAV per change of the pool that matters, and [ils] time_limit_s is
# the whole run's planning budget. Each plan keeps 1/K of the nodes waiting (ceil(W / K)) and is followed
# until it is served or the others took half of it, so between two plans of a UAV the pool loses at least
# ceil(W / K) / 2 >= W / (2K) nodes: with no failed visit and no node given back, a UAV makes at most
# 1 + floor(ln n / -ln(1 - 1/(2K))) plans, 19 for n = 200 and K = 2 (the first UAV made 40 and 47 in two
# runs when it planned again each time its next node was taken, in some 44 s).
"$uavsim" generate --nodes=200 --cells=auto --seed=1 --output="$work/n200.ini" || fail "generate exited $?"
"$uavsim" "$work/n200.ini" --policy=ils --fleet.uavs=2 --fleet.mode=shared --uav.battery_j=1e12 --quiet \
  --output="$work/ils2" || fail "2 UAVs with ils exited $?"
/usr/bin/python3 - "$work/ils2/summary.json" <<'PY' || fail "2 UAVs with ils: plans"
import json, math, sys
run = json.load(open(sys.argv[1]))["runs"][0]
e = run["evaluation"]
n, k = 200, 2
bound = 1 + math.floor(math.log(n) / -math.log(1 - 1 / (2 * k)))
assert bound == 19, bound
assert int(run["policy_info"]["plans"]) <= bound, run["policy_info"]  # the first UAV's
plans = [int(u["policy_info"]["plans"]) for u in e["uavs"]]
assert len(plans) == k and all(1 <= p <= bound for p in plans), (plans, bound)
assert e["served"] == n and not e["failures"], (e["served"], e["failures"])
PY
# 4 UAVs within a budget of 0.5 s (which their plans use up): their decisions (the plans, and following the
# tours) take at most the budget, with a second of margin for the plans' floors and a noisy machine (before:
# 0.5 s a plan, 17.9 s); the run far less than the minute the replanning took.
start=$SECONDS
"$uavsim" "$work/n200.ini" --policy=ils --fleet.uavs=4 --fleet.mode=shared --uav.battery_j=1e12 --quiet \
  --ils.time_limit_s=0.5 --output="$work/ils4" || fail "4 UAVs with ils exited $?"
((SECONDS - start <= 20)) || fail "4 UAVs with ils within a 0.5 s budget took $((SECONDS - start)) s"
/usr/bin/python3 - "$work/ils4/summary.json" <<'PY' || fail "4 UAVs with ils: the budget"
import json, sys
e = json.load(open(sys.argv[1]))["runs"][0]["evaluation"]
assert e["decisions_wall_s"] <= 1.5, e["decisions_wall_s"]
assert e["served"] == 200, e["served"]
PY
fi

if section sweep; then
# --jobs is capped at the runs to do, and says so.
err=$("$uavsim" sweep --policy=greedy --seeds=1-3 --jobs=100000 --output="$work/s" 2>&1 >/dev/null) ||
  fail "sweep --jobs=100000 exited $? ($err)"
grep -q "^uavsim sweep: --jobs=100000 capped at 3, the runs to do$" <<<"$err" || fail "sweep: no cap: $err"
grep -q "running 3 through GNU parallel, 3 at a time" <<<"$err" || fail "sweep: $err"
[[ $(wc -l <"$work/s/runs.csv") -eq 4 ]] || fail "sweep: runs.csv: $(cat "$work/s/runs.csv")"
fi

finish "reliability $only"
