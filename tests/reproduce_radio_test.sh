#!/usr/bin/env bash
# scripts/reproduce-radio --quick into a temporary directory: it writes its data and the block of
# docs/radio.md, leaves the committed docs/radio.md alone, and its rows are the committed data's rows for the
# same runs (docs/radio/data, written by a full run): the committed numbers come from runs. It also checks
# the trade-off the page reports: with megabytes a node, collecting in flight saves energy. The ddqn rows trained
# by the script (uavsim train, seconds of it in the quick run) are checked for what they are: their models exist,
# were fine-tuned from the shipped model, and are the ones their runs served; their rows are their runs'
# summaries; and the committed page's table of the random channel is its committed data's means and intervals.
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
        if r.get("policy", "").startswith("ddqn (trained"):
            continue  # the quick run's models trained for seconds: checked below, not against the full run's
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

# The trained ddqn rows. Quick run: each model exists, is a ddqn model fine-tuned from the shipped one (the
# FNV-1a hash of models/ddqn.json, computed here) on the study's 20-node layouts, and moved away from it; each
# trained row's run served it (policy_info names the file and carries its training record) and the row is that
# run's evaluation. Committed: the same for the models beside the data, every (field, seed) of the full run has
# both trained rows, and the page's table of the random channel is the committed rows' means and 95% t
# intervals, recomputed here.
/usr/bin/python3 - "$work/out" "$work/runs/runs" "$source_dir" <<'PY' || fail "the trained ddqn rows"
import csv, json, math, os, re, statistics, sys
from scipy import stats
out, runs, source = sys.argv[1:4]
shipped_path = f"{source}/models/ddqn.json"
shipped = json.load(open(shipped_path))
h = 0xcbf29ce484222325
for byte in open(shipped_path, "rb").read():
    h = ((h ^ byte) * 0x100000001b3) % 2**64
trained = {"ddqn (trained, random channel)": "ddqn-random-channel", "ddqn (trained, mean channel)": "ddqn-mean-channel"}

def check_model(path):
    model = json.load(open(path))
    assert model["format"] == "uavsim-ddqn-model", path
    t = model["training"]
    assert t["init_model"] == "models/ddqn.json" and t["init_model_fnv1a64"] == "%016x" % h, (path, t)
    assert t["nodes"] == "20-20" and t["placement"] == "cells" and t["kept"] == "last", (path, t)
    assert model["parameters"] != shipped["parameters"], path  # it trained
    return model

def key(r):
    return (r["field_seed"], r["channel_seed"])

quick_rows = list(csv.DictReader(open(f"{out}/data/random_channel.csv")))
models = {}
for name, stem in trained.items():
    path = f"{out}/data/{stem}.json"
    models[name] = check_model(path)
    assert int(models[name]["training"]["steps_done"]) >= 3000, models[name]["training"]
    assert os.path.exists(f"{out}/data/{stem}-training.csv") and os.path.exists(f"{out}/data/{stem}-validation.csv")
    sel = [r for r in quick_rows if r["policy"] == name]
    assert len(sel) == 1, (name, sel)  # one field, one seed
    for r in sel:
        summary = json.load(open(f"{runs}/channel-{r['field_seed']}-{r['channel_seed']}-{stem}/summary.json"))
        assert len(summary["runs"]) == 1, summary["runs"]
        run = summary["runs"][0]
        info = run["policy_info"]
        assert run["policy"] == "ddqn" and os.path.samefile(info["model"], path), info
        assert {k[len("trained."):]: v for k, v in info.items() if k.startswith("trained.")} == models[name]["training"]
        e = run["evaluation"]
        assert float(r["revenue"]) == e["revenue"] and float(r["predicted_revenue"]) == e["predicted_revenue"], (r, e)
        assert int(r["failures"]) == len(e["failures"]) and float(r["energy_j"]) == e["energy_j"], (r, e)
        assert float(r["mission_s"]) == e["duration_s"], (r, e)
# Under the random channel and on the mean channel, the same recipe and seed learn different networks.
assert models["ddqn (trained, random channel)"]["parameters"] != models["ddqn (trained, mean channel)"]["parameters"]

committed = f"{source}/docs/radio/data"
rows = list(csv.DictReader(open(f"{committed}/random_channel.csv")))
runs_of = {key(r) for r in rows if r["policy"] == "greedy"}
for name, stem in trained.items():
    model = check_model(f"{committed}/{stem}.json")
    assert int(model["training"]["steps_done"]) >= 160000, model["training"]
    assert {key(r) for r in rows if r["policy"] == name} == runs_of, name
    assert len([r for r in rows if r["policy"] == name]) == len(runs_of), name
# The page's table: each row's cells are the mean and 95% t half-width of the committed rows.
page = open(f"{source}/docs/radio.md").read()
order = [r["policy"] for r in rows]
policies = sorted(set(order), key=order.index)
assert set(trained) <= set(policies), policies
def cell(xs):
    m = statistics.fmean(xs)
    return m, stats.t.ppf(0.975, len(xs) - 1) * statistics.stdev(xs) / math.sqrt(len(xs))
def number(text):
    return float(text.replace(",", ""))
for p in policies:
    sel = [r for r in rows if r["policy"] == p]
    line = re.search(r"^\| " + re.escape(p) + r" \| (.*) \|$", page, re.M)
    assert line, p
    cells = line.group(1).split(" | ")
    for text, values in ((cells[0], [float(r["revenue"]) for r in sel]),
                         (cells[1], [float(r["predicted_revenue"]) for r in sel]),
                         (cells[2], [float(r["revenue"]) - float(r["predicted_revenue"]) for r in sel])):
        m, half = (number(x) for x in text.split(" ± "))
        em, ehalf = cell(values)
        assert abs(m - em) <= 0.5 and abs(half - ehalf) <= 0.5, (p, text, em, ehalf)
    assert abs(number(cells[3]) - statistics.fmean(int(r["failures"]) for r in sel)) <= 0.005, (p, cells[3])
PY
finish reproduce_radio
