#!/usr/bin/env bash
# [training] engine = model against engine = simulation on the paper's scenarios (scenario 1 with greedy
# and double-q; scenario 2 with greedy and the three weight sets of DQL1-3), at the paper's schedule: with
# no data to upload the two engines train on the same numbers, so they must give the same training
# episodes and the same evaluation (orders exactly, numbers to 1e-9), and say which engine trained. And
# with data that the nodes sense while they wait (the model's service time follows what each node holds
# on the UAV's arrival, the simulation's node uploads its buffer): the same again, on a shorter schedule.
# Usage: training_engine_test.sh BUILD/uavsim SOURCE_DIR
set -uo pipefail
uavsim=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

runs=(
  "s1|$source_dir/scenarios/paper-scenario1.ini"
  "s2|$source_dir/scenarios/paper-scenario2.ini"
  "dql1|$source_dir/scenarios/paper-scenario2.ini --revenue.w1=30000"
  "dql2|$source_dir/scenarios/paper-scenario2.ini --revenue.w2=750"
  "dql3|$source_dir/scenarios/paper-scenario2.ini --revenue.w3=100"
  "sensing|$source_dir/scenarios/paper-scenario1.ini --nodes.data_bytes=20000 --nodes.generation_bps=8000 --training.episodes=2000 --training.epsilon_hold=250 --training.epsilon_zero=1600"
)
for entry in "${runs[@]}"; do
  name=${entry%%|*}
  read -r -a args <<<"${entry#*|}"
  for engine in simulation model; do
    "$uavsim" "${args[@]}" --policy=greedy,double-q --training.engine=$engine --output="$work/$name-$engine" ||
      fail "$name engine=$engine exited $?"
  done
  /usr/bin/python3 - "$work/$name-simulation" "$work/$name-model" <<'PY' || fail "$name: the engines differ"
import csv, json, math, sys
sim_dir, model_dir = sys.argv[1:3]
sim, model = (json.load(open(d + "/summary.json")) for d in (sim_dir, model_dir))
def close(a, b):
    return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9)
for s, m in zip(sim["runs"], model["runs"], strict=True):
    assert s["training"]["engine"] == "simulation", s["training"]
    assert m["training"]["engine"] == "model", m["training"]
    assert s["episodes"] == m["episodes"] and s["training"]["decisions"] == m["training"]["decisions"]
    se, me = s["evaluation"], m["evaluation"]
    assert se["order"] == me["order"], (s["policy"], se["order"], me["order"])
    for key in ("revenue", "discounted_return", "energy_j", "distance_m", "duration_s"):
        assert close(se[key], me[key]), (s["policy"], key, se[key], me[key])
    for a, b in zip(se["service_delay_s"], me["service_delay_s"], strict=True):
        assert close(a, b), (s["policy"], "service_delay_s", a, b)
episodes = sim["runs"][1]["episodes"]
assert [r["episodes"] for r in sim["runs"]] == [0, episodes] and episodes in (2000, 8000)
rows = [list(csv.reader(open(d + "/episodes.csv"))) for d in (sim_dir, model_dir)]
assert len(rows[0]) == len(rows[1]) == episodes + 1
for a, b in zip(*rows):
    if a[0] == "policy":
        continue
    assert a[:3] == b[:3] and a[7] == b[7], (a, b)
    for x, y in zip(a[3:7], b[3:7]):
        assert close(float(x), float(y)), (a, b)
PY
done

# A bad value is one line naming the key, exit status 2.
err=$("$uavsim" --training.engine=gpu 2>&1 >/dev/null)
[[ $? -eq 2 ]] || fail "--training.engine=gpu: status"
grep -qF "training.engine = 'gpu': must be simulation or model" <<<"$err" || fail "--training.engine=gpu: $err"
"$uavsim" --training.engine=model --training.episodes=100 --training.epsilon_hold=10 --training.epsilon_zero=80 |
  grep -q '^paper-scenario-1: 6 nodes, seed 1, learners trained in the model (no SimGrid)$' ||
  fail "the table does not say the learners trained in the model"

if ((failures)); then
  echo "$failures failure(s)"
  exit 1
fi
echo "all training-engine checks passed"
