#!/usr/bin/env bash
# End-to-end tests of the uavsim command: outputs, reproducibility, exit statuses, nothing written on
# failure. Usage: cli_test.sh BUILD/uavsim SOURCE_DIR
set -uo pipefail
uavsim=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
quick=(--training.episodes=600 --training.epsilon_hold=100 --training.epsilon_zero=500)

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
head -1 "$work/a/episodes.csv" | grep -qx 'policy,episode,epsilon,revenue,energy_j,distance_m,duration_s,order' ||
  fail "episodes.csv header"
[[ $(grep -c '^optimal,' "$work/a/trajectory.csv") -eq 6 ]] || fail "trajectory.csv: optimal should have 6 legs"

# A different seed gives different training.
"$uavsim" "$source_dir/scenarios/paper-scenario2.ini" "${quick[@]}" --policy=double-q --seed=2 --output="$work/c" ||
  fail "seed 2 run"
cmp -s <(grep '^double-q' "$work/a/episodes.csv") "$work/c/episodes.csv" && fail "seed 2 gave the same episodes"

# Bad input: exit status 2, one line on stderr, nothing written.
check_bad() {
  local expect=$1
  shift
  local err status
  err=$("$uavsim" "$@" --output="$work/bad" 2>&1 >/dev/null)
  status=$?
  [[ $status -eq 2 ]] || fail "$* exited $status, expected 2"
  [[ $(wc -l <<<"$err") -eq 1 ]] || fail "$*: stderr is not one line: $err"
  grep -qF -- "$expect" <<<"$err" || fail "$*: '$err' lacks '$expect'"
  [[ ! -e "$work/bad" ]] || fail "$*: wrote $work/bad"
}
printf '[uav]\nspeed_mps = 5\nwings = 4\n[nodes]\nnode = 1 1 1\n' > "$work/unknown.ini"
check_bad "unknown.ini:3: unknown key 'uav.wings'" "$work/unknown.ini"
check_bad "uav.speed_mps = '-5': must be > 0" --uav.speed_mps=-5
check_bad "unknown policy 'dqn'" --policy=greedy,dqn
check_bad "double_q.selector = 'x'" --double_q.selector=x
check_bad "cannot read scenario file" "$work/none.ini"
check_bad "no such platform file" --platform="$work/none.xml"
check_bad "unrecognised option '--wings=2'" --wings=2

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

if ((failures)); then
  echo "$failures failure(s)"
  exit 1
fi
echo "all CLI checks passed"
