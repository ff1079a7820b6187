#!/usr/bin/python3
"""Trajectories as the paper's Figs. 3 and 4: the grid of cells, the nodes coloured by priority, the
UAV's start, and the evaluation round's legs as arrows numbered in service order; one panel per policy.
A fleet's run (fleet.uavs > 1) draws each UAV's legs from its base in its own colour.

    scripts/plots/trajectories.py --panel "Greedy=RUN_DIR:greedy" --panel "Double Q=RUN_DIR:double-q" \\
        --out docs/results/fig3-trajectories

Each panel is LABEL=RUN_DIR:POLICY, RUN_DIR a uavsim --output directory. The grid is --cells cells of
--cell-size-m metres a side (the paper's 6 x 6 of 50 m), grown if a node lies outside it.
"""

import argparse
import math
import sys

import matplotlib.lines as mlines

import uavsim_results as ur


def passes_over(x0, y0, x1, y1, nodes, cell_m):
    """True if the straight leg runs across a node other than its ends."""
    dx, dy = x1 - x0, y1 - y0
    length2 = dx * dx + dy * dy
    for n in nodes:
        t = ((n["x_m"] - x0) * dx + (n["y_m"] - y0) * dy) / length2 if length2 else 0.0
        if 0.05 < t < 0.95 and math.hypot(x0 + t * dx - n["x_m"], y0 + t * dy - n["y_m"]) < 0.25 * cell_m:
            return True
    return False


def label_position(x0, y0, x1, y1, nodes, cell_m, bend):
    """Where along a leg its number goes: the middle of the (bent) leg, unless a node stands there."""
    # matplotlib's arc3 puts the control point at the chord's middle + bend * (dy, -dx); the curve's middle
    # is half-way there.
    ox, oy = 0.5 * bend * (y1 - y0), -0.5 * bend * (x1 - x0)
    for f in (0.5, 0.38, 0.62, 0.28, 0.72):
        x, y = x0 + f * (x1 - x0) + ox, y0 + f * (y1 - y0) + oy
        if all(math.hypot(x - n["x_m"], y - n["y_m"]) > 0.3 * cell_m for n in nodes):
            return x, y
    return x0 + 0.5 * (x1 - x0) + ox, y0 + 0.5 * (y1 - y0) + oy


def draw_trajectory(ax, summary, legs, title, cells, cell_m):
    nodes = summary["nodes"]
    start = summary["start_m"]
    extent_x = max([cells * cell_m] + [math.ceil(n["x_m"] / cell_m) * cell_m for n in nodes])
    extent_y = max([cells * cell_m] + [math.ceil(n["y_m"] / cell_m) * cell_m for n in nodes])
    ax.grid(True, color="0.88", linewidth=0.6, zorder=0)  # the ticks are the cell edges
    ax.set_axisbelow(True)

    # The legs: arrows from where the UAV was to the node it serves, numbered in service order. A fleet's
    # UAVs each from their base, in their own colour, each numbered in its own order.
    bases = summary.get("fleet", {}).get("bases_m") or [start]
    fleet = "fleet" in summary
    where = {}
    count = {}
    for leg in legs:
        k = leg.get("uav", 1)
        x0, y0 = where.get(k, bases[k - 1])
        count[k] = count.get(k, 0) + 1
        colour = uav_colour(k) if fleet else "0.15"
        x1, y1 = leg["x"], leg["y"]
        # A leg that would run across another node bends around it, so that no one reads it as two legs.
        bend = 0.3 if passes_over(x0, y0, x1, y1, nodes, cell_m) else 0.0
        ax.annotate("", xy=(x1, y1), xytext=(x0, y0), zorder=2,
                    arrowprops={"arrowstyle": "-|>", "color": colour, "linewidth": 1.1, "shrinkA": 4, "shrinkB": 9,
                                "mutation_scale": 9, "connectionstyle": f"arc3,rad={bend}"})
        mx, my = label_position(x0, y0, x1, y1, nodes, cell_m, bend)
        ax.text(mx, my, str(count[k]), ha="center", va="center", fontsize=6.5, color="0.1", zorder=4,
                bbox={"boxstyle": "circle,pad=0.18", "facecolor": "white", "edgecolor": "0.3" if not fleet else colour,
                      "linewidth": 0.6})
        where[k] = (x1, y1)

    for k, n in enumerate(nodes, start=1):
        ax.scatter(n["x_m"], n["y_m"], s=150, color=ur.PRIORITY_COLOURS[n["priority"]], edgecolor="0.2",
                   linewidth=0.7, zorder=3)
        ax.text(n["x_m"], n["y_m"], str(k), ha="center", va="center", fontsize=7, fontweight="bold", zorder=5)
    ax.scatter([b[0] for b in bases], [b[1] for b in bases], marker="s", s=70, color="black", zorder=5, clip_on=False)

    pad = 0.03 * max(extent_x, extent_y)
    ax.set_xlim(-pad, extent_x + pad)
    ax.set_ylim(-pad, extent_y + pad)
    ax.set_aspect("equal")
    ax.set_xticks(range(0, int(extent_x) + 1, int(cell_m)))
    ax.set_yticks(range(0, int(extent_y) + 1, int(cell_m)))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title, loc="left")


def uav_colour(k):
    """UAV k's colour (1-based) in a fleet's panel."""
    return ur.plt.get_cmap("tab10")((k - 1) % 10)


def legend_handles(priorities, uavs=0):
    handles = [mlines.Line2D([], [], linestyle="", marker="o", markersize=8, markerfacecolor=ur.PRIORITY_COLOURS[p],
                             markeredgecolor="0.2", label=f"priority {p} ({ur.PRIORITY_NAMES[p]})")
               for p in sorted(priorities)]
    handles.append(mlines.Line2D([], [], linestyle="", marker="s", markersize=6, color="black", label="UAV start"))
    handles.append(mlines.Line2D([], [], color="0.15", marker=">", markevery=[1], markersize=5,
                                 label="leg; its number: the service order"))
    handles.append(mlines.Line2D([], [], linestyle="", marker="$k$", markersize=7, color="black",
                                 label="node number k (scenario file order)"))
    for k in range(1, uavs + 1):
        handles.append(mlines.Line2D([], [], color=uav_colour(k), label=f"UAV {k}'s legs"))
    return handles


def plot_trajectories(panels, out_base, cells=6, cell_m=50.0, columns=None, subtitle=None):
    """panels: (label, run_dir, policy) triples."""
    ur.use_style()
    columns = columns or min(len(panels), 2)
    rows = math.ceil(len(panels) / columns)
    fig, axes = ur.plt.subplots(rows, columns, figsize=(3.4 * columns, 3.5 * rows + 0.4), constrained_layout=True,
                                squeeze=False)
    priorities = set()
    uavs = 0
    for ax, (label, run_dir, policy) in zip(axes.flat, panels):
        summary = ur.read_summary(run_dir)
        uavs = max(uavs, summary.get("fleet", {}).get("uavs", 0))
        e = ur.policy_run(summary, policy)["evaluation"]
        legs = ur.read_legs(run_dir, policy)
        priorities |= {n["priority"] for n in summary["nodes"]}
        title = f"{label}\n{e['energy_j'] / 1000:.1f} kJ, {e['distance_m']:.0f} m, revenue {e['revenue']:.0f}"
        draw_trajectory(ax, summary, legs, title, cells, cell_m)
    for ax in list(axes.flat)[len(panels):]:
        ax.set_visible(False)
    fig.legend(handles=legend_handles(priorities, uavs), loc="upper center", bbox_to_anchor=(0.5, 0.0),
               ncol=3, frameon=False)
    if subtitle:
        fig.suptitle(subtitle, fontsize=9)
    return ur.save_figure(fig, out_base)


def parse_panel(text):
    label, sep, rest = text.partition("=")
    run_dir, sep2, policy = rest.rpartition(":")
    if not sep or not sep2 or not label or not run_dir or not policy:
        raise argparse.ArgumentTypeError(f"'{text}': expected LABEL=RUN_DIR:POLICY")
    return label, run_dir, policy


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--panel", action="append", type=parse_panel, required=True, help="LABEL=RUN_DIR:POLICY")
    parser.add_argument("--cells", type=int, default=6, help="grid cells a side (default 6)")
    parser.add_argument("--cell-size-m", type=float, default=50.0, help="cell side, m (default 50)")
    parser.add_argument("--columns", type=int, help="panels per row (default 2)")
    parser.add_argument("--out", required=True, help="output file name without extension (.png and .svg)")
    args = parser.parse_args()
    if args.cells < 1 or args.cell_size_m <= 0:
        parser.error("--cells must be >= 1 and --cell-size-m > 0")
    print("\n".join(plot_trajectories(args.panel, args.out, args.cells, args.cell_size_m, args.columns)))


if __name__ == "__main__":
    sys.exit(main())
