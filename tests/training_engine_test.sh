#!/usr/bin/env bash
# [training] engine = model against engine = simulation on the paper's scenarios (scenario 1 with greedy
# and double-q; scenario 2 with greedy and the three weight sets of DQL1-3), at the paper's schedule: with
# no data to upload the two engines train on the same numbers, so they must give the same training
# episodes and the same evaluation (orders exactly, numbers to 1e-9), and say which engine trained. And
# with data that the nodes sense while they wait (the model's service time follows what each node holds
# on the UAV's arrival, the simulation's node uploads its buffer): the same again, on a shorter schedule;
# and under the random channel, whose draws both engines share.
# Both engines share the cost code, so their agreement alone would not catch a mistake in it: each is also
# held to values worked out by hand from the paper's formulas on a three-node layout (below).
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
  "random|$source_dir/scenarios/paper-scenario1.ini --nodes.data_bytes=200000 --radio.model=a2g --radio.bandwidth_hz=200000 --radio.los=random --radio.shadowing_db=6 --radio.fading=rician --radio.coherence_s=0.01 --training.episodes=2000 --training.epsilon_hold=250 --training.epsilon_zero=1600"
)
for entry in "${runs[@]}"; do
  name=${entry%%|*}
  read -r -a args <<<"${entry#*|}"
  for engine in simulation model; do
    "$uavsim" "${args[@]}" --policy=greedy,double-q --training.engine=$engine --output="$work/$name-$engine" ||
      fail "$name engine=$engine exited $?"
  done
  /usr/bin/python3 - "$work/$name-simulation" "$work/$name-model" "$name" <<'PY' || fail "$name: the engines differ"
import csv, json, math, sys
sim_dir, model_dir, name = sys.argv[1:4]
# Under the random channel (issue 25: random LoS, shadowing, Rician block fading, at the default latency 0)
# both engines draw the same channel upload by upload, so the training episodes agree as above; the
# evaluation does not draw alike: in the simulation it follows the training's uploads, after the model
# engine's training none (docs/fleet.md), so only greedy's (no training) and the orders are compared.
random_channel = name == "random"
sim, model = (json.load(open(d + "/summary.json")) for d in (sim_dir, model_dir))
def close(a, b):
    return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9)
for s, m in zip(sim["runs"], model["runs"], strict=True):
    assert s["training"]["engine"] == "simulation", s["training"]
    assert m["training"]["engine"] == "model", m["training"]
    assert s["episodes"] == m["episodes"] and s["training"]["decisions"] == m["training"]["decisions"]
    se, me = s["evaluation"], m["evaluation"]
    assert se["order"] == me["order"], (s["policy"], se["order"], me["order"])
    if random_channel and s["episodes"] > 0:
        continue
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

# Both engines against numbers worked out here from the paper's formulas, not from uavsim's cost code (so
# that the agreement above is not the only check): three nodes at chosen coordinates, greedy and the exact
# optimum, summary.json's evaluation against P(V) with Table I, eq. 5 and gamma = 0.95 written out below
# (tests/hand_values_test.cpp does the same for the simulation's records, leg by leg).
hand=(--nodes.node="0 60 1" --nodes.node="80 60 2" --nodes.node="80 0 4" --nodes.data_bytes=12500
      --radio.rate_bps=250000 --radio.latency_s=0.01 --policy=greedy,optimal,double-q)
for engine in simulation model; do
  "$uavsim" "${hand[@]}" --training.engine=$engine --output="$work/hand-$engine" || fail "hand engine=$engine exited $?"
  /usr/bin/python3 - "$work/hand-$engine/summary.json" <<'PY' || fail "engine=$engine: not the values worked out by hand"
import itertools, json, math, sys
def power_w(v):  # Zeng et al. eq. 12, the paper's Table I
    p0, pi, u, v0, d0, rho, s, a = 29.4, 206.5, 96.0, 7.5, 0.9, 1.225, 0.1, 0.181
    return (p0 * (1 + 3 * v * v / u**2) + pi * math.sqrt(math.sqrt(1 + v**4 / (4 * v0**4)) - v * v / (2 * v0**2))
            + 0.5 * d0 * rho * s * a * v**3)
where, priority, hover_s = [(0, 0), (0, 60), (80, 60), (80, 0)], [1, 2, 4], 12500 * 8 / 250000 + 0.01
def tour(order):  # 1-based nodes; eq. 5 per step, each step's flight at P(5), hover at P(0)
    at, waiting, t, out = 0, list(priority), 0.0, dict(revenue=0.0, discounted_return=0.0, energy_j=0.0, distance_m=0.0)
    for k, node in enumerate(order):
        d = math.dist(where[at], where[node]); t_s = d / 5 + hover_s; e = power_w(5) * d / 5 + power_w(0) * hover_s
        r = 30 * waiting[node - 1] - 7.5 * (sum(waiting) - waiting[node - 1]) * t_s - 0.1 * e
        out["revenue"] += r; out["discounted_return"] += 0.95**k * r; out["energy_j"] += e; out["distance_m"] += d
        t += t_s; waiting[node - 1] = 0; at = node
    out["duration_s"] = t
    return out
best = max(itertools.permutations([1, 2, 3]), key=lambda o: tour(o)["discounted_return"])
assert list(best) == [3, 2, 1], best
runs = {r["policy"]: r["evaluation"] for r in json.load(open(sys.argv[1]))["runs"]}
for policy, order in (("greedy", [1, 2, 3]), ("optimal", [3, 2, 1]), ("double-q", [3, 2, 1])):
    assert runs[policy]["order"] == order, (policy, runs[policy]["order"], order)
    for key, value in tour(order).items():
        assert math.isclose(runs[policy][key], value, rel_tol=1e-9), (policy, key, runs[policy][key], value)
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
