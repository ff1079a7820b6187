#!/usr/bin/python3
"""The figures of docs/fleet.md, from scripts/reproduce-fleet's data alone:

    scripts/plots/fleet.py --data docs/fleet/data --out docs/fleet

OUT/fleet-k.png and .svg: makespan and mean delay against K, one panel per field size, a line per policy and
mode (the mean over the fields). OUT/a2g-rate.png and .svg: the rate right below the UAV against its
altitude, the runs' values as points over the formula of Al-Hourani et al. (2014) as curves.
"""

import argparse
import math
import os
import sys
from collections import defaultdict

import uavsim_results as ur

ENVIRONMENTS = {"suburban": (4.88, 0.43, 0.1, 21), "urban": (9.61, 0.16, 1.0, 20),
                "dense-urban": (12.08, 0.11, 1.6, 23), "high-rise": (27.23, 0.08, 2.3, 34)}


def formula_rate(env, h, f=2e9, bw=1e6, tx=20.0, n0=-174.0):
    """The rate right below a UAV at altitude h (theta = 90 degrees, d = h)."""
    a, b, eta_los, eta_nlos = ENVIRONMENTS[env]
    p_los = 1 / (1 + a * math.exp(-b * (90.0 - a)))
    pl = 20 * math.log10(4 * math.pi * f * h / 299792458) + p_los * eta_los + (1 - p_los) * eta_nlos
    return bw * math.log2(1 + 10 ** ((tx - pl - (n0 + 10 * math.log10(bw))) / 10))


def fleet_figure(rows, out):
    sizes = sorted({int(r["nodes"]) for r in rows})
    fig, axes = ur.plt.subplots(2, len(sizes), figsize=(3.6 * len(sizes), 5.4), constrained_layout=True, squeeze=False)
    groups = defaultdict(lambda: defaultdict(list))
    for r in rows:
        groups[(int(r["nodes"]), r["policy"], r["mode"])][int(r["uavs"])].append(r)
    for col, n in enumerate(sizes):
        for (size, policy, mode), by_k in sorted(groups.items()):
            if size != n:
                continue
            ks = sorted(by_k)
            if mode == "partition" and (n, policy, "shared") in groups and 1 in groups[(n, policy, "shared")]:
                ks = [1] + ks  # one UAV: the same run in both modes
                by_k = {**by_k, 1: groups[(n, policy, "shared")][1]}
            style = "-" if mode == "shared" else "--"
            for row, metric in enumerate(("makespan_s", "mean_delay_s")):
                ys = [sum(float(r[metric]) for r in by_k[k]) / len(by_k[k]) for k in ks]
                axes[row][col].plot(ks, ys, style, marker="o", markersize=3, label=f"{policy}, {mode}")
        axes[0][col].set_title(f"{n} nodes", loc="left")
        axes[0][col].set_ylabel("makespan (s)")
        axes[1][col].set_ylabel("mean delay (s)")
        axes[1][col].set_xlabel("UAVs (K)")
        for row in range(2):
            axes[row][col].set_xticks(sorted({int(r["uavs"]) for r in rows}))
    axes[0][0].legend(fontsize=7)
    return ur.save_figure(fig, os.path.join(out, "fleet-k"))


def rate_figure(rows, out):
    fig, ax = ur.plt.subplots(figsize=(4.4, 3.2), constrained_layout=True)
    heights = sorted({float(r["altitude_m"]) for r in rows})
    for env in ENVIRONMENTS:
        mine = sorted((float(r["altitude_m"]), float(r["rate_below_bps"])) for r in rows if r["environment"] == env)
        if not mine:
            continue
        grid = [heights[0] * (heights[-1] / heights[0]) ** (i / 200) for i in range(201)]
        line, = ax.plot(grid, [formula_rate(env, h) / 1e6 for h in grid], linewidth=1.0, label=f"{env} (formula)")
        ax.plot([h for h, _ in mine], [r / 1e6 for _, r in mine], "o", markersize=3.5, color=line.get_color())
    ax.set_xscale("log")
    ax.set_xlabel("altitude (m)")
    ax.set_ylabel("rate right below (Mbit/s)")
    ax.set_title("a2g rate: runs (points), formula (curves)", loc="left", fontsize=9)
    ax.legend(fontsize=7)
    return ur.save_figure(fig, os.path.join(out, "a2g-rate"))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--data", required=True, help="scripts/reproduce-fleet's data directory")
    parser.add_argument("--out", required=True, help="where the figures go")
    args = parser.parse_args()
    ur.use_style()
    files = fleet_figure(ur.read_csv(os.path.join(args.data, "fleet.csv")), args.out)
    files += rate_figure(ur.read_csv(os.path.join(args.data, "a2g_rate.csv")), args.out)
    print("\n".join(files))


if __name__ == "__main__":
    sys.exit(main())
