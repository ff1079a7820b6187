#!/usr/bin/env bash
# End-to-end tests of the uavsim command: outputs, reproducibility, exit statuses, nothing written on
# failure, faults in the outputs, interruption. Usage: cli_test.sh BUILD/uavsim SOURCE_DIR [SECTION], where
# SECTION is basic, determinism, faults, interrupt, dynamics, scale or learned (default: all); ctest runs each as its own test.
# (Sections are not indented: their here-documents must start at the beginning of the line.)
set -uo pipefail
uavsim=$1
source_dir=$2
only=${3:-all}
section() { [[ $only == all || $only == "$1" ]]; }
source "$(dirname "$0")/test_support.sh"
quick=(--training.episodes=600 --training.epsilon_hold=100 --training.epsilon_zero=500)

faulty=(--nodes.data_bytes=100000 --uav.hover_timeout_s=20 --faults.silent=2 "--faults.node_off=4 30 90"
        "--faults.link_down=6 0 120" "--faults.link_down=1 50")

# Bad input: exit status 2, one line on stderr, nothing written.
check_bad() {
  local expect=$1
  shift
  expect_bad "$expect" "$work/bad" "$uavsim" "$@" --output="$work/bad"
}

if section basic; then
# The default run: the paper's scenario 1 with greedy and double-q, a table on stdout.
out=$("$uavsim" "${quick[@]}") || fail "default run exited $?"
grep -q '^paper-scenario-1: 6 nodes, seed 1' <<<"$out" || fail "default run: no header in: $out"
grep -q '^greedy ' <<<"$out" || fail "default run: no greedy row"
grep -q '^double-q ' <<<"$out" || fail "default run: no double-q row"

# --output writes the three files; the same inputs and seed give the same files, timing aside.
for run in a b; do
  "$uavsim" "$source_dir/scenarios/paper-scenario2.ini" "${quick[@]}" --policy=greedy,double-q,optimal \
    --output="$work/$run" || fail "output run $run exited $?"
done
for f in summary.json episodes.csv trajectory.csv; do
  [[ -s "$work/a/$f" ]] || fail "missing $f"
done
cmp -s "$work/a/episodes.csv" "$work/b/episodes.csv" || fail "episodes.csv differs between identical runs"
cmp -s "$work/a/trajectory.csv" "$work/b/trajectory.csv" || fail "trajectory.csv differs between identical runs"
/usr/bin/python3 - "$work/a/summary.json" "$work/b/summary.json" <<'PY' || fail "summary.json check"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for s in (a, b):
    for run in s["runs"]:
        run["training"].pop("wall_s")
        run["evaluation"].pop("decisions_wall_s")
        run["evaluation"].pop("first_decision_wall_s")
assert a == b, "summaries differ beyond wall_s"
assert a["scenario"] == "paper-scenario-2" and a["seed"] == 1
assert [r["policy"] for r in a["runs"]] == ["greedy", "double-q", "optimal"]
for r in a["runs"]:
    e = r["evaluation"]
    for key in ("order", "revenue", "discounted_return", "energy_j", "distance_m", "duration_s",
                "service_delay_s", "mean_delay_s_by_priority"):
        assert key in e, key
    assert sorted(e["order"]) == [1, 2, 3, 4, 5, 6], e["order"]
    assert set(e["mean_delay_s_by_priority"]) == {"1", "2", "3", "4"}
assert a["runs"][0]["episodes"] == 0 and a["runs"][1]["episodes"] == 600
PY
lines=$(wc -l < "$work/a/episodes.csv")
[[ $lines -eq 601 ]] || fail "episodes.csv has $lines lines, expected a header and 600 rows"
head -1 "$work/a/episodes.csv" | grep -qx 'policy,episode,epsilon,revenue,energy_j,distance_m,duration_s,order,failures' ||
  fail "episodes.csv header"
head -1 "$work/a/trajectory.csv" |
  grep -qx 'policy,leg,from,to,x,y,depart_s,arrive_s,energy_j,service_end_s,distance_m,revenue,failure,round,battery_swap,uploaded_bytes' ||
  fail "trajectory.csv header"
[[ $(grep -c '^optimal,' "$work/a/trajectory.csv") -eq 6 ]] || fail "trajectory.csv: optimal should have 6 legs"

# A different seed gives different training.
"$uavsim" "$source_dir/scenarios/paper-scenario2.ini" "${quick[@]}" --policy=double-q --seed=2 --output="$work/c" ||
  fail "seed 2 run"
cmp -s <(grep '^double-q' "$work/a/episodes.csv") "$work/c/episodes.csv" && fail "seed 2 gave the same episodes"

printf '[uav]\nspeed_mps = 5\nwings = 4\n[nodes]\nnode = 1 1 1\n' > "$work/unknown.ini"
check_bad "unknown.ini:3: unknown key 'uav.wings'" "$work/unknown.ini"
check_bad "uav.speed_mps = '-5': must be > 0" --uav.speed_mps=-5
check_bad "unknown policy 'dqn'" --policy=greedy,dqn
check_bad "double_q.selector = 'x'" --double_q.selector=x
check_bad "cannot read scenario file" "$work/none.ini"
# Every policy key is checked when the scenario is read, whether or not the run uses that policy.
check_bad "command line: ddqn.learning_rate = 'abc': not a number" --policy=ddqn --ddqn.learning_rate=abc
check_bad "command line: ddqn.learning_rate = '-1': must be in [1e-09, 1]" --policy=ddqn --ddqn.learning_rate=-1
check_bad "command line: ddqn.symmetry = 'sideways': must be one of dihedral, mirror, none" --policy=ddqn \
  --ddqn.symmetry=sideways
check_bad "command line: ils.iterations = '-3': must be in 0..1000000000" --ils.iterations=-3
check_bad "command line: ddqn.search_width = '0': must be in 1..1000000" --policy=ddqn --ddqn.search_width=0
check_bad "command line: ddqn.search_width = '2.5': not an integer" --policy=ddqn --ddqn.search_width=2.5
check_bad "command line: ddqn.search_time_s = '-1': must be in [0, 1e+09]" --policy=ddqn --ddqn.search_time_s=-1
check_bad "command line: ddqn.search_time_s = 'inf': must be finite" --policy=greedy --ddqn.search_time_s=inf
check_bad "command line: ddqn.search_candidates = '-1': must be in 0..1000000" --policy=ddqn --ddqn.search_candidates=-1
check_bad "command line: ddqn.search_candidates = '1.5': not an integer" --policy=ddqn --ddqn.search_candidates=1.5
check_bad "command line: double_q.selector = 'bogus': must be one of random, alternate" --double_q.selector=bogus
check_bad "command line: ddqn.batch = '0': must be in 1..65536" --policy=greedy --ddqn.batch=0
check_bad "command line: ils.time_limit_s = 'nan': must be finite" --policy=greedy --ils.time_limit_s=nan
printf '[nodes]\nnode = 1 1 1\n[ils]\nrestarts = 2.5\n' > "$work/bad-ils.ini"
check_bad "bad-ils.ini:4: ils.restarts = '2.5': not an integer" "$work/bad-ils.ini" --policy=greedy
check_bad "no such platform file" --platform="$work/none.xml"
check_bad "unrecognised option '--wings=2'" --wings=2
check_bad "unrecognised option '--\x25original_token\x25=1'" '--%original_token%=1'  # Boost's message used to loop
check_bad "command line: faults.node_off = '9 10': node 9 is not one of the scenario's nodes 1..6" "--faults.node_off=9 10"
check_bad "command line: uav.hover_timeout_s = '1': must be longer than node-1's upload (3.2 s)" \
  --uav.hover_timeout_s=1 --nodes.data_bytes=100000
check_bad "command line: --seed is given more than once" --seed=1 --seed=2

# An output directory that cannot be written is refused before the run.
touch "$work/file"
err=$("$uavsim" "${quick[@]}" --output="$work/file/sub" 2>&1 >/dev/null)
[[ $? -eq 2 ]] || fail "unwritable output: status"
grep -q "not a writable directory" <<<"$err" || fail "unwritable output: $err"

# Listings.
help=$("$uavsim" --policy=help) || fail "--policy=help exited $?"
for p in greedy double-q q-learning random optimal; do grep -q "^$p\$" <<<"$help" || fail "--policy=help lacks $p"; done
# (captured first: grep -q closing the pipe early would make a long --help fail with SIGPIPE)
help_text=$("$uavsim" --help) || fail "--help exited $?"
grep -q "revenue.w1 \[30\]" <<<"$help_text" || fail "--help lacks revenue.w1 and its default"
version=$("$uavsim" --version) || fail "--version exited $?"
grep -Eq '^uavsim [0-9]+\.[0-9]+\.[0-9]+$' <<<"$version" || fail "--version: $version"
fi

if section determinism; then
# Determinism: the same inputs and seed give byte-identical files, wall_s aside, for several scenarios
# and policies, with uploads that take time, and with injected faults.
same_outputs() {  # DIR_A DIR_B
  local f
  for f in episodes.csv trajectory.csv; do cmp -s "$1/$f" "$2/$f" || return 1; done
  cmp -s <(grep -Ev '"(wall_s|decisions_wall_s|first_decision_wall_s)"' "$1/summary.json") \
    <(grep -Ev '"(wall_s|decisions_wall_s|first_decision_wall_s)"' "$2/summary.json")
}
configs=(
  "paper-scenario1.ini --policy=greedy,double-q,q-learning,random,optimal"
  "paper-scenario2.ini --policy=double-q --double_q.selector=alternate --revenue.w1=30000 --seed=7"
  "paper-scenario1.ini --policy=greedy,double-q --nodes.data_bytes=50000 --radio.latency_s=0.01"
  "paper-scenario2.ini --policy=greedy,double-q,random faults"
)
for config in "${configs[@]}"; do
  read -r -a args <<<"$config"
  [[ ${args[-1]} == faults ]] && unset 'args[-1]' && args+=("${faulty[@]}")
  args[0]="$source_dir/scenarios/${args[0]}"
  for run in 1 2; do
    "$uavsim" "${args[@]}" --training.episodes=200 --training.epsilon_hold=50 --training.epsilon_zero=150 \
      --output="$work/det$run" || fail "$config: run $run exited $?"
  done
  same_outputs "$work/det1" "$work/det2" || fail "$config: outputs differ between identical runs"
  rm -rf "$work/det1" "$work/det2"
done
# ... whatever the sweep's --jobs: every run's files and the gathered CSVs, with faults.
for jobs in 1 2; do
  "$uavsim" sweep "$source_dir/scenarios/paper-scenario2.ini" --vary revenue.w1=30,30000 --seeds 1-2 --jobs "$jobs" \
    --policy=greedy,double-q --training.episodes=200 --training.epsilon_hold=50 --training.epsilon_zero=150 \
    "${faulty[@]}" --quiet --output="$work/jobs$jobs" >/dev/null || fail "sweep --jobs $jobs exited $?"
done
for f in runs.csv summary.csv; do
  cmp -s "$work/jobs1/$f" "$work/jobs2/$f" || fail "sweep: $f differs between --jobs 1 and --jobs 2"
done
runs=0
for dir in "$work"/jobs1/runs/*/seed-*; do
  same_outputs "$dir" "$work/jobs2/${dir#"$work"/jobs1/}" || fail "sweep: ${dir#"$work"/jobs1/} differs with --jobs"
  runs=$((runs + 1))
done
[[ $runs -eq 4 ]] || fail "sweep: $runs runs, expected 4"
fi

if section faults; then
# Injected faults are recorded: which node, what failed, when; a failed node has no service delay.
"$uavsim" "$source_dir/scenarios/paper-scenario2.ini" "${quick[@]}" --policy=greedy,double-q "${faulty[@]}" \
  --output="$work/faults" || fail "faults run exited $?"
/usr/bin/python3 - "$work/faults" <<'PY' || fail "faults outputs"
import csv, json, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
assert s["interrupted"] is False and s["hover_timeout_s"] == 20
assert {"kind": "silent", "node": 2, "from_s": 0, "until_s": None} in s["faults"], s["faults"]
legs = list(csv.DictReader(open(d + "/trajectory.csv")))
rows = list(csv.DictReader(open(d + "/episodes.csv")))
assert any(int(r["failures"]) > 0 for r in rows)
for run in s["runs"]:
    e = run["evaluation"]
    assert run["interrupted"] is False
    assert len(e["order"]) == 6 and e["served"] == 6 - len(e["failures"])
    failed = {f["node"]: f for f in e["failures"]}
    assert 2 in failed and failed[2]["what"] == "timeout", e["failures"]
    assert abs(failed[2]["gave_up_s"] - failed[2]["arrive_s"] - 20) < 1e-9
    mine = [l for l in legs if l["policy"] == run["policy"]]
    assert {int(l["to"]) for l in mine if l["failure"]} == set(failed), (mine, failed)
    for l in mine:
        assert l["failure"] in ("", "timeout", "node-off", "link-down")
        if l["failure"]:
            f = failed[int(l["to"])]
            assert f["what"] == l["failure"] and float(l["service_end_s"]) == f["gave_up_s"]
    for node in range(1, 7):
        delay = e["service_delay_s"][node - 1]
        assert (delay is None) == (node in failed), (node, delay)
PY
fi

if section interrupt; then
# Interruption: SIGINT or SIGTERM during a long run stops it after the current episode; the outputs hold
# every completed episode and say interrupted; exit status 128 + the signal. The signal is sent once the
# simulation has flown 13 legs (in the verbose log): by then the handler is in place and, the scenario having
# 6 nodes, an episode has ended. (Sent at the first leg, it could fall within the first episode on a loaded
# machine: under ASan with ctest -j2 one run in three then recorded no episode.)
interrupt_run() {  # SIGNAL DIR POLICIES: runs, signals, returns the exit status
  local signal=$1 dir=$2 policies=$3
  # The previous run's log goes first: otherwise its lines can make the wait below end before this run's
  # redirections have truncated it, and the signal reaches the forked shell before it becomes uavsim (which
  # then never runs; a SIGTERM can even run the copied EXIT trap there and remove $work).
  rm -f "$work/stdout" "$work/log"
  "$uavsim" --policy="$policies" --training.episodes=1000000 --training.epsilon_zero=900000 \
    --log=uavsim.thres:verbose ${dir:+--output="$dir"} >"$work/stdout" 2>"$work/log" &
  local pid=$! tries=0
  until (($(grep -c 'uavsim_uav/VERBOSE' "$work/log" 2>/dev/null || true) >= 13)); do
    ((++tries < 600)) || { kill -KILL "$pid"; fail "interrupt: the run did not start"; return 0; }
    sleep 0.05
  done
  kill -"$signal" "$pid"
  wait "$pid"
}
interrupt_run INT "$work/int" double-q,greedy
status=$?
[[ $status -eq 130 ]] || fail "SIGINT: exit status $status, expected 130"
compgen -G "$work/int/*.tmp-*" >/dev/null && fail "SIGINT: temporary files left: $(ls "$work/int")"
/usr/bin/python3 - "$work/int" <<'PY' || fail "SIGINT outputs"
import csv, json, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
assert s["interrupted"] is True
dq, greedy = s["runs"]
assert dq["policy"] == "double-q" and dq["interrupted"] is True and dq["evaluation"] is None
assert 0 < dq["episodes"] < 1000000, dq["episodes"]
assert greedy["interrupted"] is True and greedy["episodes"] == 0 and greedy["evaluation"] is None
rows = list(csv.DictReader(open(d + "/episodes.csv")))
assert len(rows) == dq["episodes"] and [int(r["episode"]) for r in rows] == list(range(1, len(rows) + 1))
assert all(len(r["order"].split()) == 6 for r in rows), "an episode cut short"
assert list(csv.DictReader(open(d + "/trajectory.csv"))) == []
PY
interrupt_run TERM "$work/term" greedy,double-q
status=$?
[[ $status -eq 143 ]] || fail "SIGTERM: exit status $status, expected 143"
/usr/bin/python3 - "$work/term" <<'PY' || fail "SIGTERM outputs"
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
greedy, dq = s["runs"]
assert s["interrupted"] and not greedy["interrupted"] and greedy["evaluation"]["served"] == 6
assert dq["interrupted"] and dq["evaluation"] is None
PY
interrupt_run INT "" double-q,greedy
status=$?
[[ $status -eq 130 ]] || fail "SIGINT without --output: exit status $status"
grep -Eq '^double-q +[0-9]+  interrupted: no evaluation$' "$work/stdout" || fail "SIGINT: table: $(cat "$work/stdout")"
fi

if section dynamics; then
# The rounds mode's outputs, and a policy trained offline, saved, loaded and deployed.
"$uavsim" "${quick[@]}" --policy=greedy,double-q --mission.mode=rounds --mission.rounds=4 --output="$work/rounds" ||
  fail "rounds run exited $?"
[[ -s "$work/rounds/rounds.csv" ]] || fail "rounds mode: no rounds.csv"
[[ $(grep -c '^double-q,' "$work/rounds/rounds.csv") -eq 4 ]] || fail "rounds.csv: double-q should have 4 rounds"
/usr/bin/python3 - "$work/rounds/summary.json" <<'PY' || fail "rounds summary check"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["mission"] == "rounds", s["mission"]
for run in s["runs"]:
    assert run["evaluation"] is None
    assert len(run["rounds"]) == 4 and len(run["nodes_at_end"]) == 6
    assert run["mission_totals"]["rounds"] == 4
    assert abs(run["mission_totals"]["energy_j"] - sum(r["energy_j"] for r in run["rounds"])) < 1e-6
    for r in run["rounds"]:
        assert sorted(r["order"]) == [1, 2, 3, 4, 5, 6] and r["nodes_alive"] == 6
PY

"$uavsim" "${quick[@]}" --policy=double-q,q-learning --policy-out="$work/tables.json" --output="$work/trained" ||
  fail "--policy-out run exited $?"
"$uavsim" --policy=double-q,q-learning --training.episodes=0 --policy-in="$work/tables.json" --output="$work/loaded" \
  --policy-out="$work/reloaded.json" || fail "--policy-in run exited $?"
# What was loaded is what was saved, table for table (an evaluation learns nothing).
cmp -s "$work/tables.json" "$work/reloaded.json" || fail "--policy-in then --policy-out gives another file"
/usr/bin/python3 - "$work/trained/summary.json" "$work/loaded/summary.json" "$work/tables.json" <<'PY' || fail "loaded tables give another evaluation"
import json, sys
trained, loaded = (json.load(open(p)) for p in sys.argv[1:3])
for a, b in zip(trained["runs"], loaded["runs"]):
    assert a["evaluation"]["order"] == b["evaluation"]["order"], (a["policy"], a["evaluation"]["order"], b["evaluation"]["order"])
    # The same tour, at another simulated time (after training, or at once): the same revenue but for
    # the clock's rounding.
    assert abs(a["evaluation"]["revenue"] - b["evaluation"]["revenue"]) <= 1e-9 * abs(a["evaluation"]["revenue"])
    assert b["episodes"] == 0
assert "policy_in" not in trained
assert loaded["policy_in"] == {"file": sys.argv[3], "version": 2, "transfer": False, "differences": []}, loaded["policy_in"]
PY
check_bad "--policy-in=$work/none.json: cannot read the file" --policy-in="$work/none.json"
check_bad "saved for another layout" --policy-in="$work/tables.json" --uav.start_m="5 5"
# The tables mean what they mean under the settings they were learned with: another weight, speed or
# selector is refused by name...
check_bad "--policy-in=$work/tables.json: saved with revenue.w1 = 30, this run has revenue.w1 = 300; --policy-in-transfer loads it anyway" \
  --policy-in="$work/tables.json" --revenue.w1=300
check_bad "saved with double_q.selector = random, this run has double_q.selector = alternate" \
  --policy-in="$work/tables.json" --double_q.selector=alternate
check_bad "command line: --policy-in-transfer needs --policy-in=FILE" --policy-in-transfer
# ...unless the transfer is asked for: then it runs, and says what differs (stderr and summary.json).
"$uavsim" --policy=double-q,q-learning --training.episodes=0 --policy-in="$work/tables.json" --policy-in-transfer \
  --revenue.w1=300 --uav.speed_mps=6 --output="$work/transfer" 2>"$work/err.txt" || fail "--policy-in-transfer run exited $?"
grep -qF "uavsim: --policy-in=$work/tables.json loaded as a transfer (saved under other settings: revenue.w1, uav.speed_mps)" \
  "$work/err.txt" || fail "transfer: stderr says $(cat "$work/err.txt")"
/usr/bin/python3 - "$work/transfer/summary.json" "$work/tables.json" <<'PY' || fail "transfer: summary.json's policy_in"
import json, sys
policy_in = json.load(open(sys.argv[1]))["policy_in"]
assert policy_in == {"file": sys.argv[2], "version": 2, "transfer": True,
                     "differences": [{"key": "revenue.w1", "saved": "30", "run": "300"},
                                     {"key": "uav.speed_mps", "saved": "5", "run": "6"}]}, policy_in
PY
fi


if section scale; then
# Any size: 1000 nodes on the paper's density (uavsim generate --nodes=1000 --cells=78), through the
# simulation, with greedy's tour recomputed here from the coordinates (nearest waiting node, ties to the
# lowest index) and its length; the far corner of a 3.9 km field is beyond the default battery, so the
# run raises it (without, the run is refused in one line naming uav.battery_j).
"$uavsim" generate --nodes=1000 --cells=78 --output="$work/g1000.ini" || fail "generate --nodes=1000 --cells=78 exited $?"
[[ $(grep -c '^node = ' "$work/g1000.ini") -eq 1000 ]] || fail "the generated file lacks 1000 nodes"
check_bad "uav.battery_j = '254772': node-" "$work/g1000.ini" --policy=greedy
"$uavsim" "$work/g1000.ini" --policy=greedy --uav.battery_j=1e9 --output="$work/n1000" || fail "1000-node run exited $?"
out=$("$uavsim" "$work/g1000.ini" --policy=greedy --uav.battery_j=1e9) || fail "1000-node run to stdout exited $?"
grep -q '^random-1000-seed-1: 1000 nodes' <<<"$out" || fail "1000-node run: header: $out"
grep -q ' ... (980 more)$' <<<"$out" || fail "1000-node run: the table's order is not cut short: $out"
/usr/bin/python3 - "$work/g1000.ini" "$work/n1000" <<'PY' || fail "1000-node run: greedy's tour"
import csv, json, math, sys
nodes = [tuple(map(float, line.split("=")[1].split()[:2])) for line in open(sys.argv[1]) if line.startswith("node = ")]
summary = json.load(open(sys.argv[2] + "/summary.json"))
evaluation = summary["runs"][0]["evaluation"]
at, waiting, order, length = (0.0, 0.0), set(range(len(nodes))), [], 0.0
while waiting:
    best = min(waiting, key=lambda i: (math.dist(at, nodes[i]), i))
    length += math.dist(at, nodes[best])
    at = nodes[best]
    waiting.remove(best)
    order.append(best + 1)
assert evaluation["order"] == order, "greedy's order differs"
assert math.isclose(evaluation["distance_m"], length, rel_tol=1e-9), (evaluation["distance_m"], length)
legs = [row for row in csv.DictReader(open(sys.argv[2] + "/trajectory.csv"))]
assert len(legs) == 1000 and [int(r["to"]) for r in legs] == order
PY
fi

if section learned; then
# uavsim train, then the model served by --policy=ddqn: files, determinism, the settings check, refusals.
tiny=(--nodes=5-8 --ddqn.steps=3000 --ddqn.validate_every=1000 --ddqn.learning_starts=200 --ddqn.batch=16
      --ddqn.encoder_width=16 --ddqn.context_width=16 --ddqn.scorer_width=16 --uav.battery_j=1e12 --quiet)
train_bad() { local expect=$1; shift; expect_bad "$expect" "$work/bad.json" "$uavsim" train "$@"; }
train_bad "--nodes=MIN-MAX is required" --model-out="$work/bad.json"
train_bad "--model-out=FILE is required" --nodes=5-8
train_bad "--nodes=8-5: must be MIN-MAX with 2 <= MIN <= MAX" --nodes=8-5 --model-out="$work/bad.json"
train_bad "--nodes=x: must be MIN-MAX or N, whole numbers" --nodes=x --model-out="$work/bad.json"
train_bad "ddqn.batch = '0': must be in 1..65536" --nodes=5-8 --ddqn.batch=0 --model-out="$work/bad.json"
train_bad "ddqn.replay_capacity = '8': must hold at least a batch" --nodes=5-8 --ddqn.replay_capacity=8 --model-out="$work/bad.json"
# Keys uavsim train cannot honour are refused, not ignored.
train_bad "fleet.uavs = '4': uavsim train trains one UAV" --nodes=5-8 --fleet.uavs=4 --model-out="$work/bad.json"
train_bad "faults.silent = '1': uavsim train trains without faults" --nodes=5-8 --faults.silent=1 \
  --model-out="$work/bad.json"
train_bad "mission.mode = 'rounds': uavsim train trains on single missions" --nodes=5-8 --mission.mode=rounds \
  --model-out="$work/bad.json"
train_bad "ddqn.learning_rate = 'abc': not a number" --nodes=5-8 --ddqn.learning_rate=abc --model-out="$work/bad.json"
train_bad "unrecognised option '--uav.wings=4'" --nodes=5-8 --uav.wings=4 --model-out="$work/bad.json"
train_bad "--placement=grid: must be mixed, cells or uniform" --nodes=5-8 --placement=grid --model-out="$work/bad.json"
train_bad "--same-priority-share=2: must be in 0..1" --nodes=5-8 --same-priority-share=2 --model-out="$work/bad.json"
train_bad "--same-priority-share=x: not a number" --nodes=5-8 --same-priority-share=x --model-out="$work/bad.json"
train_bad "--data-bytes=3-1: must be LOW-HIGH with 0 <= LOW <= HIGH" --nodes=5-8 --data-bytes=3-1 --model-out="$work/bad.json"

for run in a b; do
  "$uavsim" train "${tiny[@]}" --seed=3 --model-out="$work/m-$run.json" --output="$work/train-$run" 2>/dev/null ||
    fail "train $run exited $?"
done
cmp -s "$work/m-a.json" "$work/m-b.json" || fail "the same seed gave different models"
cmp -s "$work/train-a/validation.csv" "$work/train-b/validation.csv" || fail "the same seed gave different validations"
for f in training.csv validation.csv summary.json checkpoints/best.json checkpoints/last.json; do
  [[ -s "$work/train-a/$f" ]] || fail "train wrote no $f"
done
/usr/bin/python3 - "$work/train-a" "$work/m-a.json" <<'PY' || fail "train's outputs"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/training.csv")))
assert [int(r["step"]) for r in rows] == sorted(int(r["step"]) for r in rows) and len(rows) == 3, rows
assert 3000 <= int(rows[-1]["step"]) < 3010  # the last episode ends past the 3000th step
assert all(float(r["margin_loss"]) == 0 for r in rows), rows  # no margin, no margin loss
model = json.load(open(sys.argv[2]))
assert model["format"] == "uavsim-ddqn-model" and model["settings"]["revenue.w1"] == "30"
assert len(model["parameters"].split()) == model["parameter_count"]
best = min(float(r["validation_gap"]) for r in rows)
assert abs(float(model["training"]["validation_gap"]) - best) < 1e-12, (model["training"], best)
# A checkpoint per validation, named by its step: the best row's holds the model's network, the last the
# last one's.
import os
steps = sorted(int(f[5:12]) for f in os.listdir(sys.argv[1] + "/checkpoints") if f.startswith("step-"))
assert steps == [int(r["step"]) for r in rows], (steps, rows)
def network(path):
    return json.load(open(path))["parameters"]
best_step = next(int(r["step"]) for r in rows if float(r["validation_gap"]) == best)
assert network(sys.argv[1] + "/checkpoints/step-%07d.json" % best_step) == model["parameters"]
assert network(sys.argv[1] + "/checkpoints/step-%07d.json" % steps[-1]) == network(sys.argv[1] + "/checkpoints/last.json")
PY
# Layouts like the rounds mode's (one priority for all on a share of them, each node's own upload): another
# training, which the model file reports; a share of 0 and no data range are the default layouts.
"$uavsim" train "${tiny[@]}" --seed=3 --same-priority-share=0.5 --data-bytes=0-2000 --radio.rate_bps=8000 \
  --model-out="$work/m-mission.json" 2>/dev/null || fail "train with mission layouts exited $?"
"$uavsim" train "${tiny[@]}" --seed=3 --same-priority-share=0 --model-out="$work/m-share0.json" 2>/dev/null ||
  fail "train with a share of 0 exited $?"
/usr/bin/python3 - "$work/m-mission.json" "$work/m-a.json" "$work/m-share0.json" <<'PY' || fail "train's mission layouts"
import json, sys
mission, plain, share0 = (json.load(open(p)) for p in sys.argv[1:4])
assert mission["training"]["same_priority_share"] == "0.5" and mission["training"]["data_bytes"] == "0-2000", mission
assert "same_priority_share" not in plain["training"] and "data_bytes" not in plain["training"], plain["training"]
assert mission["parameters"] != plain["parameters"]  # other layouts, another network
assert share0["parameters"] == plain["parameters"]  # the same layouts, the same network
PY
# --init-model fine-tunes a model: the networks start from its parameters. With a learning rate of 1e-9 they
# barely move, so the first validation is the starting model's own (m-a's best validation gap, on the same
# validation layouts), and the parameters end within 1e-3 of its; the model file names the start and its
# FNV-1a hash (computed here by hand). Started at random, the same training ends far from m-a.
still=(--ddqn.learning_rate=1e-9 --ddqn.final_learning_rate=1e-9)
"$uavsim" train "${tiny[@]}" "${still[@]}" --seed=5 --init-model="$work/m-a.json" --ddqn.keep=last \
  --model-out="$work/m-tuned.json" --output="$work/train-tuned" 2>/dev/null || fail "train --init-model exited $?"
"$uavsim" train "${tiny[@]}" "${still[@]}" --seed=5 --ddqn.keep=last --model-out="$work/m-still.json" 2>/dev/null ||
  fail "train with a learning rate of 1e-9 exited $?"
/usr/bin/python3 - "$work/m-a.json" "$work/m-tuned.json" "$work/m-still.json" "$work/train-tuned/training.csv" <<'PY' || fail "train --init-model"
import csv, json, sys
start, tuned, still = (json.load(open(p)) for p in sys.argv[1:4])
rows = list(csv.DictReader(open(sys.argv[4])))
assert float(rows[0]["validation_gap"]) == float(start["training"]["validation_gap"]), (rows[0], start["training"])
def distance(a, b):
    return max(abs(float(x) - float(y)) for x, y in zip(a["parameters"].split(), b["parameters"].split()))
assert distance(start, tuned) < 1e-3, distance(start, tuned)
assert distance(start, still) > 0.1, distance(start, still)
h = 0xcbf29ce484222325
for byte in open(sys.argv[1], "rb").read():
    h = ((h ^ byte) * 0x100000001b3) % 2**64
assert tuned["training"]["init_model"] == sys.argv[1], tuned["training"]
assert tuned["training"]["init_model_fnv1a64"] == "%016x" % h, (tuned["training"], "%016x" % h)
assert "init_model" not in start["training"]
PY
train_bad "ddqn.encoder_width = '32': --init-model=$work/m-a.json has 16 (leave the key out" --nodes=5-8 \
  --init-model="$work/m-a.json" --ddqn.encoder_width=32 --model-out="$work/bad.json"
train_bad "--init-model=$work/none.json: cannot read the model file" --nodes=5-8 --init-model="$work/none.json" \
  --model-out="$work/bad.json"
train_bad "--init-model=$work/train-a/summary.json: not a uavsim ddqn model file" --nodes=5-8 \
  --init-model="$work/train-a/summary.json" --model-out="$work/bad.json"

# --ddqn.keep=last writes the network at the end instead: the same training (the same seed), so the same
# network as train-a's last checkpoint, and the last row's validation gap.
"$uavsim" train "${tiny[@]}" --seed=3 --ddqn.keep=last --model-out="$work/m-last.json" 2>/dev/null ||
  fail "train with keep = last exited $?"
/usr/bin/python3 - "$work/train-a" "$work/m-last.json" "$work/m-a.json" <<'PY' || fail "train's model with keep = last"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/training.csv")))
model = json.load(open(sys.argv[2]))
assert model["parameters"] == json.load(open(sys.argv[1] + "/checkpoints/last.json"))["parameters"]
assert model["training"]["kept"] == "last", model["training"]
assert abs(float(model["training"]["validation_gap"]) - float(rows[-1]["validation_gap"])) < 1e-12, model["training"]
assert json.load(open(sys.argv[3]))["training"]["kept"] == "best"  # the default
PY
train_bad "ddqn.keep = 'final': must be one of best, last" --nodes=5-8 --ddqn.keep=final --model-out="$work/bad.json"

# With ils's demonstrations and a margin, the curve has the margin loss of the updates: positive, as a network
# this young rarely puts ils's choice ahead of every other node by the margin.
"$uavsim" train "${tiny[@]}" --ddqn.demonstrations=0.5 --ddqn.margin=0.2 --seed=3 \
  --model-out="$work/m-margin.json" --output="$work/train-margin" 2>/dev/null || fail "train with a margin exited $?"
/usr/bin/python3 - "$work/train-margin/training.csv" <<'PY' || fail "the margin loss in training.csv"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert rows and all(float(r["margin_loss"]) > 0 for r in rows), rows
PY

# Under the random channel, uavsim train's episodes draw the channel, each layout's from its own seed (not the
# base scenario's, or every episode would meet the same draws). Its validation plays greedy on layouts it
# generates with seeds of their own (the first: 5 nodes on cells, seed 0x5eed0000 + 5000, train/ddqn_trainer.cpp), so
# validation.csv's first greedy return must be the discounted return SimGrid gives greedy on that layout
# (`uavsim generate` with the same seed) run with --seed= that seed: not the return the expected channel
# predicts, and not the one with the base scenario's seed (1). 3 ms of latency, as the RandomChannel tests of
# the simulation have: with none, the two engines' hovers under fading differ (by up to some 10%).
random_channel=(--radio.model=a2g --uav.altitude_m=100 --radio.environment=high-rise --radio.los=random
                --radio.shadowing_db=8 --radio.fading=rician --radio.latency_s=0.003 --nodes.data_bytes=5000000
                --nodes.buffer_bytes=5000000)
"$uavsim" train "${tiny[@]}" --seed=3 "${random_channel[@]}" --model-out="$work/m-random.json" \
  --output="$work/train-random" 2>/dev/null || fail "train under the random channel exited $?"
validation_seed=$((0x5eed0000 + 5000))
"$uavsim" generate --nodes=5 --cells=auto --seed=$validation_seed --output="$work/validation-1.ini" ||
  fail "generate the validation layout exited $?"
for seed in $validation_seed 1; do
  "$uavsim" "$work/validation-1.ini" --policy=greedy "${random_channel[@]}" --uav.battery_j=1e12 --seed=$seed --quiet \
    --output="$work/validation-1-$seed" || fail "greedy on the validation layout (seed $seed) exited $?"
done
/usr/bin/python3 - "$work/train-random/validation.csv" "$work/validation-1-$validation_seed/summary.json" \
  "$work/validation-1-1/summary.json" <<'PY' || fail "train under the random channel: the validation's draws"
import csv, json, sys
row = list(csv.DictReader(open(sys.argv[1])))[0]
assert row["layout"] == "1" and row["nodes"] == "5", row
trained = float(row["greedy_return"])
own, base = (json.load(open(p))["runs"][0]["evaluation"] for p in sys.argv[2:4])
assert abs(trained - own["discounted_return"]) <= 1e-9 * abs(trained), (trained, own["discounted_return"])
# Both differ from it by far more than the engines' rounding: the draws are random and the layout's own.
assert abs(trained - own["predicted_discounted_return"]) > 1e-4 * abs(trained), (trained, own["predicted_discounted_return"])
assert abs(trained - base["discounted_return"]) > 1e-4 * abs(trained), (trained, base["discounted_return"])
PY

# Served: on the paper's scenario 1 (6 nodes, inside the 5-8 it was trained on), in a run and in the rounds mode.
"$uavsim" "$source_dir/scenarios/paper-scenario1.ini" --policy=greedy,ddqn --ddqn.model="$work/m-a.json" \
  --output="$work/served" || fail "serving the model exited $?"
/usr/bin/python3 - "$work/served/summary.json" "$work/m-a.json" <<'PY' || fail "the served run's summary"
import json, sys
summary = json.load(open(sys.argv[1]))
ddqn = summary["runs"][1]
assert ddqn["policy"] == "ddqn" and ddqn["episodes"] == 0
assert sorted(ddqn["evaluation"]["order"]) == [1, 2, 3, 4, 5, 6]
assert ddqn["policy_info"]["model"] == sys.argv[2], ddqn["policy_info"]
assert ddqn["policy_info"]["trained.nodes"] == "5-8"
PY
"$uavsim" "$source_dir/scenarios/paper-scenario1.ini" --policy=ddqn --ddqn.model="$work/m-a.json" --mission.mode=rounds \
  --mission.rounds=3 --quiet >/dev/null || fail "ddqn in the rounds mode exited $?"
# In a fleet: each UAV its own instance of the model, the nodes the others claimed served for it.
"$uavsim" "$source_dir/scenarios/paper-scenario1.ini" --policy=ddqn --ddqn.model="$work/m-a.json" --fleet.uavs=3 \
  --output="$work/served-fleet" || fail "ddqn in a fleet exited $?"
/usr/bin/python3 - "$work/served-fleet/summary.json" <<'PY' || fail "ddqn in a fleet: the summary"
import json, sys
e = json.load(open(sys.argv[1]))["runs"][0]["evaluation"]
assert sorted(e["order"]) == [1, 2, 3, 4, 5, 6] and e["served"] == 6, e
assert sorted(n for u in e["uavs"] for n in u["order"]) == [1, 2, 3, 4, 5, 6]
PY

# A model is found from the scenario file's folder.
mkdir -p "$work/proj"
cp "$work/m-a.json" "$work/proj/m.json"
{ cat "$source_dir/scenarios/paper-scenario1.ini"; printf '\n[ddqn]\nmodel = m.json\n'; } > "$work/proj/s.ini"
(cd "$work" && "$uavsim" proj/s.ini --policy=ddqn >/dev/null) || fail "a model named relative to its scenario file"

# Settings the model was not trained with: refused in one line, unless transferred, which the summary says.
check_bad "ddqn.model = '$work/m-a.json': the model was trained with revenue.w1 = 30, this run has 300" \
  --policy=ddqn --ddqn.model="$work/m-a.json" --revenue.w1=300
check_bad "ddqn.model = '$work/none.json': $work/none.json: cannot read the model file" --policy=ddqn --ddqn.model="$work/none.json"
printf '{"format": "something else"}\n' > "$work/not-a-model.json"
check_bad "not a uavsim ddqn model file" --policy=ddqn --ddqn.model="$work/not-a-model.json"
"$uavsim" --policy=ddqn --ddqn.model="$work/m-a.json" --revenue.w1=300 --ddqn.transfer=true --output="$work/moved" ||
  fail "a transferred model exited $?"
grep -q '"transfer.revenue.w1": "30 -> 300"' "$work/moved/summary.json" || fail "the transfer is not in summary.json"

# The shipped model, the default of ddqn.model: it serves a 60-node layout it never saw (every node once),
# and refuses other weights in one line.
"$uavsim" generate --nodes=60 --cells=auto --placement=uniform --seed=4242 --uav.battery_j=1e12 --output="$work/n60.ini"
"$uavsim" "$work/n60.ini" --policy=ddqn --output="$work/shipped" --quiet >/dev/null || fail "--policy=ddqn (shipped) exited $?"
/usr/bin/python3 - "$work/shipped/summary.json" "$source_dir/models/ddqn.json" <<'EOF2' || fail "the shipped model's run"
import json, os, sys
run = json.load(open(sys.argv[1]))["runs"][0]
assert sorted(run["evaluation"]["order"]) == list(range(1, 61)), run["evaluation"]["order"]
assert os.path.samefile(run["policy_info"]["model"], sys.argv[2]), run["policy_info"]["model"]
assert run["policy_info"]["trained.nodes"] == "10-60", run["policy_info"]
assert run["policy_info"]["symmetry"] == "mirror", run["policy_info"]  # the default: 2 views
EOF2
check_bad "the model was trained with uav.speed_mps = 5, this run has 12" --policy=ddqn --uav.speed_mps=12
# Searching (search_width = 16): one plan, every node once, earning at least the greedy decoding's return; in
# a shared pool of 2 UAVs, every node once between them; in the rounds mode, a plan a round.
"$uavsim" "$work/n60.ini" --policy=ddqn --ddqn.search_width=16 --output="$work/search" --quiet >/dev/null ||
  fail "--ddqn.search_width=16 exited $?"
"$uavsim" "$work/n60.ini" --policy=ddqn --fleet.uavs=2 --fleet.mode=shared --ddqn.search_width=16 \
  --output="$work/search-fleet" --quiet >/dev/null || fail "a searching fleet exited $?"
"$uavsim" "$source_dir/scenarios/dynamic-priorities.ini" --policy=ddqn --ddqn.search_width=4 --mission.rounds=5 \
  --output="$work/search-rounds" --quiet >/dev/null || fail "searching in the rounds mode exited $?"
/usr/bin/python3 - "$work/shipped/summary.json" "$work/search/summary.json" "$work/search-fleet/summary.json" \
  "$work/search-rounds/summary.json" <<'EOF2' || fail "the search's runs"
import json, sys
greedy, search, fleet, rounds = (json.load(open(p))["runs"][0] for p in sys.argv[1:])
e = search["evaluation"]
assert sorted(e["order"]) == list(range(1, 61)), e["order"]
assert e["discounted_return"] >= greedy["evaluation"]["discounted_return"], (e, greedy["evaluation"])
assert search["policy_info"]["plans"] == "1" and search["policy_info"]["search_width"] == "16", search["policy_info"]
assert "plans" not in greedy["policy_info"], greedy["policy_info"]
f = fleet["evaluation"]
assert sorted(n for u in f["uavs"] for n in u["order"]) == list(range(1, 61)), f
assert len(rounds["rounds"]) == 5 and rounds["policy_info"]["plans"] == "5", rounds["policy_info"]
EOF2
check_bad "ddqn.symmetry = 'both': must be one of dihedral, mirror, none" --policy=ddqn --ddqn.symmetry=both
fi

finish "CLI"
