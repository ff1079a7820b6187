#!/usr/bin/python3
"""A scripted study over one of eq. 5's weights: greedy and double-q on the paper's scenario 2 as the
weight grows (by default w1, the reward per priority level served: the paper's DQL1 is w1 = 30000), every
run through uavsim.run() (the uavsim command's own run), and a figure of energy and revenue against it.

    python3 examples/python/weights_study.py [--weight=w1] [--values=30,300,3000,30000] [--seeds=1,2,3]
                                             [--episodes=8000] [--figure=weights.png]

Prints one line per value and policy (the means over the seeds) and what it found; writes the figure
(matplotlib). The suite runs it reduced (--values=30,30000 --seeds=1 --episodes=2000).
"""

import argparse
import os
import statistics
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.environ.get("UAVSIM_PYTHON_DIR", os.path.join(ROOT, "build", "python")))
import uavsim  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenario", default=os.path.join(ROOT, "scenarios", "paper-scenario2.ini"))
    parser.add_argument("--weight", default="w1", choices=["w1", "w2", "w3"], help="eq. 5's weight to vary")
    parser.add_argument("--values", default="30,300,3000,30000", help="its values, comma-separated")
    parser.add_argument("--seeds", default="1,2,3")
    parser.add_argument("--episodes", type=int, default=8000, help="double-q's training episodes")
    parser.add_argument("--figure", default="weights.png")
    args = parser.parse_args()
    weights = [float(w) for w in args.values.split(",")]
    key = f"revenue.{args.weight}"
    seeds = [int(s) for s in args.seeds.split(",")]

    rows = []  # (weight, policy, mean energy kJ, mean revenue, most common order)
    print(f"{args.weight:>7} {'policy':9} {'energy_kJ':>9} {'revenue':>12}  order")
    for w in weights:
        # The paper's schedule (epsilon 1 for the first eighth, 0 from four fifths on) over any episode count.
        training = {"training.episodes": args.episodes, "training.epsilon_hold": args.episodes // 8,
                    "training.epsilon_zero": args.episodes * 4 // 5}
        runs = [uavsim.run(args.scenario, {key: w, "seed": seed, **training}) for seed in seeds]
        for policy in ("greedy", "double-q"):
            evaluations = [next(r for r in run["runs"] if r["policy"] == policy)["evaluation"] for run in runs]
            energy = statistics.mean(e["energy_j"] for e in evaluations) / 1000
            revenue = statistics.mean(e["revenue"] for e in evaluations)
            orders = [" ".join(map(str, e["order"])) for e in evaluations]
            order = max(orders, key=orders.count)  # ties: the first seed's (a set's order varies with the hash seed)
            rows.append((w, policy, energy, revenue, order))
            print(f"{w:7g} {policy:9} {energy:9.3f} {revenue:12.1f}  {order}")

    dq = [r for r in rows if r[1] == "double-q"]
    greedy = [r for r in rows if r[1] == "greedy"]
    saving = 1 - dq[-1][2] / greedy[-1][2]
    change = f"{saving:.0%} less" if saving >= 0 else f"{-saving:.0%} more"
    print(f"found: as {args.weight} goes from {weights[0]:g} to {weights[-1]:g}, double-q's energy goes from "
          f"{dq[0][2]:.2f} to {dq[-1][2]:.2f} kJ (greedy's tour stays at {greedy[0][2]:.2f} kJ, whatever the "
          f"weights); at {args.weight} = {weights[-1]:g} double-q uses {change} energy than greedy")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6, 6), sharex=True)
    for policy, style in (("greedy", "--o"), ("double-q", "-s")):
        mine = [r for r in rows if r[1] == policy]
        top.plot([r[0] for r in mine], [r[2] for r in mine], style, label=policy)
    # Revenues under different weights are on different scales: what compares is double-q's margin.
    bottom.plot([r[0] for r in dq], [d[3] - g[3] for d, g in zip(dq, greedy)], "-s", color="C1")
    bottom.axhline(0.0, color="grey", linewidth=0.8)
    top.legend()
    top.set_title(f"{os.path.basename(args.scenario)}: mean over {len(seeds)} seed(s), {args.episodes} episodes")
    fig.tight_layout()
    tmp = args.figure + ".tmp.png"
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, args.figure)  # written whole or not at all
    print(f"figure: {args.figure}")


if __name__ == "__main__":
    main()
