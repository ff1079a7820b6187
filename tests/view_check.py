#!/usr/bin/python3
"""The replay page (uavsim view) in headless Chromium, against the run's trajectory.csv.

Usage: view_check.py RUN_DIR PAGE.html SPEED_MPS SWAP_TIME_S INSTANTS STATES

At the INSTANTS of the policies' evaluations (a comma-separated list of: flight, hover, swap, range, failed,
late: mid-flight, mid-hover, on the ground for a battery swap, hovering with uploads in range, after a failed
visit, late in the run), opens PAGE#t=T[&policy=NAME] in Chromium
(--dump-dom) and checks every UAV's data-x-m / data-y-m (within 0.5 m) and every node's data-state against
positions and states worked out here from trajectory.csv and the scenario's speed and swap time, by the
rules of docs/view.md: straight flight at the speed, a swap leg flying home, SWAP_TIME_S on the ground,
then out to its node; the UAV over its node from arrival to the end of the service; a node serving from
the arrival of the UAV that serves it (below or in range) to the end of that hover, then served (failed
if that visit failed, dead if it found the node dead), waiting before. Each of STATES (comma-separated) must
be shown by some node at some instant. Exit status 0 if every check holds.
"""
import concurrent.futures
import csv
import html.parser
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

run_dir, page, speed_mps, swap_time_s = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
wanted = sys.argv[5].split(",")  # the instants to check: flight, hover, swap, range, failed, late
wanted_states = sys.argv[6].split(",")  # the states that must be among those shown
seen_states = set()
summary = json.load(open(os.path.join(run_dir, "summary.json")))
rows = list(csv.DictReader(open(os.path.join(run_dir, "trajectory.csv"))))
nodes = [(n["x_m"], n["y_m"]) for n in summary["nodes"]]
bases = [tuple(b) for b in summary["fleet"]["bases_m"]]
policies = [r["policy"] for r in summary["runs"]]
failures = []


def legs_of(policy, uav):
    legs = [r for r in rows if r["policy"] == policy and int(r["uav"]) == uav]
    return sorted(legs, key=lambda r: int(r["leg"]))


def lerp(a, b, f):
    return (a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]))


def expected_position(policy, uav, t):
    base = bases[uav - 1]
    where = base
    for r in legs_of(policy, uav):
        depart, arrive, end = float(r["depart_s"]), float(r["arrive_s"]), float(r["service_end_s"])
        start = base if r["from"] == "0" else nodes[int(r["from"]) - 1]
        node = (float(r["x"]), float(r["y"]))
        if t < depart:
            return where
        if t < arrive:
            if r["battery_swap"] == "1":
                home_s = math.dist(start, base) / speed_mps
                if t - depart < home_s:
                    return lerp(start, base, (t - depart) / home_s)
                if t - depart < home_s + swap_time_s:
                    return base
                out_s = math.dist(base, node) / speed_mps
                return lerp(base, node, (t - depart - home_s - swap_time_s) / out_s)
            return lerp(start, node, (t - depart) / (arrive - depart))
        where = node
        if t < end:
            return node
    return where


def expected_state(policy, node, t):
    last = None  # the visit that last reached the node: (arrive, end, outcome)
    for r in rows:
        if r["policy"] != policy:
            continue
        arrive, end = float(r["arrive_s"]), float(r["service_end_s"])
        in_range = [int(j) for j in r.get("in_range", "").split()]
        if int(r["to"]) == node:
            outcome = {"": "served", "node-dead": "dead"}.get(r["failure"], "failed")
        elif node in in_range:
            outcome = "served"
        else:
            continue
        if arrive <= t and (last is None or arrive >= last[0]):
            last = (arrive, end, outcome)
    if last is None:
        return "waiting"
    return "serving" if t < last[1] else last[2]


class Elements(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.by_id = {}

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.by_id[a["id"]] = a


def dump_dom(fragment):
    profile = tempfile.mkdtemp()
    try:
        out = subprocess.run(
            ["chromium", "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             "--user-data-dir=" + profile, "--dump-dom", "file://" + os.path.abspath(page) + "#" + fragment],
            capture_output=True, text=True, timeout=120, check=True).stdout
    finally:
        shutil.rmtree(profile, ignore_errors=True)
    parser = Elements()
    parser.feed(out)
    return parser.by_id


def fragment_of(policy, t):
    return "t=%r" % t + ("" if policy == policies[0] else "&policy=" + policy)


def check(policy, t, why, shown):
    fragment = fragment_of(policy, t)
    for k in range(1, len(bases) + 1):
        want = expected_position(policy, k, t)
        uav = shown.get("uav-%d" % k)
        if uav is None:
            failures.append("%s: no uav-%d" % (fragment, k))
            continue
        got = (float(uav["data-x-m"]), float(uav["data-y-m"]))
        if math.dist(got, want) > 0.5:
            failures.append("%s (%s): uav-%d at %s, expected %s" % (fragment, why, k, got, want))
    for i in range(1, len(nodes) + 1):
        want = expected_state(policy, i, t)
        got = shown.get("node-%d" % i, {}).get("data-state")
        seen_states.add(got)
        if got != want:
            failures.append("%s (%s): node-%d %s, expected %s" % (fragment, why, i, got, want))
    print("t = %.3f s (%s, %s): %d UAVs and %d nodes checked" % (t, policy, why, len(bases), len(nodes)))


f = lambda r, key: float(r[key])


def legs_where(test):
    """(policy, leg) of every leg that passes `test`, the first policy's first."""
    return [(r["policy"], r) for p in policies for r in rows if r["policy"] == p and test(r)]


flying = legs_where(lambda r: r["battery_swap"] == "0" and f(r, "arrive_s") > f(r, "depart_s"))
hovering = legs_where(lambda r: f(r, "service_end_s") > f(r, "arrive_s") and not r.get("in_range"))
swapping = legs_where(lambda r: r["battery_swap"] == "1")
sharing = legs_where(lambda r: bool(r.get("in_range")))
failing = legs_where(lambda r: r["failure"] != "")
makespan = max(f(r, "service_end_s") for r in rows if r["policy"] == policies[0])
for name, found in [("flight", flying), ("hover", hovering), ("swap", swapping), ("range", sharing), ("failed", failing)]:
    if name in wanted and not found:
        print("FAIL: the run has no leg for the instant '%s'" % name)
        sys.exit(1)
instants = []
if "flight" in wanted:
    instants.append((flying[1][0], (f(flying[1][1], "depart_s") + f(flying[1][1], "arrive_s")) / 2, "mid-flight"))
if "hover" in wanted:
    r = hovering[-1][1]
    instants.append((hovering[-1][0], (f(r, "arrive_s") + f(r, "service_end_s")) / 2, "mid-hover"))
if "swap" in wanted:
    policy, r = swapping[0]
    base = bases[int(r["uav"]) - 1]
    home_s = math.dist(base, nodes[int(r["from"]) - 1] if r["from"] != "0" else base) / speed_mps
    instants.append((policy, f(r, "depart_s") + home_s + swap_time_s / 2, "battery swap on the ground"))
if "range" in wanted:
    r = sharing[0][1]
    instants.append((sharing[0][0], (f(r, "arrive_s") + f(r, "service_end_s")) / 2, "hover with uploads in range"))
if "failed" in wanted:
    instants.append((failing[0][0], f(failing[0][1], "service_end_s") + 0.5, "after a failed visit"))
if "late" in wanted:
    instants.append((policies[0], 0.8 * makespan, "late"))
# The pages load side by side: Chromium's start-up is most of the time.
with concurrent.futures.ThreadPoolExecutor(max_workers=3) as pool:
    pages = list(pool.map(lambda instant: dump_dom(fragment_of(instant[0], instant[1])), instants))
for (policy, t, why), shown in zip(instants, pages):
    check(policy, t, why, shown)
# Every state the run has is shown somewhere: the checks above cannot pass on a page stuck in one state.
for state in wanted_states:
    if state not in seen_states:
        failures.append("no node was %s at the instants checked" % state)
for message in failures:
    print("FAIL:", message)
sys.exit(1 if failures else 0)
