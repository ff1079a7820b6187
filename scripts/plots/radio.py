#!/usr/bin/python3
"""The figure of docs/radio.md, from scripts/reproduce-radio's data alone:

    scripts/plots/radio.py --data docs/radio/data --out docs/radio

OUT/in-flight.png and .svg: the fly-hover-communicate trade-off: the UAV's energy, the mission time and the
revenue against the data per node, for greedy and ils, hovering only (dashed) and collecting in flight
(solid); the mean over the fields with its 95% interval as a band.
"""

import argparse
import math
import os
import statistics
import sys
from collections import defaultdict

from scipy import stats

import uavsim_results as ur


def mean_interval(xs):
    m = statistics.fmean(xs)
    if len(xs) < 2:
        return m, 0.0
    return m, stats.t.ppf(0.975, len(xs) - 1) * statistics.stdev(xs) / math.sqrt(len(xs))


def in_flight_figure(rows, out):
    metrics = (("energy_j", "UAV energy (kJ)", 1000.0), ("mission_s", "mission time (s)", 1.0),
               ("revenue", "revenue (eq. 5)", 1.0))
    fig, axes = ur.plt.subplots(1, len(metrics), figsize=(10.5, 3.2), constrained_layout=True)
    groups = defaultdict(lambda: defaultdict(list))
    for r in rows:
        groups[(r["policy"], int(float(r["in_flight_range_m"])))][float(r["data_mb"])].append(r)
    colours = {}
    for (policy, range_m), by_data in sorted(groups.items()):
        data = sorted(by_data)
        for ax, (metric, label, scale) in zip(axes, metrics):
            stats_ = [mean_interval([float(r[metric]) / scale for r in by_data[d]]) for d in data]
            ys = [m for m, _ in stats_]
            style = "-" if range_m > 0 else "--"
            kwargs = {"color": colours[policy]} if policy in colours else {}
            line, = ax.plot(data, ys, style, marker="o", markersize=3,
                            label=f"{policy}, {'in flight (100 m)' if range_m > 0 else 'hover only'}", **kwargs)
            colours.setdefault(policy, line.get_color())
            ax.fill_between(data, [m - h for m, h in stats_], [m + h for m, h in stats_], color=line.get_color(),
                            alpha=0.15, linewidth=0)
            ax.set_xscale("log")
            ax.set_xlabel("data per node (MB)")
            ax.set_ylabel(label)
    axes[0].legend(fontsize=7)
    axes[0].set_title("fly, hover, communicate", loc="left", fontsize=9)
    return ur.save_figure(fig, os.path.join(out, "in-flight"))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--data", required=True, help="scripts/reproduce-radio's data directory")
    parser.add_argument("--out", required=True, help="where the figure goes")
    args = parser.parse_args()
    ur.use_style()
    print("\n".join(in_flight_figure(ur.read_csv(os.path.join(args.data, "in_flight.csv")), args.out)))


if __name__ == "__main__":
    sys.exit(main())
