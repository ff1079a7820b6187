#!/usr/bin/python3
"""A mission in rounds (mission.mode = rounds), round by round: revenue and UAV energy (flights home
included) totalled so far, the mean age of information (a moving average), nodes alive, data lost and
battery swaps totalled so far, one line per run; below, the priorities the first run planned each round with (what the UAV learned from
the nodes' reports), node by node.

    scripts/plots/rounds.py --run "Double Q, frozen=RUN_DIR:double-q" --run "Greedy=RUN_DIR:greedy" \\
        --out docs/dynamics/rounds

Each --run is LABEL=RUN_DIR:POLICY, RUN_DIR a uavsim --output directory of a rounds-mode run (it holds
rounds.csv). Writes OUT.png and OUT.svg.
"""

import argparse
import itertools
import os

import uavsim_results as ur

# Lines of the runs: the Okabe-Ito colours the priorities do not use, then greys.
RUN_COLOURS = ["#0072B2", "#CC79A7", "#56B4E9", "0.15", "0.55", "#999933"]
RUN_STYLES = ["-", "--", "-.", ":", "-", "--"]


def parse_run(text):
    """LABEL=RUN_DIR:POLICY -> (label, run_dir, policy)."""
    label, sep, rest = text.partition("=")
    run_dir, sep2, policy = rest.rpartition(":")
    if not sep or not sep2 or not label or not run_dir or not policy:
        raise SystemExit(f"rounds.py: --run '{text}': expected LABEL=RUN_DIR:POLICY")
    return label, run_dir, policy


def read_rounds(run_dir, policy):
    """The rounds of `policy` in RUN_DIR/rounds.csv, in order; a clear error if there are none."""
    path = os.path.join(run_dir, "rounds.csv")
    if not os.path.exists(path):
        raise SystemExit(f"rounds.py: {path}: no such file (is {run_dir} the output of a run with mission.mode = rounds?)")
    rows = [r for r in ur.read_csv(path) if r["policy"] == policy]
    if not rows:
        policies = sorted({r["policy"] for r in ur.read_csv(path)})
        raise SystemExit(f"rounds.py: {path}: no rounds of policy '{policy}' (it has {', '.join(policies)})")
    rows.sort(key=lambda r: int(r["round"]))
    return rows


def plot_rounds(runs, out_base, window=10):
    """runs: list of (label, rows); window: rounds of the moving average. Writes OUT_BASE.png and .svg; returns their paths."""
    ur.use_style()
    fig = ur.plt.figure(figsize=(7.16, 6.2), constrained_layout=True)
    grid = fig.add_gridspec(3, 3, height_ratios=[1, 1, 0.9])
    # Totals so far for what adds up over a mission; a moving average for the age of information, which
    # jumps with every battery swap.
    panels = [
        ("(a) Revenue, total so far", lambda r: float(r["revenue"]), "total"),
        ("(b) UAV energy, total (MJ)", lambda r: float(r["energy_j"]) / 1e6, "total"),
        (f"(c) Mean AoI (s), {window}-round avg.", lambda r: float(r["mean_age_of_information_s"]), "average"),
        ("(d) Nodes alive", lambda r: int(r["nodes_alive"]), "step"),
        ("(e) Data lost, total (kB)", lambda r: float(r["lost_bytes"]) / 1e3, "total"),
        ("(f) Battery swaps, total", lambda r: int(r["battery_swaps"]), "total"),
    ]
    for k, (title, value, how) in enumerate(panels):
        ax = fig.add_subplot(grid[k // 3, k % 3])
        for (label, rows), colour, style in zip(runs, itertools.cycle(RUN_COLOURS), itertools.cycle(RUN_STYLES)):
            x = [int(r["round"]) for r in rows]
            y = [value(r) for r in rows]
            if how == "total":
                y = list(itertools.accumulate(y))
            if how == "average":
                w = min(window, len(y))
                x, y = x[w - 1:], ur.moving_average(y, w)
            if how == "step":
                ax.step(x, y, style, where="post", color=colour, linewidth=1.0, label=label)
            else:
                ax.plot(x, y, style, color=colour, linewidth=1.0, label=label)
        ax.set_title(title, loc="left")
        ax.set_xlabel("round")
        ax.grid(True, color="0.9", linewidth=0.5)
        if how != "average":
            ax.set_ylim(bottom=0 if value(rows[0]) >= 0 else None)
        if how == "step":
            ax.yaxis.set_major_locator(ur.matplotlib.ticker.MaxNLocator(integer=True))
        if k == 0:
            fig.legend(*ax.get_legend_handles_labels(), loc="lower center", bbox_to_anchor=(0.5, 1.0),
                       ncol=len(runs) if len(runs) <= 4 else 3, frameon=False)

    # The priorities planned with, node by node, of the first run: what the nodes' reports told the UAV.
    label, rows = runs[0]
    priorities = [[int(p) for p in r["planned_priority"].split()] for r in rows]
    ax = fig.add_subplot(grid[2, :])
    colours = ur.matplotlib.colors.ListedColormap([ur.PRIORITY_COLOURS[p] for p in range(1, 5)])
    node_count = len(priorities[0])
    image = ax.imshow([[p[i] for p in priorities] for i in range(node_count)], aspect="auto", cmap=colours,
                      vmin=0.5, vmax=4.5, interpolation="nearest", origin="lower",
                      extent=(int(rows[0]["round"]) - 0.5, int(rows[-1]["round"]) + 0.5, 0.5, node_count + 0.5))
    ax.set_yticks(range(1, node_count + 1), [f"node {i}" for i in range(1, node_count + 1)])
    ax.set_xlabel("round")
    ax.set_title(f"(g) Priorities planned with, from the nodes' last reports ({label})", loc="left")
    bar = fig.colorbar(image, ax=ax, ticks=[1, 2, 3, 4], pad=0.01, aspect=12)
    bar.ax.set_yticklabels([ur.PRIORITY_NAMES[p] for p in range(1, 5)])
    return ur.save_figure(fig, out_base)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--run", action="append", required=True, metavar="LABEL=RUN_DIR:POLICY",
                        help="a line of the figure (repeatable; the first one's priorities are drawn in (g))")
    parser.add_argument("--out", required=True, help="the figure's path without extension")
    parser.add_argument("--window", type=int, default=10, help="rounds of the age of information's moving average")
    args = parser.parse_args()
    runs = []
    for text in args.run:
        label, run_dir, policy = parse_run(text)
        runs.append((label, read_rounds(run_dir, policy)))
    if args.window < 1:
        raise SystemExit(f"rounds.py: --window={args.window}: must be a positive integer")
    for path in plot_rounds(runs, args.out, args.window):
        print(path)


if __name__ == "__main__":
    main()
