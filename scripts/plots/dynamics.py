#!/usr/bin/python3
"""The measurements of docs/dynamics.md from the sweep that scripts/reproduce-dynamics runs.

    dynamics.py figures --sweep SWEEP --out docs/dynamics
        OUT/data/ (the sweep's runs.csv and summary.csv, and the first seed's rounds.csv of every case) and
        the figure OUT/rounds.png and .svg, drawn from OUT/data/ alone
    dynamics.py data --sweep SWEEP --out DIR
        OUT/data/ alone, of whichever cases the sweep holds (a subset, for the test suite's rerun)
    dynamics.py render --results docs/dynamics --doc docs/dynamics.md [--check]
        the block of DOC between its dynamics markers, from OUT/data/ alone; with --check, fails if it
        differs from what is committed

Every number comes from uavsim's outputs.
"""

import argparse
import os
import shutil
import sys

import rounds
import uavsim_results as ur

BEGIN = "<!-- dynamics:begin (scripts/reproduce-dynamics writes this block from docs/dynamics/data) -->"
END = "<!-- dynamics:end -->"

# The sweep's cases (scripts/reproduce-dynamics): name -> (policy, what it is, the options that make it).
CASES = {
    "frozen": ("double-q", "double-q, frozen", "`--mission.learning=false`"),
    "rounds-only": ("double-q", "double-q, online, rounds only", "`--mission.replan_episodes=0`"),
    "replanning": ("double-q", "double-q, online with replanning", "(the scenario's: 2000 episodes)"),
    "replanning-8000": ("double-q", "double-q, online with longer replanning", "`--mission.replan_episodes=8000`"),
    "q-learning": ("q-learning", "q-learning, online with replanning", "`--policy=q-learning`"),
    "greedy": ("greedy", "greedy", "`--policy=greedy`"),
    "optimal": ("optimal", "optimal: each round's fault-free plan, solved exactly", "`--policy=optimal`"),
}
LONG_CASES = {
    "long-frozen": ("double-q", "double-q, frozen", "`--mission.learning=false`"),
    "long-rounds-only": ("double-q", "double-q, online, rounds only", "`--mission.replan_episodes=0`"),
    "long-replanning": ("double-q", "double-q, online with replanning", "(2000 episodes)"),
}
# The figure's lines: case, label.
FIGURE = [("replanning", "Double Q, online + replanning"), ("frozen", "Double Q, frozen"),
          ("rounds-only", "Double Q, online, rounds only"), ("greedy", "Greedy"),
          ("optimal", "Optimal, fault-free plan")]


def data(args):
    """OUT/data from the sweep: of every case it holds (scripts/reproduce-dynamics --cases runs a subset)."""
    data = os.path.join(args.out, "data")
    os.makedirs(data, exist_ok=True)
    sweep = ur.Sweep(args.sweep)
    present = set(sweep.combinations())
    shutil.copyfile(os.path.join(args.sweep, "runs.csv"), os.path.join(data, "runs.csv"))
    shutil.copyfile(os.path.join(args.sweep, "summary.csv"), os.path.join(data, "summary.csv"))
    # Per case, the mission's length (from its first run); the first seed's rounds of the figure's cases.
    cases = []
    for case, (policy, _, _) in {**CASES, **LONG_CASES}.items():
        if case in present:
            first = sweep.run_dirs(case, policy)[0]
            cases.append([case, policy, ur.policy_run(ur.read_summary(first), policy)["mission_totals"]["rounds"]])
    ur.write_csv(os.path.join(data, "cases.csv"), ["case", "policy", "rounds"], cases)
    for case, _ in FIGURE:
        if case in present:
            policy = CASES[case][0]
            rows = rounds.read_rounds(sweep.run_dirs(case, policy)[0], policy)
            ur.write_csv(os.path.join(data, f"rounds-{case}.csv"), list(rows[0]), [list(r.values()) for r in rows])


def figures(args):
    data(args)
    draw(args.out)


def draw(out):
    runs = [(label, ur.read_csv(os.path.join(out, "data", f"rounds-{case}.csv"))) for case, label in FIGURE]
    for path in rounds.plot_rounds(runs, os.path.join(out, "rounds")):
        print(path)


def percent_above(a, b):
    """How far total revenue a is above b, in percent of |b|."""
    return 100.0 * (a - b) / abs(b)


def percent_text(value):
    text = f"{value:.2f}%" if abs(value) < 1 else f"{value:.1f}%"
    return "0.0%" if text == "-0.0%" else text


def render(args):
    sweep = ur.Sweep(os.path.join(args.results, "data"))

    def stat(case, metric):
        return sweep.stat(case, CASES.get(case, LONG_CASES.get(case))[0], metric)

    def mean(case, metric):
        return stat(case, metric)["mean"]

    n = int(stat("replanning", "revenue")["n"])
    seeds = sorted({int(r["seed"]) for r in sweep.runs})
    optimum = mean("optimal", "revenue")

    def table(cases, with_optimum):
        head = "| policy | options | total revenue | energy (MJ) | battery swaps | nodes alive at the end | mean AoI (s) |"
        rule = "|---|---|---:|---:|---:|---:|---:|"
        if with_optimum:
            head = head.replace("| total revenue |", "| total revenue | below the fault-free plan's optimum |")
            rule += "---:|"
        lines = [head, rule]
        for case, (_, what, options) in cases.items():
            cells = [what, options, ur.ci(stat(case, "revenue"), 1.0, 0)]
            if with_optimum:
                cells.append(percent_text(-percent_above(mean(case, "revenue"), optimum)))
            cells += [ur.ci(stat(case, "energy_j"), 1e-6, 3), ur.ci(stat(case, "battery_swaps"), 1.0, 1),
                      ur.ci(stat(case, "nodes_alive"), 1.0, 1), ur.ci(stat(case, "mean_age_of_information_s"), 1.0, 1)]
            lines.append("| " + " | ".join(cells) + " |")
        return "\n".join(lines)

    def beats(a, b):
        """Seeds on which case a's total revenue is above case b's."""
        revenue = {(r["combination"], int(r["seed"])): float(r["revenue"]) for r in sweep.runs}
        return sum(revenue[(a, s)] > revenue[(b, s)] for s in seeds)

    mission_rounds = {r["case"]: int(r["rounds"]) for r in ur.read_csv(os.path.join(args.results, "data", "cases.csv"))}
    rounds_count, long_rounds = mission_rounds["replanning"], mission_rounds["long-frozen"]
    def compared(a, b):
        """a's mean total revenue against b's, in words, with the seeds on which a is above b."""
        above = percent_above(mean(a, "revenue"), mean(b, "revenue"))
        return (f"{percent_text(abs(above))} {'above' if above >= 0 else 'below'}",
                f"above on {beats(a, b)} of {n} seeds", above >= 0)

    replan, replan_seeds, _ = compared("replanning", "frozen")
    against_greedy, against_greedy_seeds, _ = compared("replanning", "greedy")
    long_plan, long_plan_seeds, _ = compared("replanning-8000", "greedy")
    alone, alone_seeds, alone_beats = compared("rounds-only", "frozen")
    long_alone, long_alone_seeds, long_alone_beats = compared("long-rounds-only", "long-frozen")
    long_replan, long_replan_seeds, _ = compared("long-replanning", "long-frozen")
    findings = [
        f"- Double-q with replanning ends {replan} the frozen policy's total revenue ({replan_seeds}), and "
        f"{percent_text(-percent_above(mean('replanning', 'revenue'), optimum))} below optimal's (the optimum of the "
        "fault-free plan); q-learning "
        f"with replanning {percent_text(-percent_above(mean('q-learning', 'revenue'), optimum))} below it. Against "
        f"greedy, double-q with replanning ends {against_greedy} ({against_greedy_seeds}); with 8000 replanning "
        f"episodes (the paper's training length) it ends {long_plan} greedy ({long_plan_seeds}) and "
        f"{percent_text(-percent_above(mean('replanning-8000', 'revenue'), optimum))} below the optimum of the "
        "fault-free plan. Over "
        f"{long_rounds} rounds, replanning ends {long_replan} the frozen policy ({long_replan_seeds}). The test "
        "`Rounds.OnlineLearningBeatsAFrozenPolicyWhenPrioritiesChange` holds double-q with replanning at least 10% "
        "ahead of the frozen policy on seed 1.",
        f"- Learning from the rounds alone ends {alone} the frozen policy over {rounds_count} rounds ({alone_seeds}), "
        f"and {long_alone} it over {long_rounds} rounds with drains 12 times slower ({long_alone_seeds})."
        + ("" if alone_beats or long_alone_beats else
           " It does not pay here: each new priority vector's state-action pairs are explored one real round at a "
           "time, and the battery swaps, whose timing depends on a battery level the state does not hold, add "
           "revenue noise the table cannot explain."),
        f"- The frozen policy uses {mean('frozen', 'energy_j') / mean('replanning', 'energy_j'):.2f} times the "
        f"energy of double-q with replanning, with {mean('frozen', 'battery_swaps'):.1f} battery swaps against "
        f"{mean('replanning', 'battery_swaps'):.1f}.",
    ]
    block = "\n".join([
        BEGIN,
        f"Mean over {n} seeds ({seeds[0]}-{seeds[-1]}) with its 95% confidence interval (Student t, computed by "
        f"`uavsim sweep`), {rounds_count} rounds of `scenarios/dynamic-priorities.ini`; the mean age of information "
        "is over every node of every round. Greedy and optimal use no random numbers: their intervals are 0. "
        "Optimal solves each round exactly as planned: the largest discounted return of the round for the priorities "
        "of the nodes' last reports, with no fault, no node death and no battery swap, and nothing of the rounds "
        "after (the optimum of the fault-free plan). It is a reference, not a bound on a mission's total revenue, "
        "which another policy may exceed.",
        "",
        table(CASES, True),
        "",
        *findings,
        "",
        f"The same over {long_rounds} rounds with node batteries of 1200 J (`--nodes.battery_j=1200 "
        f"--mission.rounds={long_rounds}`): the nodes' priorities change 12 times more slowly.",
        "",
        table(LONG_CASES, False),
        "",
        "![A mission in rounds](dynamics/rounds.png)",
        "",
        "*Seed 1, round by round:* (a)-(f) what each policy's mission adds up to; (g) the priorities that double-q "
        "with replanning planned each round with, learned from the nodes' reports at its collections.",
        END])
    failures = ur.write_or_check(args.doc, ur.replace_block(args.doc, BEGIN, END, block), args.check)
    if failures:
        raise SystemExit("out of date (run scripts/reproduce-dynamics): " + ", ".join(failures))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    for name in ("figures", "data"):
        f = sub.add_parser(name)
        f.add_argument("--sweep", required=True, help="the directory of scripts/reproduce-dynamics's sweep")
        f.add_argument("--out", required=True)
    r = sub.add_parser("render")
    r.add_argument("--results", required=True, help="the directory that figures wrote")
    r.add_argument("--doc", required=True, help="the markdown file whose dynamics block to write")
    r.add_argument("--check", action="store_true", help="compare instead of writing; fail if they differ")
    args = parser.parse_args()
    {"figures": figures, "data": data, "render": render}[args.command](args)


if __name__ == "__main__":
    sys.exit(main())
