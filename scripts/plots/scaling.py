#!/usr/bin/python3
"""The measurements of docs/scaling.md from the runs that scripts/reproduce-scaling makes.

    scaling.py data --work WORK --sizes 10,20,... --model models/ddqn.json --rounds 30 --out docs/scaling
        OUT/data/: runs.csv (every layout and policy: its discounted return, the reference's, the gap, the
        decision times), summary.csv (per size, placement and policy: the mean gap with its Student-t 95%
        confidence interval, the median times), rounds.csv (the rounds mode's totals, per field and
        policy), rounds_summary.csv (per size and policy over the fields: the mission revenue's gap to ils),
        training.csv (the shipped model's learning curve, copied from next to the model)
    scaling.py sample --work WORK/samples/NAME --sizes 20,50,100 --out docs/scaling/data/samples/NAME
        runs.csv and summary.csv as above, for another sample of held-out layouts
    scaling.py figures --results docs/scaling
        OUT/gap.png and .svg (gap against n), OUT/training.png and .svg (the model's learning curve)
    scaling.py render --results docs/scaling --doc docs/scaling.md [--check]
        the block of DOC between its scaling markers, from OUT/data/ alone

The gap of a policy on a layout is (J_ref - J) / |J_ref|, J the discounted return of its evaluation in the
simulation and J_ref the reference's: the exact optimum up to 20 nodes, ils with a long budget above (or
the best of the policies run, should one beat it). Every number comes from uavsim's outputs.
"""

import argparse
import csv
import json
import math
import os
import shutil
import statistics
import sys

from scipy import stats

import uavsim_results as ur

BEGIN = "<!-- scaling:begin (scripts/reproduce-scaling writes this block from docs/scaling/data) -->"
END = "<!-- scaling:end -->"

# ddqn is the shipped model as uavsim serves it by default (its Q-values averaged over the state and its
# mirror in x = y, [ddqn] symmetry = mirror); ddqn-single is the same network alone (symmetry =
# none), from a sweep of its own (WORK/nN-single).
# ddqn-search4 and ddqn-search16 are the shipped model planning its tour with its search (ddqn.search_width =
# 4 and 16, WORK/nN-search4 and -search16); ils-equal, on the large layouts, is ils with ils.time_limit_s set
# to ddqn-search16's plan time on the same layout (WORK/nN-ils-equal-LAYOUT, one sweep a layout).
POLICIES = ["greedy", "double-q", "ddqn", "ddqn-single", "ddqn-search4", "ddqn-search16", "ils", "ils-equal",
            "optimal"]
# The planners: their first decision makes the plan, and its time is the plan's.
PLANNERS = ("ddqn-search4", "ddqn-search16", "ils", "ils-equal", "optimal")
# The rounds fields' settings that rounds_summary.csv carries from their scenario files, for the page's text.
ROUNDS_FIELD_KEYS = ["nodes.data_bytes", "nodes.generation_bps", "nodes.battery_j", "mission.round_interval_s"]
LABELS = {"greedy": "greedy", "double-q": "double-q (8000 episodes on the layout)",
          "ddqn": "ddqn (shipped model, 2 views)", "ddqn-single": "ddqn, the network alone (1 view)",
          "ddqn-search4": "ddqn, search width 4", "ddqn-search16": "ddqn, search width 16", "ils": "ils",
          "ils-equal": "ils, ddqn-search16's plan time", "optimal": "optimal"}
COLOURS = {"greedy": "0.5", "double-q": "#E69F00", "ddqn": "#D55E00", "ddqn-single": "#CC79A7",
           "ddqn-search4": "#56B4E9", "ddqn-search16": "#000000", "ils": "#0072B2", "ils-equal": "#F0E442",
           "optimal": "#009E73"}


def mean_ci(values):
    """Mean and Student-t 95% half-width (NaN for one value)."""
    n = len(values)
    mean = statistics.fmean(values)
    if n < 2:
        return mean, math.nan
    return mean, stats.t.ppf(0.975, n - 1) * statistics.stdev(values) / math.sqrt(n)


def scenario_keys(path):
    """A scenario file's "section.key" -> value text (top-level keys bare; node lines and comments left out)."""
    keys, section = {}, ""
    for line in open(path):
        line = line.split("#", 1)[0].strip()
        if line.startswith("[") and line.endswith("]"):
            section = line[1:-1].strip() + "."
        elif "=" in line:
            key, value = (part.strip() for part in line.split("=", 1))
            if key != "node":
                keys[section + key] = value
    return keys


def gap_tables(work, sizes, out, reference_name="ils-long", base=None):
    """OUT/runs.csv and OUT/summary.csv from the sweeps WORK/nN, nN-reference, nN-single, nN-search4,
    nN-search16 and nN-ils-equal-*. Where the optimum did not run, the reference is the best return of the
    layout's runs, named `reference_name`. With `base` (a directory of committed runs.csv), its rows of the
    policies the sweeps did not run join them, and its reference returns count among the layout's runs."""
    os.makedirs(out, exist_ok=True)
    committed = ur.read_csv(os.path.join(base, "runs.csv")) if base else []
    rows = []
    for n in [int(s) for s in sizes.split(",")]:
        by_layout = {}
        sweeps = [(f"n{n}", {}), (f"n{n}-reference", {"ils": "reference"}), (f"n{n}-single", {"ddqn": "ddqn-single"}),
                  (f"n{n}-search4", {"ddqn": "ddqn-search4"}), (f"n{n}-search16", {"ddqn": "ddqn-search16"})]
        if os.path.isdir(work):
            sweeps += [(name, {"ils": "ils-equal"}) for name in sorted(os.listdir(work))
                       if name.startswith(f"n{n}-ils-equal-")]
        for sweep_name, rename in sweeps:
            sweep = os.path.join(work, sweep_name)
            if not os.path.exists(os.path.join(sweep, "runs.csv")):
                continue
            for r in ur.read_csv(os.path.join(sweep, "runs.csv")):
                summary = ur.read_summary(os.path.join(sweep, r["run_dir"]))
                evaluation = ur.policy_run(summary, r["policy"])["evaluation"]
                name = rename.get(r["policy"], r["policy"])
                by_layout.setdefault(os.path.basename(r["scenario"])[:-4], {})[name] = (
                    float(r["discounted_return"]), evaluation["decisions_wall_s"], evaluation["first_decision_wall_s"],
                    len(evaluation["order"]))
        for r in committed:
            if int(r["nodes"]) != n:
                continue
            runs = by_layout.setdefault(f"n{n}-{r['placement']}-{r['seed']}", {})
            # A committed row stands where the sweeps did not rerun its policy: times per decision as recorded.
            runs.setdefault(r["policy"], (float(r["discounted_return"]), float(r["mean_decision_s"]),
                                          float(r["first_decision_s"]), 1))
            runs.setdefault("committed-reference", (float(r["reference_return"]), math.nan, math.nan, 1))
        for layout, runs in sorted(by_layout.items()):
            _, placement, seed = layout.split("-")
            exact = "optimal" in runs
            reference = runs["optimal"][0] if exact else max(v[0] for v in runs.values())
            for policy in POLICIES:
                if policy not in runs:
                    continue
                value, decisions_s, first_s, steps = runs[policy]
                rows.append([n, placement, int(seed), policy, value, reference, "optimal" if exact else reference_name,
                             (reference - value) / abs(reference), decisions_s / steps, first_s])
    rows.sort(key=lambda r: (r[0], r[1], r[2], POLICIES.index(r[3])))
    ur.write_csv(os.path.join(out, "runs.csv"),
                 ["nodes", "placement", "seed", "policy", "discounted_return", "reference_return", "reference",
                  "gap", "mean_decision_s", "first_decision_s"], rows)

    summary = []
    for n in sorted({r[0] for r in rows}):
        for placement in ("all", "cells", "uniform"):
            for policy in POLICIES:
                chosen = [r for r in rows if r[0] == n and r[3] == policy and placement in ("all", r[1])]
                if not chosen:
                    continue
                mean, half = mean_ci([r[7] for r in chosen])
                summary.append([n, placement, policy, len(chosen), mean, half,
                                statistics.median(r[8] for r in chosen), statistics.median(r[9] for r in chosen),
                                chosen[0][6]])
    ur.write_csv(os.path.join(out, "summary.csv"),
                 ["nodes", "placement", "policy", "layouts", "mean_gap", "ci95_half_width", "median_decision_s",
                  "median_first_decision_s", "reference"], summary)


def data(args):
    out = os.path.join(args.out, "data")
    gap_tables(args.work, args.sizes, out, base=args.base)
    if args.base:
        # --search-only: the rounds mode is not rerun; its committed tables stay.
        for name in ("rounds.csv", "rounds_summary.csv"):
            if os.path.abspath(os.path.join(args.base, name)) != os.path.abspath(os.path.join(out, name)):
                shutil.copyfile(os.path.join(args.base, name), os.path.join(out, name))
        write_model(args, out)
        return

    # The rounds mode: one mission per field (WORK/rounds-N holds every field of N nodes, rounds-N-single
    # the network alone), and per size and policy the mean over the fields of its mission revenue's gap to
    # ils's on the same field, with the means of the mission's totals.
    rounds = []
    settings = {}  # nodes -> the fields' settings, read from their scenario files
    for n in (50, 20):
        for sweep_name, rename in ((f"rounds-{n}", {}), (f"rounds-{n}-single", {"ddqn": "ddqn-single"})):
            sweep = os.path.join(args.work, sweep_name)
            if not os.path.exists(os.path.join(sweep, "runs.csv")):
                continue
            for r in ur.read_csv(os.path.join(sweep, "runs.csv")):
                run = ur.policy_run(ur.read_summary(os.path.join(sweep, r["run_dir"])), r["policy"])
                t = run["mission_totals"]
                field = int(os.path.basename(r["scenario"])[:-4].split("-")[-1])  # rounds-N-SEED.ini
                rounds.append([n, field, rename.get(r["policy"], r["policy"]), len(run["rounds"]), t["revenue"],
                               t["energy_j"], t["served"], t["failures"], t["lost_bytes"],
                               t["mean_age_of_information_s"]])
                keys = scenario_keys(os.path.join(out, "layouts", os.path.basename(r["scenario"])))
                field_settings = tuple(keys[k] for k in ROUNDS_FIELD_KEYS)
                if settings.setdefault(n, field_settings) != field_settings:
                    sys.exit(f"scaling.py: {r['scenario']}: its settings differ from the other {n}-node fields'")
    rounds.sort(key=lambda r: (-r[0], r[1], POLICIES.index(r[2])))
    ur.write_csv(os.path.join(out, "rounds.csv"),
                 ["nodes", "field", "policy", "rounds", "revenue", "energy_j", "served", "failures", "lost_bytes",
                  "mean_age_of_information_s"], rounds)
    ils_revenue = {(r[0], r[1]): r[4] for r in rounds if r[2] == "ils"}
    greedy_revenue = {(r[0], r[1]): r[4] for r in rounds if r[2] == "greedy"}
    rounds_summary = []
    for n in sorted({r[0] for r in rounds}, reverse=True):
        fields = sorted({r[1] for r in rounds if r[0] == n})
        for policy in POLICIES:
            chosen = [r for r in rounds if r[0] == n and r[2] == policy and (n, r[1]) in ils_revenue]
            if not chosen:
                continue
            gap, half = mean_ci([(ils_revenue[(n, r[1])] - r[4]) / abs(ils_revenue[(n, r[1])]) for r in chosen])
            # What the policy earned above greedy on the same field, in parts of ils's revenue: paired by field.
            paired = [(r[4] - greedy_revenue[(n, r[1])]) / abs(ils_revenue[(n, r[1])])
                      for r in chosen if (n, r[1]) in greedy_revenue]
            gain, gain_half = mean_ci(paired) if paired else (math.nan, math.nan)
            above_greedy = sum(1 for r in chosen if r[4] > greedy_revenue.get((n, r[1]), math.inf))
            rounds_summary.append([n, policy, len(chosen), args.rounds, f"{fields[0]}-{fields[-1]}", *settings[n],
                                   gap, half, gain, gain_half, above_greedy]
                                  + [statistics.fmean(float(r[k]) for r in chosen) for k in range(3, 10)])
    ur.write_csv(os.path.join(out, "rounds_summary.csv"),
                 ["nodes", "policy", "fields", "mission_rounds", "field_seeds",
                  *(k.replace(".", "_") for k in ROUNDS_FIELD_KEYS),
                  "mean_gap_to_ils", "ci95_half_width", "mean_gain_over_greedy", "gain_ci95_half_width",
                  "fields_above_greedy",
                  "mean_rounds", "mean_revenue", "mean_energy_j", "mean_served", "mean_failures", "mean_lost_bytes",
                  "mean_age_of_information_s"], rounds_summary)

    write_model(args, out)


def write_model(args, out):
    """OUT/training.csv (next to the model) and OUT/model.csv: the shipped model's learning curve and record."""
    curve = os.path.splitext(args.model)[0] + "-training.csv"
    if os.path.exists(curve):
        shutil.copyfile(curve, os.path.join(out, "training.csv"))
    with open(args.model) as f:
        model = json.load(f)
    ur.write_csv(os.path.join(out, "model.csv"), ["key", "value"],
                 sorted(list(model["training"].items()) + [("parameter_count", model["parameter_count"]),
                                                          ("architecture", model["network"]["architecture"])]))


def figures(args):
    ur.use_style()
    import matplotlib.pyplot as plt
    out = args.results
    summary = ur.read_csv(os.path.join(out, "data", "summary.csv"))
    fig, ax = plt.subplots(figsize=(4.2, 2.8))
    def points_of(policy):
        return [(int(r["nodes"]), 100 * float(r["mean_gap"]), 100 * float(r["ci95_half_width"])) for r in summary
                if r["policy"] == policy and r["placement"] == "all"]
    # The axis fits greedy, ddqn and ils; double-q's gaps, an order of magnitude larger, are written at the
    # top edge where they leave it, so that the others stay readable.
    top = 1.3 * max(y + (0 if math.isnan(e) else e) for p in ("greedy", "ddqn", "ils") for _, y, e in points_of(p))
    for policy in POLICIES:
        points = points_of(policy)
        if not points or policy == "optimal":
            continue
        xs, ys, es = zip(*points)
        if policy == "double-q":
            inside = [(x, y, e) for x, y, e in points if y <= top]
            for x, y, _ in points:
                if y > top:
                    ax.annotate(f"{y:.0f}%", (x, top), xytext=(5, -3), textcoords="offset points", ha="left",
                                fontsize=7, color=COLOURS[policy])
                    ax.plot([x], [top], marker="^", ms=4, color=COLOURS[policy], clip_on=False)
            if not inside:
                ax.plot([], [], marker="^", ms=4, lw=0, color=COLOURS[policy], label=LABELS[policy] + ", off the axis")
                continue
            xs, ys, es = zip(*inside)
        ax.errorbar(xs, ys, yerr=[0 if math.isnan(e) else e for e in es], marker="o", ms=3, lw=1, capsize=2,
                    color=COLOURS[policy], label=LABELS[policy])
    ax.set_ylim(-0.5, top)
    ax.set_xscale("log")
    ax.set_xticks(sorted({int(r["nodes"]) for r in summary}))
    ax.get_xaxis().set_major_formatter(plt.ScalarFormatter())
    ax.set_xlabel("nodes")
    ax.set_ylabel("gap to the reference (%)")
    ax.legend(frameon=False, fontsize=7, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.22))
    ur.save_figure(fig, os.path.join(out, "gap"))

    pareto(out, summary)

    curve_path = os.path.join(out, "data", "training.csv")
    if os.path.exists(curve_path):
        curve = ur.read_csv(curve_path)
        fig, ax = plt.subplots(figsize=(4.2, 2.4))
        ax.plot([int(r["step"]) / 1000 for r in curve], [100 * float(r["validation_gap"]) for r in curve],
                color=COLOURS["ddqn"], lw=1, marker="o", ms=2, label="ddqn, greedy decoding")
        ax.set_xlabel("training steps (thousands)")
        ax.set_ylabel("validation gap to ils (%)")
        ax.legend(frameon=False)
        ur.save_figure(fig, os.path.join(out, "training"))


def tour_time_s(r):
    """The time a policy takes to decide a whole tour of n nodes: a planner's plan (its first decision), or n
    of its median decisions."""
    if r["policy"] in PLANNERS:
        return float(r["median_first_decision_s"])
    return int(r["nodes"]) * float(r["median_decision_s"])


def pareto(out, summary):
    """OUT/pareto.png and .svg: each policy's mean gap against its time to decide a tour, one panel per size of
    the floors (and 1000 nodes, from the large layouts), each policy and search width a point, the Pareto
    front (no other point both faster and closer) drawn through them."""
    import matplotlib.pyplot as plt
    large_path = os.path.join(out, "data", "large", "summary.csv")
    tables = summary + (ur.read_csv(large_path) if os.path.exists(large_path) else [])
    sizes = [n for n in (20, 100, 200, 1000) if any(int(r["nodes"]) == n for r in tables)]
    if not sizes:
        return
    fig, axes = plt.subplots(1, len(sizes), figsize=(2.3 * len(sizes), 2.6), squeeze=False)
    for ax, n in zip(axes[0], sizes):
        points = [(tour_time_s(r), 100 * float(r["mean_gap"]), r["policy"]) for r in tables
                  if int(r["nodes"]) == n and r["placement"] == "all" and r["policy"] != "double-q"]
        front, best = [], math.inf
        for t, g, p in sorted(points):
            if g < best:
                front.append((t, g))
                best = g
        ax.step([t for t, _ in front], [g for _, g in front], where="post", color="0.75", lw=1, zorder=1)
        for t, g, p in points:
            ax.plot([t], [g], marker="o", ms=4, lw=0, color=COLOURS[p], label=LABELS[p], zorder=2)
        ax.set_xscale("log")
        ax.set_title(f"n = {n}", fontsize=8)
        ax.set_xlabel("time to decide a tour (s)", fontsize=7)
        ax.tick_params(labelsize=6)
    axes[0][0].set_ylabel("mean gap (%)", fontsize=7)
    handles = {}
    for ax in axes[0]:
        for h, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, h)
    fig.legend(handles.values(), handles.keys(), frameon=False, fontsize=6, ncol=4, loc="upper center",
               bbox_to_anchor=(0.5, 0.0))
    ur.save_figure(fig, os.path.join(out, "pareto"))


def percent(value, digits=2):
    if math.isnan(value):
        return "—"
    text = f"{100 * value:.{digits}f}%"
    return text[1:] if text.startswith("-") and float(text[:-1]) == 0 else text  # no "-0.00%"


def duration(seconds):
    if seconds >= 1.0:
        return f"{seconds:.3g} s"
    return f"{1000 * seconds:.3g} ms" if seconds >= 1e-3 else f"{1e6 * seconds:.3g} µs"


def paired_ratio(rows, n, policy, other):
    """The ratios, layout by layout at n nodes, of `policy`'s plan time to `other`'s (first decisions)."""
    times = {}
    for r in rows:
        if int(r["nodes"]) == n and r["policy"] in (policy, other):
            times.setdefault((r["placement"], r["seed"]), {})[r["policy"]] = float(r["first_decision_s"])
    return [t[policy] / t[other] for t in times.values() if policy in t and other in t and t[other] > 0]


def search_floors(summary, rows):
    """The search's floors (issue 30) on the study's runs: lines of the block."""
    def find(n, policy):
        for r in summary:
            if int(r["nodes"]) == n and r["placement"] == "all" and r["policy"] == policy:
                return float(r["mean_gap"]), float(r["ci95_half_width"])
        return None
    def verdict(ok):
        return "**met**" if ok else "**not met**"
    lines = []
    for policy in ("ddqn-search16", "ddqn-search4"):
        width = policy[len("ddqn-search"):]
        g = find(20, policy)
        if g:
            lines.append(f"- ddqn, search width {width}, mean gap to the exact optimum at n = 20: {percent(g[0], 3)} ± "
                         f"{percent(g[1], 3)} (floor 0.5%): {verdict(g[0] <= 0.005)}.")
        for n, floor in ((100, 0.02), (200, 0.03)):
            g = find(n, policy)
            if not g:
                continue
            ratios = paired_ratio(rows, n, policy, "ils")
            text = (f"- ddqn, search width {width}, at n = {n}: mean gap {percent(g[0])} ± {percent(g[1])} to the best "
                    f"reference (floor {percent(floor, 0)}): {verdict(g[0] <= floor)}")
            if ratios:
                median = statistics.median(ratios)
                text += (f"; its plan takes a median {median:.3f} of ils's automatic budget's plan on the same layout "
                         f"(range {min(ratios):.3f} to {max(ratios):.3f}; floor 0.2): {verdict(median <= 0.2)}")
            lines.append(text + ".")
    return lines


def equal_time_floor(runs, sizes):
    """ils given ddqn-search16's plan time against ddqn-search16, layout by layout: lines of the block."""
    lines = []
    for n in sizes:
        by_layout = {}
        for r in runs:
            if int(r["nodes"]) == n and r["policy"] in ("ddqn-search16", "ils-equal"):
                by_layout.setdefault((r["placement"], r["seed"]), {})[r["policy"]] = r
        pairs = [v for v in by_layout.values() if len(v) == 2]
        if not pairs:
            continue
        # What ddqn earned above ils on the same layout, in points of the layout's reference: paired.
        above = [(float(p["ddqn-search16"]["discounted_return"]) - float(p["ils-equal"]["discounted_return"]))
                 / abs(float(p["ddqn-search16"]["reference_return"])) for p in pairs]
        wins = sum(1 for a in above if a > 0)
        mean, half = mean_ci(above)
        # The floor is at n = 1000 (issue 30); the other sizes are reported beside it, without a verdict.
        verdict = (f"floor: ils earns less): {'**met**' if mean > 0 else '**not met**'}" if n == 1000
                   else "not a floor: the floor is at n = 1000)")
        lines.append(f"- n = {n}: ils with ils.time_limit_s = ddqn-search16's plan time on each layout (median "
                     f"{duration(statistics.median(float(p['ddqn-search16']['first_decision_s']) for p in pairs))}) "
                     f"earns less than ddqn-search16 on {wins} of {len(pairs)} layouts; ddqn-search16's return is above "
                     f"ils's by {100 * mean:.2f} ± {100 * half:.2f} points of the reference (paired by layout, mean and "
                     f"95% interval; {verdict}.")
    return lines


def render(args):
    out = args.results
    summary = ur.read_csv(os.path.join(out, "data", "summary.csv"))
    rows = ur.read_csv(os.path.join(out, "data", "runs.csv"))
    model = {r["key"]: r["value"] for r in ur.read_csv(os.path.join(out, "data", "model.csv"))}
    sizes = sorted({int(r["nodes"]) for r in summary})
    per_size = {int(r["nodes"]): int(r["layouts"]) for r in summary if r["placement"] == "all"}

    def stat(n, placement, policy, table=summary):
        for r in table:
            if int(r["nodes"]) == n and r["placement"] == placement and r["policy"] == policy:
                return float(r["mean_gap"]), float(r["ci95_half_width"]), r
        return None

    def interval_cells(policy, sizes, table):
        """Mean gap and 95% interval of `policy` at each size of `table`, or a dash."""
        found = [stat(n, "all", policy, table) for n in sizes]
        return ["—" if f is None else f"{percent(f[0])} ± {percent(f[1])}" for f in found]

    # The timed rows: (policy, summary column, what is timed); a planner's first decision makes its plan.
    timed = (("greedy", "median_decision_s", "per decision"), ("ddqn", "median_decision_s", "per decision"),
             ("ddqn-single", "median_decision_s", "per decision"),
             ("ddqn-search4", "median_first_decision_s", "per plan"),
             ("ddqn-search16", "median_first_decision_s", "per plan"), ("ils", "median_first_decision_s", "per plan"),
             ("ils-equal", "median_first_decision_s", "per plan"), ("optimal", "median_first_decision_s", "per plan"))

    def time_cells(policy, column, sizes, table):
        found = [stat(n, "all", policy, table) for n in sizes]
        return ["—" if f is None else duration(float(f[2][column])) for f in found]

    lines = [BEGIN, ""]
    lines.append(f"Held-out layouts: {', '.join(f'{per_size[n]} at n = {n}' for n in sizes)}, half on the cell centres "
                 "and half anywhere in the field. The gap is to the exact optimum up to 20 nodes and to ils with a "
                 "long budget (10 restarts of 50 iterations) above; mean and Student-t 95% confidence interval over "
                 "the layouts.")
    lines += ["", "| policy | " + " | ".join(f"n = {n}" for n in sizes) + " |", "|---|" + "---|" * len(sizes)]
    for policy in POLICIES:
        cells = []
        for n in sizes:
            s = stat(n, "all", policy)
            cells.append("—" if s is None else (percent(s[0]) if math.isnan(s[1]) else f"{percent(s[0])} ± {percent(s[1])}"))
        if any(c != "—" for c in cells):
            lines.append(f"| {LABELS[policy]} | " + " | ".join(cells) + " |")
    lines += ["", "By placement (mean gap):", "", "| policy | placement | " + " | ".join(f"n = {n}" for n in sizes) + " |",
              "|---|---|" + "---|" * len(sizes)]
    for policy in ("greedy", "ddqn", "ddqn-single", "ddqn-search16", "ils"):
        for placement in ("cells", "uniform"):
            cells = [percent(stat(n, placement, policy)[0]) if stat(n, placement, policy) else "—" for n in sizes]
            lines.append(f"| {policy} | {placement} | " + " | ".join(cells) + " |")

    lines += ["", "Time per decision (median over the layouts, wall clock, this machine) and, for the planners, of "
              "the first decision, which makes the plan:", "",
              "| policy | " + " | ".join(f"n = {n}" for n in sizes) + " |", "|---|" + "---|" * len(sizes)]
    for policy, column, what in timed:
        cells = time_cells(policy, column, sizes, summary)
        if any(c != "—" for c in cells):
            lines.append(f"| {policy}, {what} | " + " | ".join(cells) + " |")

    # The floors of the issue, checked on these runs.
    lines += ["", "Against the floors:", ""]
    def verdict(ok):
        return "**met**" if ok else "**not met**"
    if stat(20, "all", "ils"):
        g = stat(20, "all", "ils")[0]
        lines.append(f"- ils, mean gap to the exact optimum at n = 20: {percent(g, 3)} (floor 0.2%): {verdict(g <= 0.002)}.")
    if stat(100, "all", "ils"):
        t = float(stat(100, "all", "ils")[2]["median_first_decision_s"])
        worst = max(float(r["first_decision_s"]) for r in rows if int(r["nodes"]) == 100 and r["policy"] == "ils")
        lines.append(f"- ils, a 100-node plan: median {t:.3g} s, slowest {worst:.3g} s (floor 1 s): {verdict(worst <= 1.0)}.")
    def ddqn_floors(policy, table=summary):
        """(n, mean gap, floor, greedy's gap or None where the floor is 2.5%) of the ddqn floors on `policy`'s runs."""
        checked = [(20, stat(20, "all", policy, table)[0], 0.025, None)] if stat(20, "all", policy, table) else []
        for n in (50, 100):
            if stat(n, "all", policy, table) and stat(n, "all", "greedy", table):
                g = stat(n, "all", "greedy", table)[0]
                checked.append((n, stat(n, "all", policy, table)[0], g / 2, g))
        return checked
    for n, d, floor, g in ddqn_floors("ddqn"):
        if g is None:
            lines.append(f"- ddqn, mean gap to the exact optimum at n = {n}: {percent(d)} (floor 2.5%): {verdict(d <= floor)}.")
        else:
            lines.append(f"- ddqn at n = {n}: mean gap {percent(d)} to the ils reference, greedy's {percent(g)} "
                         f"(floor: at most half of greedy's, {percent(floor)}): {verdict(d <= floor)}.")
    if stat(100, "all", "ddqn"):
        t = float(stat(100, "all", "ddqn")[2]["median_decision_s"])
        lines.append(f"- ddqn, a decision at n = 100: median {1000 * t:.3g} ms (floor 1 ms): {verdict(t <= 0.001)}.")
    single = [f"{percent(d)} at n = {n} ({'floor 2.5%' if g is None else percent(floor)}: {verdict(d <= floor)})"
              for n, d, floor, g in ddqn_floors("ddqn-single")]
    if single:
        lines.append("- The same network alone (symmetry = none, one view per decision): " + ", ".join(single) + ".")
    lines += search_floors(summary, rows)

    # The other samples: the same floors on layouts from other seeds.
    samples_dir = os.path.join(out, "data", "samples")
    samples = sorted(os.listdir(samples_dir)) if os.path.isdir(samples_dir) else []
    if samples:
        tables = {name: ur.read_csv(os.path.join(samples_dir, name, "summary.csv")) for name in samples}
        seeds = {name: ur.read_csv(os.path.join(samples_dir, name, "runs.csv")) for name in samples}
        sample_sizes = sorted({int(r["nodes"]) for t in tables.values() for r in t})
        described = []
        for name in samples:
            counts = {int(r["nodes"]): r["layouts"] for r in tables[name] if r["placement"] == "all"}
            first, last = min(int(r["seed"]) for r in seeds[name]), max(int(r["seed"]) for r in seeds[name])
            described.append(f"{name}: seeds {first} to {last}, " + ", ".join(f"{counts[n]} at n = {n}" for n in sample_sizes))
        lines += ["", f"Other samples of held-out layouts, generated in the same way from other seeds, half on the "
                  f"cell centres ({'; '.join(described)}); the same references; mean gap and 95% interval:", "",
                  "| sample | policy | " + " | ".join(f"n = {n}" for n in sample_sizes) + " |",
                  "|---|---|" + "---|" * len(sample_sizes)]
        for name in samples:
            for policy in ("greedy", "ddqn", "ddqn-single", "ddqn-search4", "ddqn-search16", "ils"):
                if not any(stat(n, "all", policy, tables[name]) for n in sample_sizes):
                    continue
                cells = interval_cells(policy, sample_sizes, tables[name])
                lines.append(f"| {name} | {LABELS[policy]} | " + " | ".join(cells) + " |")
        lines += ["", "The ddqn floors on these samples:", ""]
        for name in samples:
            for policy in ("ddqn", "ddqn-single"):
                checked = [f"{percent(d)} at n = {n} (floor {'2.5%' if g is None else percent(floor)}: {verdict(d <= floor)})"
                           for n, d, floor, g in ddqn_floors(policy, tables[name])]
                lines.append(f"- {name}, {LABELS[policy]}: " + ", ".join(checked) + ".")

    # Beyond the study's sizes, against a weaker reference.
    large_dir = os.path.join(out, "data", "large")
    if os.path.exists(os.path.join(large_dir, "summary.csv")):
        large = ur.read_csv(os.path.join(large_dir, "summary.csv"))
        large_runs = ur.read_csv(os.path.join(large_dir, "runs.csv"))
        large_sizes = sorted({int(r["nodes"]) for r in large})
        counts = {int(r["nodes"]): r["layouts"] for r in large if r["placement"] == "all"}
        reference = sorted({r["reference"] for r in large})
        seeds = sorted({int(r["seed"]) for r in large_runs})
        ils_won = {n: sum(1 for r in large_runs if int(r["nodes"]) == n and r["policy"] == "ils" and float(r["gap"]) == 0)
                   for n in large_sizes}
        lines += ["", "Beyond the study's sizes: " + ", ".join(f"{counts[n]} layouts at n = {n}" for n in large_sizes)
                  + f" (seeds {seeds[0]} to {seeds[-1]}, half on the cell centres), the same shipped model, against "
                  f"{' or '.join(reference)} (no time limit), or whichever policy did better on the layout (ils had the best "
                  "return on " + ", ".join(f"{ils_won[n]} of {counts[n]} at n = {n}" for n in large_sizes)
                  + "). That reference is "
                  "not near-exact: these gaps are to a weaker reference than the study's. Mean gap and 95% interval; "
                  "median time per decision, and ils's per plan:", "",
                  "| policy | " + " | ".join(f"n = {n}" for n in large_sizes) + " |", "|---|" + "---|" * len(large_sizes)]
        for policy in ("greedy", "ddqn", "ddqn-single", "ddqn-search4", "ddqn-search16", "ils", "ils-equal"):
            if any(stat(n, "all", policy, large) for n in large_sizes):
                lines.append(f"| {LABELS[policy]} | " + " | ".join(interval_cells(policy, large_sizes, large)) + " |")
        for policy, column, what in timed:
            if policy != "optimal" and any(stat(n, "all", policy, large) for n in large_sizes):  # no optimum here
                cells = time_cells(policy, column, large_sizes, large)
                lines.append(f"| {LABELS[policy]}, {what} | " + " | ".join(cells) + " |")
        equal = equal_time_floor(large_runs, large_sizes)
        if equal:
            lines += ["", "The search against ils given the same wall time (the floor at n = 1000; every policy "
                      "here ran on the same machine in the same study):", ""] + equal

    rounds = ur.read_csv(os.path.join(out, "data", "rounds_summary.csv"))
    if rounds:
        fields = " or ".join(sorted({r["fields"] for r in rounds}))
        missions = " or ".join(sorted({r["mission_rounds"] for r in rounds}))
        seeds = " or ".join(sorted({r["field_seeds"].replace("-", " to ") for r in rounds}))
        setting = {k: " or ".join(sorted({r[k.replace(".", "_")] for r in rounds})) for k in ROUNDS_FIELD_KEYS}
        kilo = {k: " or ".join(sorted({f"{float(r[k.replace('.', '_')]) / 1000:g}" for r in rounds}))
                for k in ("nodes.data_bytes", "nodes.battery_j")}
        lines += ["", f"The rounds mode, on {fields} generated field{'' if fields == '1' else 's'} per size (generator "
                  f"seeds {seeds}), a mission of {missions} rounds on each, {setting['mission.round_interval_s']} s "
                  "apart (it ends sooner when every node is dead or given up): nodes drain, so each round has the "
                  f"priorities the nodes last reported; {kilo['nodes.data_bytes']} kB to upload at the start, sensing "
                  f"at {setting['nodes.generation_bps']} bit/s, {kilo['nodes.battery_j']} kJ node batteries. ddqn "
                  "serves every round with "
                  "the shipped model, no retraining (ddqn-single: the network alone, symmetry = none); ils plans "
                  "each round anew; double-q, where its table fits (20 nodes), is trained on the field and retrained "
                  "for 2000 episodes from each round's state. The gap is that of the mission's total revenue to "
                  "ils's on the same field (mean and 95% interval over the fields; negative: above ils); \"above "
                  "greedy\" counts the fields where the policy earned more than greedy, and gives what it earned above "
                  "greedy on the same field, in points of ils's revenue (paired by field: mean and 95% interval). "
                  "Then the means over the fields of the mission's totals.", "",
                  "| nodes | policy | fields | gap to ils | above greedy | rounds | total revenue | energy (kJ) | served "
                  "| failed visits | lost (kB) | mean AoI (s) |",
                  "|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in rounds:
            half = float(r["ci95_half_width"])
            gap = percent(float(r["mean_gap_to_ils"])) + ("" if math.isnan(half) else f" ± {percent(half)}")
            gain_half = float(r["gain_ci95_half_width"])
            gain = f"{100 * float(r['mean_gain_over_greedy']):+.1f}" + (
                "" if math.isnan(gain_half) else f" ± {100 * gain_half:.1f}")
            above = "—" if r["policy"] == "greedy" else f"{r['fields_above_greedy']} of {r['fields']}, {gain}"
            lines.append(f"| {r['nodes']} | {r['policy']} | {r['fields']} | {gap} | {above} | "
                         f"{float(r['mean_rounds']):.1f} | {float(r['mean_revenue']):.4g} | "
                         f"{float(r['mean_energy_j']) / 1000:.1f} | {float(r['mean_served']):.1f} | "
                         f"{float(r['mean_failures']):.1f} | {float(r['mean_lost_bytes']) / 1000:.1f} | "
                         f"{float(r['mean_age_of_information_s']):.1f} |")

    lines += ["", f"The shipped model: {model.get('parameter_count')} parameters ({model.get('architecture')}), trained on "
              f"{model.get('nodes')} nodes ({model.get('placement')} placement) for {model.get('steps_done')} steps "
              f"({model.get('episodes')} episodes, {model.get('updates')} updates), seed {model.get('seed')}; "
              + (f"it is the network at the end of training (ddqn.keep = last), whose validation gap to ils was "
                 if model.get("kept") == "last" else "its best validation gap to ils was ")
              + f"{percent(float(model.get('validation_gap', 'nan')))} (greedy's "
              f"{percent(float(model.get('validation_greedy_gap', 'nan')))})"
              + (f"; the lowest was at step {model.get('best_step')}." if model.get("kept") == "last"
                 else f", at step {model.get('best_step')}."), "",
              "![Gap against the number of nodes](scaling/gap.png)", "",
              "![Gap against the time to decide a tour](scaling/pareto.png)", "",
              "![The shipped model's learning curve](scaling/training.png)", "", END]
    block = "\n".join(lines)  # the newline after END is the document's
    text = ur.replace_block(args.doc, BEGIN, END, block)
    failures = ur.write_or_check(args.doc, text, args.check)
    if failures:
        raise SystemExit("out of date (run scripts/reproduce-scaling): " + ", ".join(failures))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    d = sub.add_parser("data")
    d.add_argument("--work", required=True)
    d.add_argument("--sizes", required=True)
    d.add_argument("--model", required=True)
    d.add_argument("--rounds", type=int, required=True, help="the rounds mode's mission.rounds")
    d.add_argument("--out", required=True)
    d.add_argument("--base", help="committed data (runs.csv, the rounds tables) that the new sweeps join")
    sp = sub.add_parser("sample")
    sp.add_argument("--work", required=True)
    sp.add_argument("--sizes", required=True)
    sp.add_argument("--out", required=True)
    sp.add_argument("--base", help="committed runs.csv's directory that the new sweeps join")
    sp.add_argument("--reference", default="ils-long",
                    help="the name of the reference where the optimum did not run (the best return of the layout)")
    f = sub.add_parser("figures")
    f.add_argument("--results", required=True)
    r = sub.add_parser("render")
    r.add_argument("--results", required=True)
    r.add_argument("--doc", required=True)
    r.add_argument("--check", action="store_true")
    args = parser.parse_args()
    {"data": data, "sample": lambda a: gap_tables(a.work, a.sizes, a.out, a.reference, a.base), "figures": figures,
     "render": render}[args.command](args)


if __name__ == "__main__":
    sys.exit(main())
