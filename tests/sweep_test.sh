#!/usr/bin/env bash
# End-to-end tests of uavsim sweep (through GNU parallel) and uavsim generate: the gathered numbers equal
# single runs of the same settings, resume redoes only the incomplete runs, a failed run is reported with
# its command and error, bad arguments exit 2 with one line, progress only on a terminal.
# Usage: sweep_test.sh BUILD/uavsim SOURCE_DIR PLUGIN.so (a policy plugin, tests/module's fixture-good)
set -uo pipefail
uavsim=$(realpath "$1")
source_dir=$2
plugin=$3
source "$(dirname "$0")/test_support.sh"
# What a program printed on a terminal under script(1), without script's own header and footer lines.
# The commands run there end with `echo END`, so that a recording that failed cannot pass for silence.
printed() { grep -v -e '^Script started on' -e '^Script done on' -e '^$' -e '^END' "$1"; }
recorded() { grep -q '^END' "$1" || fail "script(1) recorded nothing in $1"; }
quick=(--training.episodes=800 --training.epsilon_hold=100 --training.epsilon_zero=600)
scenario2=$source_dir/scenarios/paper-scenario2.ini

# ---- a sweep of 8 runs, checked against the same runs made one by one -----------------------------------
sweep=(sweep "$scenario2" --output="$work/s" --vary revenue.w1=30,30000 --seeds 1-4 --jobs 2 "${quick[@]}")
"$uavsim" "${sweep[@]}" >"$work/table.txt" 2>"$work/err.txt" || fail "sweep exited $?: $(cat "$work/err.txt")"
[[ $(ls -d "$work"/s/runs/*/seed-* | wc -l) -eq 8 ]] || fail "expected 8 run directories"
grep -q '^revenue.w1=30000  double-q     4 ' "$work/table.txt" || fail "summary table: $(cat "$work/table.txt")"
grep -q $'\r' "$work/err.txt" && fail "progress bar drawn although stderr is not a terminal"
for w1 in 30 30000; do
  for seed in 1 2 3 4; do
    "$uavsim" "$scenario2" "${quick[@]}" --revenue.w1=$w1 --seed=$seed --output="$work/single/$w1-$seed" ||
      fail "single run w1=$w1 seed=$seed"
  done
done
/usr/bin/python3 - "$work" <<'PY' || fail "gathered numbers differ from the single runs"
import csv, json, math, statistics, sys
work = sys.argv[1]
rows = list(csv.DictReader(open(f"{work}/s/runs.csv")))
assert len(rows) == 16, len(rows)
metrics = ["revenue", "discounted_return", "energy_j", "distance_m", "duration_s"]
for row in rows:
    single = json.load(open(f"{work}/single/{row['revenue.w1']}-{row['seed']}/summary.json"))
    run = next(r for r in single["runs"] if r["policy"] == row["policy"])
    e = run["evaluation"]
    for m in metrics:
        assert float(row[m]) == e[m], (row["combination"], row["seed"], m, row[m], e[m])
    for p, delay in e["mean_delay_s_by_priority"].items():
        assert float(row[f"mean_delay_s_p{p}"]) == delay
    served = [d for d in e["service_delay_s"] if d is not None]
    assert math.isclose(float(row["mean_delay_s"]), sum(served) / len(served), rel_tol=1e-12)
    assert row["order"] == " ".join(map(str, e["order"])), (row["order"], e["order"])
    assert int(row["episodes"]) == run["episodes"]
    assert row["run_dir"] == f"runs/revenue.w1={row['revenue.w1']}/seed-{row['seed']}"
# summary.csv: mean and Student-t 95% CI over the 4 seeds (t(0.975, 3) = 3.182446305284263).
summary = list(csv.DictReader(open(f"{work}/s/summary.csv")))
for s in summary:
    values = [float(r[s["metric"]]) for r in rows
              if r["combination"] == s["combination"] and r["policy"] == s["policy"]]
    assert int(s["n"]) == len(values) == 4
    mean = statistics.fmean(values)
    half = 3.182446305284263 * statistics.stdev(values) / 2
    assert math.isclose(float(s["mean"]), mean, rel_tol=1e-12, abs_tol=1e-9), (s, mean)
    assert math.isclose(float(s["ci95_half_width"]), half, rel_tol=1e-9, abs_tol=1e-9), (s, half)
assert {(s["combination"], s["policy"]) for s in summary} == {
    (f"revenue.w1={w}", p) for w in ("30", "30000") for p in ("greedy", "double-q")}
sweep = json.load(open(f"{work}/s/sweep.json"))
assert len(sweep["runs"]) == 8 and sweep["vary"] == [{"key": "revenue.w1", "values": ["30", "30000"]}]
assert "nodes_alive" not in rows[0], "an episodes-mode sweep has mission columns"
PY

# ---- a rounds-mode sweep gathers the mission's totals, the rounds' own metrics included -------------------
mission=(sweep "$source_dir/scenarios/dynamic-priorities.ini" --output="$work/m" --seeds 1-2 --jobs 2
         --policy=greedy,double-q "${quick[@]}" --mission.rounds=12 --mission.replan_episodes=200
         --nodes.generation_bps=8 --nodes.buffer_bytes=400)
"$uavsim" "${mission[@]}" >/dev/null 2>"$work/err.txt" || fail "rounds sweep exited $?: $(cat "$work/err.txt")"
/usr/bin/python3 - "$work" <<'PY' || fail "the rounds sweep's gathered numbers differ from its runs' mission_totals"
import csv, json, sys
work = sys.argv[1]
rows = list(csv.DictReader(open(f"{work}/m/runs.csv")))
assert len(rows) == 4, len(rows)
for row in rows:
    run = next(r for r in json.load(open(f"{work}/m/{row['run_dir']}/summary.json"))["runs"] if r["policy"] == row["policy"])
    t = run["mission_totals"]
    for m in ("revenue", "energy_j", "served", "failures", "battery_swaps", "collected_bytes", "lost_bytes",
              "nodes_alive", "mean_age_of_information_s"):
        assert float(row[m]) == t[m], (row["policy"], row["seed"], m, row[m], t[m])
    assert t["rounds"] == 12 and t["served"] + t["failures"] == sum(len(r["order"]) for r in run["rounds"])
    assert t["lost_bytes"] > 0, "the 400-byte buffers should overflow between rounds"
metrics = {s["metric"] for s in csv.DictReader(open(f"{work}/m/summary.csv"))}
assert {"nodes_alive", "lost_bytes", "mean_age_of_information_s", "battery_swaps"} <= metrics, metrics
PY
# A rounds-mode run without its rounds.csv is incomplete: resuming runs it again, and only it.
rm "$work/m/runs/base/seed-2/rounds.csv"
"$uavsim" "${mission[@]}" >/dev/null 2>"$work/err.txt" || fail "resumed rounds sweep exited $?"
grep -q '2 runs, 1 complete; running 1 ' "$work/err.txt" || fail "rounds resume: $(cat "$work/err.txt")"
[[ -s "$work/m/runs/base/seed-2/rounds.csv" ]] || fail "rounds resume: rounds.csv not written again"

# ---- resume: only the run whose output is gone runs again -------------------------------------------------
cp "$work/s/runs.csv" "$work/runs-before.csv"
stamp() { stat -c '%i %Y.%y' "$work"/s/runs/*/seed-*/summary.json; }
victim="$work/s/runs/revenue.w1=30000/seed-3"
rm "$victim/summary.json"
before=$(stamp)
"$uavsim" "${sweep[@]}" >/dev/null 2>"$work/err.txt" || fail "resumed sweep exited $?"
grep -q '8 runs, 7 complete; running 1 ' "$work/err.txt" || fail "resume: $(cat "$work/err.txt")"
[[ $(wc -l <"$work/s/jobs.txt") -eq 1 ]] || fail "resume: jobs.txt should hold one run"
grep -qF "$victim" "$work/s/jobs.txt" || fail "resume: jobs.txt does not run $victim"
[[ $(tail -n +2 "$work/s/joblog.txt" | wc -l) -eq 1 ]] || fail "resume: GNU parallel ran more than one job"
after=$(stamp)
[[ $(diff <(echo "$before") <(echo "$after") | grep -c '^>') -eq 1 ]] || fail "resume: other runs were rewritten"
cmp -s "$work/runs-before.csv" "$work/s/runs.csv" || fail "resume: runs.csv changed"
# A run stopped by SIGINT wrote its outputs, saying interrupted: it runs again.
interrupted="$work/s/runs/revenue.w1=30/seed-2"
/usr/bin/python3 - "$interrupted/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["interrupted"] = True
json.dump(s, open(sys.argv[1], "w"))
PY
"$uavsim" "${sweep[@]}" >/dev/null 2>"$work/err.txt" || fail "sweep after an interruption exited $?"
grep -q '8 runs, 7 complete; running 1 ' "$work/err.txt" || fail "interrupted run: $(cat "$work/err.txt")"
grep -qF "$interrupted" "$work/s/jobs.txt" || fail "interrupted run: jobs.txt does not run $interrupted"
grep -q '"interrupted": false' "$interrupted/summary.json" || fail "interrupted run: not redone"
# Nothing to do: nothing runs, the results are gathered again.
"$uavsim" "${sweep[@]}" --quiet >/dev/null 2>"$work/err.txt" || fail "complete sweep exited $?"
[[ -s "$work/err.txt" ]] && fail "--quiet sweep wrote to stderr: $(cat "$work/err.txt")"
# A changed setting for the runs is another sweep: every run is redone.
"$uavsim" "${sweep[@]}" --training.alpha=0.4 >/dev/null 2>"$work/err.txt" || fail "changed sweep exited $?"
grep -q '8 runs, 0 complete' "$work/err.txt" || fail "changed setting: $(cat "$work/err.txt")"

# ---- a failing run is reported with its command and error, and nothing is gathered ------------------------
echo '<platform' >"$work/broken.xml"
"$uavsim" sweep --output="$work/f" --vary revenue.w2=1,2 --case good: --case broken:platform="$work/broken.xml" \
  "${quick[@]}" >"$work/out.txt" 2>"$work/err.txt"
status=$?
[[ $status -eq 1 ]] || fail "failing sweep exited $status, expected 1"
[[ $(grep -c 'failed with exit status 2' "$work/err.txt") -eq 2 ]] || fail "failures not reported: $(cat "$work/err.txt")"
grep -qF "command: '$uavsim'" "$work/err.txt" || fail "failure report lacks the command"
grep -qF "platform = '$work/broken.xml': cannot load" "$work/err.txt" || fail "failure report lacks the error"
grep -q '2 of 4 runs incomplete; nothing gathered' "$work/err.txt" || fail "failure summary: $(cat "$work/err.txt")"
[[ -e "$work/f/runs.csv" || -e "$work/f/summary.csv" ]] && fail "a failed sweep wrote gathered files"
[[ -f "$work/f/runs/good,revenue.w2=2/seed-1/summary.json" ]] || fail "the good runs of a failed sweep are kept"
# --gather-only runs nothing and reports the same runs.
"$uavsim" sweep --output="$work/f" --vary revenue.w2=1,2 --case good: --case broken:platform="$work/broken.xml" \
  "${quick[@]}" --gather-only >/dev/null 2>"$work/err.txt"
[[ $? -eq 1 ]] || fail "--gather-only with failed runs should exit 1"
[[ $(grep -c 'failed with exit status 2' "$work/err.txt") -eq 2 ]] || fail "--gather-only report: $(cat "$work/err.txt")"

# ---- bad arguments: exit 2, one line, nothing written ---------------------------------------------------
check_bad() {
  local expect=$1
  shift
  expect_bad "$expect" "" "$uavsim" sweep "$@"
}
check_bad "--output=DIR is required" --vary revenue.w1=1,2
check_bad "run revenue.w1=abc seed 1: command line: revenue.w1 = 'abc': not a number" --output="$work/b" --vary revenue.w1=1,abc --seeds 1-2
check_bad "--seeds=3-1: range '3-1' runs backwards" --output="$work/b" --seeds 3-1
check_bad "--engine=pbs: must be parallel or slurm" --output="$work/b" --engine=pbs
check_bad "--jobs=0: must be a positive integer" --output="$work/b" --jobs=0
check_bad "cannot read scenario file '$work/none.ini'" "$work/none.ini" --output="$work/b"
check_bad "unrecognised option '--uav.wings=2'" --output="$work/b" --uav.wings=2
check_bad "revenue.w1 is set both by --revenue.w1 and by --vary revenue.w1" --output="$work/b" --vary revenue.w1=1 --revenue.w1=2
check_bad "--submit needs --engine=slurm" --output="$work/b" --submit
check_bad "not a writable directory" --output="$work/table.txt/x"
[[ -e "$work/b" ]] && fail "a refused sweep wrote $work/b"
# Values that only a run's own start refuses (its policies' options, its decision problem) stop the sweep
# too, before the good combination ahead of them runs: one line naming the combination, the seed and the
# key; no directory at all.
for bad in "double_q.selector=bogus|run bad seed 1: command line: double_q.selector = 'bogus': must be one of" \
           "uav.battery_j=10|run bad seed 1: command line: uav.battery_j = '10': node-" \
           "double_q.bogus=1|run bad seed 1: command line: unrecognised option '--double_q.bogus=1'"; do
  expect_bad "${bad#*|}" "$work/c" "$uavsim" sweep --output="$work/c" --case good:revenue.w1=30 --case "bad:${bad%%|*}" \
    --seeds=1-2 "${quick[@]}"
done
help_text=$("$uavsim" sweep --help) || fail "sweep --help exited $?"
grep -q -- '--vary' <<<"$help_text" || fail "sweep --help lacks --vary"
help_text=$("$uavsim" generate --help) || fail "generate --help exited $?"
grep -q -- '--cells' <<<"$help_text" || fail "generate --help lacks --cells"

# ---- progress: a bar on a terminal, nothing with --quiet --------------------------------------------------
# (script(1) gives the command a terminal; its own stdin must be open, or it records nothing.)
rm "$work"/s/runs/revenue.w1=30/seed-*/summary.json
script -qec "$(printf '%q ' "$uavsim" "${sweep[@]}" --training.alpha=0.4) >/dev/null" "$work/tty.txt" </dev/null >/dev/null ||
  fail "sweep under a terminal exited $?"
grep -q 'sweep  \[' "$work/tty.txt" || fail "no progress bar on a terminal: $(cat -v "$work/tty.txt")"
grep -q '4/4  100%.*runs/s' "$work/tty.txt" || fail "progress bar lacks the count and rate: $(cat -v "$work/tty.txt")"
rm "$work"/s/runs/revenue.w1=30/seed-*/summary.json
script -qec "$(printf '%q ' "$uavsim" "${sweep[@]}" --training.alpha=0.4 --quiet) >/dev/null; echo END" "$work/tty.txt" </dev/null >/dev/null
recorded "$work/tty.txt"
[[ -n $(printed "$work/tty.txt") ]] && fail "--quiet sweep on a terminal printed: $(cat -v "$work/tty.txt")"
# Training with --quiet on a terminal prints nothing either.
script -qec "$(printf '%q ' "$uavsim" --training.episodes=300 --quiet) >/dev/null; echo END" "$work/tty.txt" </dev/null >/dev/null
recorded "$work/tty.txt"
[[ -n $(printed "$work/tty.txt") ]] && fail "--quiet run on a terminal printed: $(cat -v "$work/tty.txt")"

# ---- the generator: deterministic, atomic, checked; its scenarios run in a sweep --------------------------
for seed in 1 2; do
  "$uavsim" generate --nodes=5 --seed=$seed --policy=greedy,optimal --revenue.w2=10 --output="$work/gen/l$seed.ini" ||
    fail "generate seed $seed exited $?"
done
"$uavsim" generate --nodes=5 --seed=1 --policy=greedy,optimal --revenue.w2=10 | cmp -s - "$work/gen/l1.ini" ||
  fail "generate is not deterministic (or stdout differs from --output)"
cmp -s "$work/gen/l1.ini" "$work/gen/l2.ini" && fail "two seeds gave the same layout"
[[ $(grep -c '^node = ' "$work/gen/l1.ini") -eq 5 ]] || fail "generated file lacks 5 nodes"
[[ $(ls "$work/gen") == *tmp* ]] && fail "generate left a temporary file"
"$uavsim" sweep "$work"/gen/l1.ini "$work"/gen/l2.ini --output="$work/g" --seeds=1-2 --quiet >"$work/table.txt" ||
  fail "sweep over generated scenarios exited $?"
[[ $(grep -c '^l[12] ' "$work/table.txt") -eq 4 ]] || fail "sweep over generated scenarios: $(cat "$work/table.txt")"
check_generate_bad() {
  local expect=$1
  shift
  local err status
  err=$("$uavsim" generate "$@" --output="$work/bad.ini" 2>&1 >/dev/null)
  status=$?
  [[ $status -eq 2 ]] || fail "generate $* exited $status, expected 2"
  [[ $(wc -l <<<"$err") -eq 1 ]] || fail "generate $*: stderr is not one line: $err"
  grep -qF -- "$expect" <<<"$err" || fail "generate $*: '$err' lacks '$expect'"
  [[ -e "$work/bad.ini" ]] && fail "generate $*: wrote a file"
}
check_generate_bad "--nodes=37: more nodes than the 36 cells of the grid" --nodes=37
check_generate_bad "--cells=3y: not an integer" --cells=3y
check_generate_bad "--priorities=0-2: must be LOW-HIGH" --priorities=0-2
check_generate_bad "command line: revenue.w1 = 'x': not a number" --revenue.w1=x
check_generate_bad "unrecognised option '--wings=3'" --wings=3

# ---- a plugin's policy in a sweep: the sweep loads it to check the runs, and each run loads it ---------------
"$uavsim" sweep --output="$work/p" --plugin="$plugin" --policy=fixture-index --fixture_index.order=ascending \
  --seeds=1-2 --quiet >"$work/table.txt" 2>"$work/err.txt" || fail "plugin sweep exited $?: $(cat "$work/err.txt")"
[[ $(grep -c '^base  *fixture-index  *2 ' "$work/table.txt") -eq 1 ]] || fail "plugin sweep: $(cat "$work/table.txt")"
grep -q ',fixture-index,0,.*,1 2 3 4 5 6,' "$work/p/runs.csv" || fail "plugin sweep: not in index order: $(cat "$work/p/runs.csv")"

finish sweep
