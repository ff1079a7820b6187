#!/usr/bin/env bash
# The fleet, the a2g channel and the shared medium through the uavsim command: one UAV with the fixed radio
# gives the outputs of uavsim before them, byte for byte (tests/data/k1-outputs.sha256); the issue's
# command lines run and write what they say; bad values are one line, exit status 2, nothing written.
# Usage: fleet_test.sh BUILD/uavsim SOURCE_DIR
set -uo pipefail
uavsim=$1
source_dir=$2
source "$(dirname "$0")/test_support.sh"

# The outputs' hashes, the timing fields of summary.json set to 0: "RUN FILE SHA256" lines.
normalised_hashes() {
  local dir=$1 run=$2 f
  for f in summary.json episodes.csv trajectory.csv rounds.csv; do
    [[ -f $dir/$f ]] || continue
    printf '%s %s %s\n' "$run" "$f" \
      "$(sed -E 's/"(wall_s|decisions_wall_s|first_decision_wall_s)": [^,]*/"\1": 0/' "$dir/$f" | sha256sum | cut -c1-64)"
  done
}

# ---- one UAV, the fixed radio: byte-identical to before ------------------------------------------------
s1=$source_dir/scenarios/paper-scenario1.ini
s2=$source_dir/scenarios/paper-scenario2.ini
faulty=(--policy=greedy,double-q,optimal,ils,q-learning,random --training.episodes=2000 --nodes.data_bytes=100000
        --uav.hover_timeout_s=20 --faults.silent=2 "--faults.node_off=4 30 90" "--faults.link_down=6 0 120"
        "--faults.link_down=1 50")
declare -A args=([paper1]="$s1" [paper2]="$s2")
# The same outputs whether the new keys are left out or given their defaults (one UAV, any mode).
defaults=(--fleet.uavs=1 --fleet.mode=partition --fleet.partition=sectors --radio.model=fixed --radio.range_m=0
          --radio.environment=high-rise --radio.los=mean --radio.shadowing_db=0 --radio.fading=none
          --radio.rician_k_db=3 --radio.coherence_s=0.2 --radio.in_flight_range_m=0 --radio.rate_step_s=2
          --radio.channels=0)
expected=$(grep -v '^#' "$source_dir/tests/data/k1-outputs.sha256")
for variant in plain defaults; do
  extra=()
  [[ $variant == defaults ]] && extra=("${defaults[@]}")
  got=""
  for run in paper1 paper2; do
    "$uavsim" "${args[$run]}" "${extra[@]}" --quiet --output="$work/$variant-$run" || fail "$variant $run exited $?"
    got+=$(normalised_hashes "$work/$variant-$run" "$run")$'\n'
  done
  "$uavsim" "$s1" "${faulty[@]}" "${extra[@]}" --quiet --output="$work/$variant-faulty" || fail "$variant faulty exited $?"
  got+=$(normalised_hashes "$work/$variant-faulty" faulty)$'\n'
  rounds_extra=()
  [[ $variant == defaults ]] && rounds_extra=(--fleet.uavs=1 --radio.model=fixed --radio.range_m=0)
  "$uavsim" "$source_dir/scenarios/dynamic-priorities.ini" --mission.rounds=20 "${rounds_extra[@]}" --quiet \
    --output="$work/$variant-rounds" || fail "$variant rounds exited $?"
  got+=$(normalised_hashes "$work/$variant-rounds" rounds)
  if [[ $got != "$expected" ]]; then
    fail "$variant: one UAV's outputs differ from before the fleet:"
    diff <(echo "$expected") <(echo "$got")
  fi
done

# ---- the issue's command lines -------------------------------------------------------------------------
"$uavsim" "$s1" --fleet.uavs=4 --fleet.mode=shared --policy=greedy --output="$work/fleet" || fail "fleet run exited $?"
head -1 "$work/fleet/trajectory.csv" | grep -q '^policy,uav,leg,' || fail "trajectory.csv has no uav column"
head -1 "$work/fleet/episodes.csv" | grep -q '^policy,uav,episode,' || fail "episodes.csv has no uav column"
/usr/bin/python3 - "$work/fleet/summary.json" "$work/fleet/trajectory.csv" <<'PY' || fail "fleet summary check"
import csv, json, sys
s = json.load(open(sys.argv[1]))
assert s["fleet"] == {"uavs": 4, "mode": "shared", "bases_m": [[0, 0]] * 4}, s["fleet"]
e = s["runs"][0]["evaluation"]
assert sorted(e["order"]) == [1, 2, 3, 4, 5, 6] and e["served"] == 6, e
assert len(e["uavs"]) == 4
assert sorted(n for u in e["uavs"] for n in u["order"]) == [1, 2, 3, 4, 5, 6]
legs = list(csv.DictReader(open(sys.argv[2])))
assert abs(e["makespan_s"] - max(float(l["service_end_s"]) for l in legs)) < 1e-9
assert abs(e["energy_j"] - sum(u["energy_j"] for u in e["uavs"])) < 1e-6
assert abs(e["duration_s"] - e["makespan_s"]) < 1e-12
for u in e["uavs"]:
    mine = [l for l in legs if int(l["uav"]) == u["uav"]]
    assert [int(l["to"]) for l in mine] == u["order"], (u, mine)
    assert abs(sum(float(l["distance_m"]) for l in mine) - u["distance_m"]) < 1e-6
delays = e["service_delay_s"]
assert all(d is not None for d in delays)
# The fleet's delays per priority are over every node.
prio = [n["priority"] for n in s["nodes"]]
for p, mean in e["mean_delay_s_by_priority"].items():
    mine = [d for d, q in zip(delays, prio) if q == int(p)]
    assert abs(mean - sum(mine) / len(mine)) < 1e-9
assert len(s["runs"][0]["nodes_at_end"]) == 6
PY
out=$("$uavsim" "$s1" --fleet.uavs=2 --policy=greedy) || fail "fleet table exited $?"
grep -q '2 UAVs, shared pool' <<<"$out" || fail "fleet table: no header: $out"
grep -q 'makespan_s  order by UAV' <<<"$out" || fail "fleet table: no makespan column: $out"

"$uavsim" "$s1" --radio.model=a2g --radio.environment=urban --uav.altitude_m=100 --nodes.data_bytes=1000000 \
  --policy=greedy --output="$work/a2g" || fail "a2g run exited $?"
/usr/bin/python3 - "$work/a2g/summary.json" "$work/a2g/trajectory.csv" <<'PY' || fail "a2g check"
import csv, json, sys
s = json.load(open(sys.argv[1]))
r = s["radio"]
assert r["model"] == "a2g" and r["environment"] == "urban" and r["altitude_m"] == 100, r
# urban at 100 m, right below: 18114858.7735 bit/s (tests/fleet_model_test.cpp by hand).
assert abs(r["rate_below_bps"] - 18114858.7735) < 1e-3, r
for leg in csv.DictReader(open(sys.argv[2])):
    hover = float(leg["service_end_s"]) - float(leg["arrive_s"])
    assert abs(hover - 8e6 / 18114858.7735) < 1e-9, hover
PY
# The altitude's default with a2g is 100 m.
"$uavsim" "$s1" --radio.model=a2g --policy=greedy --output="$work/a2g-default" || fail "a2g default exited $?"
grep -q '"altitude_m": 100' "$work/a2g-default/summary.json" || fail "a2g's default altitude is not 100 m"

"$uavsim" "$s1" --fleet.uavs=2 --radio.model=a2g --radio.range_m=60 --nodes.data_bytes=500000 --policy=greedy \
  --output="$work/range" || fail "range run exited $?"
head -1 "$work/range/trajectory.csv" | grep -q ',uploaded_bytes,in_range$' || fail "trajectory.csv has no in_range column"
grep -q '"collected_in_range"' "$work/range/summary.json" || fail "summary.json has no collected_in_range"

# ---- bad values: one line, exit status 2, nothing written ----------------------------------------------
check_bad() {
  local expect=$1
  shift
  expect_bad "$expect" "$work/bad" "$uavsim" "$s1" "$@" --output="$work/bad"
}
check_bad "command line: fleet.uavs = '0': must be in 1..64" --fleet.uavs=0
check_bad "fleet.uavs = 'x'" --fleet.uavs=x
check_bad "fleet.mode = 'pool': must be one of shared, partition" --fleet.mode=pool
check_bad "fleet.partition = 'voronoi': must be one of kmeans, sectors" --fleet.partition=voronoi
check_bad "fleet.base = '1 2': given 1 times for fleet.uavs = 2" --fleet.uavs=2 "--fleet.base=1 2"
check_bad "fleet.base = '1'" --fleet.uavs=1 --fleet.base=1
check_bad "fleet.uavs = '3': the rounds mode" --fleet.uavs=3 --mission.mode=rounds
check_bad "fleet.uavs = '3': a fleet trains in the simulation" --fleet.uavs=3 --training.engine=model
check_bad "fleet.uavs = '7': the partition mode gives every UAV at least one node" --fleet.uavs=7 --fleet.mode=partition
check_bad "radio.model = 'lte': must be one of fixed, a2g" --radio.model=lte
check_bad "radio.environment = 'rural': must be one of suburban, urban, dense-urban, high-rise" --radio.environment=rural
check_bad "radio.bandwidth_hz = '0': must be > 0" --radio.bandwidth_hz=0
check_bad "radio.frequency_hz = '-2e9': must be > 0" --radio.frequency_hz=-2e9
check_bad "radio.range_m = '-1': must be >= 0" --radio.range_m=-1
check_bad "uav.altitude_m = '-5': must be >= 0" --uav.altitude_m=-5
check_bad "uav.altitude_m = '0': must be > 0 with radio.model = a2g" --radio.model=a2g --uav.altitude_m=0
check_bad "radio.range_m = '50': the shared medium does not combine with [faults]" --radio.range_m=50 --faults.silent=2
check_bad "radio.range_m = '50': optimal's dynamic programme does not model the shared medium" --radio.range_m=50 --policy=optimal
check_bad "radio.model = 'a2g': the a2g channel sets the links of the platform built in code" --radio.model=a2g \
  --platform="$source_dir/platforms/paper-field.xml"
check_bad "--policy-out holds one UAV's tables" --fleet.uavs=2 --policy=double-q --policy-out="$work/bad.json"
# The random channel, collection in flight and interference (issue 25): bad values, and what they do not cover.
check_bad "radio.los = 'sometimes': must be one of mean, random" --radio.los=sometimes
check_bad "radio.fading = 'nakagami': must be one of none, rayleigh, rician" --radio.fading=nakagami
check_bad "radio.shadowing_db = '-3': must be in [0, 40]" --radio.shadowing_db=-3
check_bad "radio.coherence_s = '0': must be in [0.001, 3600]" --radio.coherence_s=0
check_bad "radio.rate_step_s = 'nan'" --radio.rate_step_s=nan
check_bad "radio.channels = '65': must be in 0..64" --radio.channels=65
check_bad "radio.fading = 'rayleigh': needs radio.model = a2g" --radio.fading=rayleigh
check_bad "radio.shadowing_db = '4': needs radio.model = a2g" --radio.shadowing_db=4
check_bad "radio.los = 'random': the random channel does not combine with the shared medium" --radio.model=a2g \
  --radio.los=random --radio.range_m=30
check_bad "radio.in_flight_range_m = '50': collection in flight does not combine with [faults]" --radio.in_flight_range_m=50 \
  --faults.silent=2
check_bad "radio.in_flight_range_m = '50': collection in flight does not combine with the random channel" --radio.model=a2g \
  --radio.fading=rician --radio.in_flight_range_m=50
check_bad "radio.channels = '1': needs radio.model = a2g" --radio.channels=1 --fleet.uavs=2
# In a file, the error names the file and the line.
printf 'policy = greedy\n[nodes]\nnode = 1 1 1\n[fleet]\nuavs = 2\nbase = 0 0\n' >"$work/bases.ini"
expect_bad "bases.ini:6: fleet.base = '0 0': given 1 times for fleet.uavs = 2" "$work/bad" "$uavsim" "$work/bases.ini" \
  --output="$work/bad"

finish fleet
