#!/usr/bin/python3
"""The paper's figures and numbers from the sweeps that scripts/reproduce-paper runs.

    paper.py figures --scenario1 SWEEP --scenario2 SWEEP [--random SWEEP] --out docs/results
        the four figures (PNG and SVG), and the data they and the tables come from, as CSV in OUT/data/
    paper.py render --results docs/results [--readme README.md] [--check]
        OUT/results.md, and the block of README.md between its results markers, from OUT/data/ alone;
        with --check, fails if either differs from what is committed (the docs cannot drift from the data)

The paper's own reported numbers (its energies for DQL1-3) are quoted for comparison and marked as the
paper's; every other number comes from uavsim's outputs.
"""

import argparse
import os
import shutil
import statistics
import sys
from collections import Counter
from concurrent.futures import ProcessPoolExecutor

import delay_energy
import learning_curves
import trajectories
import uavsim_results as ur
from uavsim_results import ci, write_csv, write_or_check

# Quoted from the paper (Sec. IV-B), for comparison only: energies of scenario 2, on its unpublished layout.
PAPER_ENERGY_KJ = {"DQL1": 33.5, "DQL2": 24.3, "DQL3": 22.6}
PAPER_CROSSOVER_EPISODES = 5000  # "after around 5000 episodes, Double Q-learning outperforms Greedy"

SCENARIO2_CASES = ["DQL1", "DQL2", "DQL3"]
# How the layouts were chosen (docs/scenarios.md): a verdict that the choice makes likely says so beside it.
SCENARIO1_CHOSEN = ("*Selection:* scenario 1 was chosen, among random layouts, for the largest energy gap between "
                    "greedy's tour and the optimal tour under the default weights (docs/scenarios.md), so a learner "
                    "that reaches the optimum beats greedy here by the choice of layout.")
SCENARIO2_CHOSEN = ("*Selection:* scenario 2 was chosen, among random layouts, for three different tours under DQL1-3 "
                    "(and greedy's different from all three) with energies falling from DQL1 to DQL3, and of those for "
                    "the energies closest to the paper's (docs/scenarios.md), so this holds by the choice of layout.")
# The learner, named: double-q's default selector is not the paper's Algorithm 1 as printed (docs/model.md).
DOUBLE_Q = ("double-q (the default `[double_q] selector = random`: van Hasselt's fair coin picks the table each "
            "update; the paper's Algorithm 1 as printed is `selector = alternate`)")
README_BEGIN = "<!-- results:begin (scripts/reproduce-paper writes this block from docs/results/data) -->"
README_END = "<!-- results:end -->"


# ---- figures and data ---------------------------------------------------------------------------------


def layout_rows(run_dir):
    s = ur.read_summary(run_dir)
    return [[k, n["x_m"], n["y_m"], n["priority"]] for k, n in enumerate(s["nodes"], start=1)]


def figures(args):
    out = args.out
    data = os.path.join(out, "data")
    os.makedirs(data, exist_ok=True)
    s1 = ur.Sweep(args.scenario1)
    s2 = ur.Sweep(args.scenario2)
    s1_dirs = s1.run_dirs(policy="double-q")
    first1 = s1_dirs[0]
    first2 = {case: s2.run_dirs(case, "double-q")[0] for case in SCENARIO2_CASES}

    # The four figures, drawn side by side in processes of their own (matplotlib is single-threaded).
    with ProcessPoolExecutor(max_workers=os.cpu_count()) as pool:
        fig2 = pool.submit(learning_curves.plot_learning_curves, s1_dirs, os.path.join(out, "fig2-learning-curves"))
        fig3 = pool.submit(trajectories.plot_trajectories,
                           [("(a) Greedy", first1, "greedy"), ("(b) Double Q-learning", first1, "double-q")],
                           os.path.join(out, "fig3-trajectories-scenario1"))
        fig4 = pool.submit(trajectories.plot_trajectories,
                           [("(a) Greedy", first2["DQL1"], "greedy"),
                            ("(b) DQL1: w1 = 30000", first2["DQL1"], "double-q"),
                            ("(c) DQL2: w2 = 750", first2["DQL2"], "double-q"),
                            ("(d) DQL3: w3 = 100", first2["DQL3"], "double-q")],
                           os.path.join(out, "fig4-trajectories-scenario2"))
        # Greedy's tour does not depend on the weights: its bar comes from the DQL1 runs.
        fig5 = pool.submit(delay_energy.plot_delay_energy,
                           [("Greedy", args.scenario2, "DQL1", "greedy")] +
                           [(case, args.scenario2, case, "double-q") for case in SCENARIO2_CASES],
                           os.path.join(out, "fig5-delay-energy"))
        files, runs = fig2.result()
        files += fig3.result() + fig4.result() + fig5.result()

    # The data the tables are rendered from.
    write_csv(os.path.join(data, "scenario1-learning.csv"),
              ["seed", "revenue_crossover_episode", "energy_crossover_episode", "training_episodes"],
              [[r["seed"], r["revenue_crossover"] or "", r["energy_crossover"] or "", r["episodes"]["episode"][-1]]
               for r in runs])
    for name, sweep in (("scenario1", args.scenario1), ("scenario2", args.scenario2), ("random", args.random)):
        if sweep:
            for f in ("runs.csv", "summary.csv"):
                shutil.copyfile(os.path.join(sweep, f), os.path.join(data, f"{name}-{f}"))
    header = ["node", "x_m", "y_m", "priority"]
    write_csv(os.path.join(data, "scenario1-layout.csv"), header, layout_rows(first1))
    write_csv(os.path.join(data, "scenario2-layout.csv"), header, layout_rows(first2["DQL1"]))
    print("\n".join(files))


# ---- tables and verdicts ------------------------------------------------------------------------------

class Data:
    """The CSV files of OUT/data."""

    def __init__(self, results):
        d = os.path.join(results, "data")
        self.dir = d
        self.s1 = ur.Sweep(d, "scenario1-")
        self.s2 = ur.Sweep(d, "scenario2-")
        self.random = None
        if os.path.exists(os.path.join(d, "random-runs.csv")):
            self.random = ur.read_csv(os.path.join(d, "random-runs.csv"))
        self.learning = ur.read_csv(os.path.join(d, "scenario1-learning.csv"))
        self.layout = {name: {int(r["node"]): int(r["priority"]) for r in ur.read_csv(os.path.join(d, f"{name}-layout.csv"))}
                       for name in ("scenario1", "scenario2")}



def common_order(rows):
    """The most common service order and how many seeds had it."""
    counts = Counter(r["order"] for r in rows)
    order, k = counts.most_common(1)[0]
    return order, k, len(rows)


def order_text(rows):
    order, k, n = common_order(rows)
    return f"{order} ({k}/{n})" if k < n else order


def policy_table(sweep, entries, priorities, paper_energy=None):
    """entries: (label, combination, policy)."""
    head = ["run", "revenue", "energy (kJ)", "distance (m)"] + [f"delay p{p} (s)" for p in priorities] + \
           ["mean delay (s)", "service order (seeds)"]
    if paper_energy:
        head.insert(3, "paper's energy (kJ)")
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for label, combination, policy in entries:
        st = lambda m: sweep.stat(combination, policy, m)  # noqa: E731
        cells = [label, ci(st("revenue")), ci(st("energy_j"), 1e-3, 2), ci(st("distance_m"))]
        if paper_energy:
            cells.insert(3, f"{paper_energy[label]:.1f}" if label in paper_energy else "—")
        cells += [ci(st(f"mean_delay_s_p{p}")) for p in priorities] + [ci(st("mean_delay_s"))]
        cells.append(order_text(sweep.rows(combination, policy)))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def per_seed(sweep, a, b, metric):
    """Per seed, (a's value, b's value) of `metric`; a and b are (combination, policy)."""
    va = {r["seed"]: float(r[metric]) for r in sweep.rows(*a)}
    vb = {r["seed"]: float(r[metric]) for r in sweep.rows(*b)}
    return [(va[s], vb[s]) for s in va if s in vb]


def count(pairs, better):
    return sum(1 for x, y in pairs if better(x, y)), len(pairs)


def less(a, b):
    """a < b beyond rounding: the same tour flown two ways can give values that differ in the last digits."""
    return a < b - 1e-9 * max(abs(a), abs(b), 1.0)


def verdict(ok):
    return "**holds**" if ok else "**does not hold**"


def priorities_non_increasing(order, priority):
    served = [priority[int(k)] for k in order.split()]
    return all(a >= b for a, b in zip(served, served[1:]))


def render_tables(data):
    s1, s2 = data.s1, data.s2
    n1 = int(s1.stat("base", "double-q", "revenue")["n"])
    episodes = int(s1.rows("base", "double-q")[0]["episodes"])
    p1 = sorted(set(data.layout["scenario1"].values()))
    p2 = sorted(set(data.layout["scenario2"].values()))
    out = []
    out.append(f"Every number below is the mean over {n1} seeds with its 95% confidence interval (Student t, "
               f"computed by `uavsim sweep`); {DOUBLE_Q} trained for {episodes} episodes under the paper's schedule. "
               "Delays are from the UAV's departure to the end of each node's service, averaged per priority class "
               "(p1 low .. p4 very high). A service order is the most common one, with the number of seeds that "
               "gave it when they differ.")
    out.append("")
    out.append("**Scenario 1** (default weights):\n")
    out.append(policy_table(s1, [("greedy", "base", "greedy"), ("double-q", "base", "double-q")], p1))
    out.append("")
    out.append("**Scenario 2** (greedy's tour does not depend on the weights; the paper's energies are for its own, "
               "unpublished, layout, and ours was chosen for energies near them):\n")
    entries = [("greedy", "DQL1", "greedy")] + [(c, c, "double-q") for c in SCENARIO2_CASES] + \
              [("shortest tour", "shortest", "optimal")]
    out.append(policy_table(s2, entries, p2, PAPER_ENERGY_KJ))
    out.append("")
    out.append("Revenue of each weight set (each set weighs the same tours differently):\n")
    out.append("| weights | greedy | double-q | double-q above greedy (seeds) |")
    out.append("|---|---|---|---|")
    for c in SCENARIO2_CASES:
        k, n = count(per_seed(s2, (c, "double-q"), (c, "greedy"), "revenue"), lambda x, y: less(y, x))
        out.append(f"| {c} | {ci(s2.stat(c, 'greedy', 'revenue'))} | {ci(s2.stat(c, 'double-q', 'revenue'))} | {k}/{n} |")
    return "\n".join(out)


def render_claims(data):
    s1, s2 = data.s1, data.s2
    lines = []
    # Scenario 1.
    rev = per_seed(s1, ("base", "double-q"), ("base", "greedy"), "revenue")
    energy = per_seed(s1, ("base", "double-q"), ("base", "greedy"), "energy_j")
    k_rev, n = count(rev, lambda x, y: less(y, x))
    k_energy, _ = count(energy, lambda x, y: less(x, y))
    rc = [int(r["revenue_crossover_episode"]) for r in data.learning if r["revenue_crossover_episode"]]
    ec = [int(r["energy_crossover_episode"]) for r in data.learning if r["energy_crossover_episode"]]

    def spread(values):
        if not values:
            return "never"
        return f"episode {statistics.median(values):.0f} (median; {min(values)}–{max(values)} over {len(values)} seeds)"

    lines.append(f"- *Scenario 1: double-q beats greedy in revenue and in energy.* Revenue higher in {k_rev}/{n} seeds, "
                 f"energy lower in {k_energy}/{n}: {verdict(k_rev == n and k_energy == n)}. {SCENARIO1_CHOSEN}")
    lines.append(f"- *…after around {PAPER_CROSSOVER_EPISODES} episodes.* The 100-episode moving average stays above "
                 f"greedy's revenue from {spread(rc)}, and below its energy from {spread(ec)} "
                 f"({len(rc)}/{len(data.learning)} and {len(ec)}/{len(data.learning)} seeds get there).")
    top1 = max(data.layout["scenario1"].values())
    d_dq = s1.stat("base", "double-q", f"mean_delay_s_p{top1}")
    d_gr = s1.stat("base", "greedy", f"mean_delay_s_p{top1}")
    lines.append(f"- *Scenario 1: double-q serves high priorities sooner than greedy.* Mean delay of the priority-{top1} "
                 f"nodes: double-q {ci(d_dq)} s, greedy {ci(d_gr)} s: {verdict(less(d_dq['mean'], d_gr['mean']))}.")

    # Scenario 2.
    prio = data.layout["scenario2"]
    dql1 = s2.rows("DQL1", "double-q")
    k = sum(1 for r in dql1 if priorities_non_increasing(r["order"], prio))
    lines.append(f"- *DQL1 serves high priority first.* Its service order has non-increasing priorities in "
                 f"{k}/{len(dql1)} seeds: {verdict(k == len(dql1))}.")
    e = {c: s2.stat(c, "double-q", "energy_j")["mean"] for c in SCENARIO2_CASES}
    st = lambda c, m: s2.stat(c, "double-q", m)  # noqa: E731
    lower = [p for p in (1, 2) if st("DQL2", f"mean_delay_s_p{p}") and st("DQL1", f"mean_delay_s_p{p}")]
    better_low = all(less(st("DQL2", f"mean_delay_s_p{p}")["mean"], st("DQL1", f"mean_delay_s_p{p}")["mean"]) for p in lower)
    mean_delay = {c: st(c, "mean_delay_s")["mean"] for c in SCENARIO2_CASES}
    lowest = all(less(mean_delay["DQL2"], mean_delay[c]) for c in ("DQL1", "DQL3"))
    lines.append(f"- *DQL2 (balanced) uses less energy than DQL1* ({e['DQL2'] / 1000:.2f} vs {e['DQL1'] / 1000:.2f} kJ): "
                 f"{verdict(less(e['DQL2'], e['DQL1']))}, as scenario 2 was chosen for (below); *with lower delays for low and medium priorities than DQL1*: "
                 f"{verdict(better_low)}; *an overall better QoE*, read as the lowest mean delay over all nodes of the "
                 f"three weight sets: DQL2 {mean_delay['DQL2']:.1f} s, DQL1 {mean_delay['DQL1']:.1f} s, DQL3 "
                 f"{mean_delay['DQL3']:.1f} s: {verdict(lowest)}.")
    shortest = s2.stat("shortest", "optimal", "distance_m")["mean"]
    d3 = st("DQL3", "distance_m")["mean"]
    # Delay of the high-priority nodes (3 and 4), per node: the class means weighted by the classes' sizes.
    sizes = Counter(prio.values())
    high = [p for p in sorted(sizes) if p >= 3]

    def high_delay(c):
        return sum(sizes[p] * st(c, f"mean_delay_s_p{p}")["mean"] for p in high) / sum(sizes[p] for p in high)

    hd = {c: high_delay(c) for c in SCENARIO2_CASES}
    lines.append(f"- *DQL3 flies near the shortest path.* Its tour is {d3:.0f} m; the shortest tour from the start is "
                 f"{shortest:.0f} m ({100 * (d3 / shortest - 1):.1f}% longer): {verdict(d3 <= 1.05 * shortest)}. "
                 f"*At the cost of high delay for the high priorities*, read as the highest mean delay of the "
                 f"priority-3 and -4 nodes of the three weight sets: DQL3 {hd['DQL3']:.1f} s, DQL1 {hd['DQL1']:.1f} s, "
                 f"DQL2 {hd['DQL2']:.1f} s: {verdict(less(max(hd['DQL1'], hd['DQL2']), hd['DQL3']))}.")
    lines.append(f"- *Energies fall from DQL1 through DQL2 to DQL3* (paper: 33.5 > 24.3 > 22.6 kJ); ours "
                 f"{e['DQL1'] / 1000:.2f} > {e['DQL2'] / 1000:.2f} > {e['DQL3'] / 1000:.2f} kJ: "
                 f"{verdict(less(e['DQL3'], e['DQL2']) and less(e['DQL2'], e['DQL1']))}. {SCENARIO2_CHOSEN}")
    if data.random:
        lines.append(render_random(data.random))
    return "\n".join(lines)


def render_random(rows):
    by_run = {}
    for r in rows:
        by_run.setdefault((r["combination"], r["seed"]), {})[r["policy"]] = r
    runs = [v for v in by_run.values() if {"greedy", "double-q", "optimal"} <= v.keys()]
    layouts = len({c for c, _ in by_run})
    n = len(runs)
    def value(v, policy, metric):
        return float(v[policy][metric])

    same = sum(1 for v in runs if v["double-q"]["order"] == v["greedy"]["order"])
    better = sum(1 for v in runs if less(value(v, "greedy", "discounted_return"), value(v, "double-q", "discounted_return")))
    worse = sum(1 for v in runs if less(value(v, "double-q", "discounted_return"), value(v, "greedy", "discounted_return")))
    optimal = sum(1 for v in runs
                  if not less(value(v, "double-q", "discounted_return"),
                              value(v, "optimal", "discounted_return") - 0.01 * abs(value(v, "optimal", "discounted_return"))))
    revenue = sum(1 for v in runs if not less(value(v, "double-q", "revenue"), value(v, "greedy", "revenue")))
    energy = sum(1 for v in runs if not less(value(v, "greedy", "energy_j"), value(v, "double-q", "energy_j")))
    seeds = n // max(layouts, 1)
    return (f"- *Beyond the paper's layouts* ({layouts} random layouts from `uavsim generate`, {seeds} "
            f"seed{'s' if seeds > 1 else ''} each, default weights): double-q flies greedy's tour in {same}/{n} runs; "
            f"its discounted return (what it maximises) is higher than greedy's in {better}/{n} and lower in {worse}/{n}, "
            f"and within 1% of the exact optimum's in {optimal}/{n}. Its undiscounted revenue is at least greedy's in "
            f"{revenue}/{n}, its energy at most greedy's in {energy}/{n}.")


def render(args):
    data = Data(args.results)
    tables = render_tables(data)
    claims = render_claims(data)
    n = int(data.s1.stat("base", "double-q", "revenue")["n"])
    figures_md = "\n".join([
        "![Learning curves, scenario 1](fig2-learning-curves.png)",
        "",
        f"*As the paper's Fig. 2, scenario 1:* double-q's accumulated reward and energy per training episode (grey: "
        f"every episode of one seed; blue: the 100-episode moving average, mean and range over {n} seeds), greedy's "
        "value (dashed) and the exploration schedule (below).",
        "",
        "![Trajectories, scenario 1](fig3-trajectories-scenario1.png)",
        "",
        "![Trajectories, scenario 2](fig4-trajectories-scenario2.png)",
        "",
        "*As the paper's Figs. 3 and 4:* the evaluation tours of the first seed, legs numbered in service order. The "
        "UAV flies straight; a leg that passes over another node is drawn bent around it.",
        "",
        "![Delay and energy, scenario 2](fig5-delay-energy.png)",
        "",
        f"*As the paper's Fig. 5, scenario 2:* mean service delay per priority class and energy, mean over {n} seeds "
        "with 95% confidence intervals."])
    results_md = "\n".join([
        "# Reproducing the paper",
        "",
        "Written by `scripts/reproduce-paper` from the files in `data/` (the sweeps' `runs.csv` and `summary.csv`, "
        "the learning-curve crossovers, the layouts); do not edit by hand. Figures in PNG and SVG beside this file.",
        "",
        "## Numbers", "", tables, "",
        "## The paper's claims, checked", "", claims, "",
        "## Figures", "", figures_md, ""])
    block = "\n".join([README_BEGIN, tables, "", "The paper's claims, checked on these runs:", "", claims,
                       "", figures_md.replace("](fig", "](docs/results/fig"), README_END])
    failures = []
    target = os.path.join(args.results, "results.md")
    failures += write_or_check(target, results_md, args.check)
    if args.readme:
        failures += write_or_check(args.readme, ur.replace_block(args.readme, README_BEGIN, README_END, block),
                                   args.check)
    if failures:
        raise SystemExit("out of date (run scripts/reproduce-paper): " + ", ".join(failures))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    f = sub.add_parser("figures")
    f.add_argument("--scenario1", required=True, help="the scenario 1 sweep's directory")
    f.add_argument("--scenario2", required=True, help="the scenario 2 sweep's directory (cases DQL1-3, shortest)")
    f.add_argument("--random", help="the random layouts sweep's directory")
    f.add_argument("--out", required=True)
    r = sub.add_parser("render")
    r.add_argument("--results", required=True, help="the directory that figures wrote")
    r.add_argument("--readme", help="README.md whose results block to write")
    r.add_argument("--check", action="store_true", help="compare instead of writing; fail if they differ")
    args = parser.parse_args()
    (figures if args.command == "figures" else render)(args)


if __name__ == "__main__":
    sys.exit(main())
