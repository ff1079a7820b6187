#!/usr/bin/python3
"""Delay and energy as the paper's Fig. 5: the mean service delay of each priority class and the UAV's
energy, per policy, from sweeps' summary.csv (mean over the seeds, error bars the 95% Student-t
confidence interval that uavsim sweep computed).

    scripts/plots/delay_energy.py --bar "Greedy=SWEEP:DQL1:greedy" --bar "DQL1=SWEEP:DQL1:double-q" \\
        --out docs/results/fig5-delay-energy

Each bar is LABEL=SWEEP_DIR:COMBINATION:POLICY.
"""

import argparse
import math
import sys

import uavsim_results as ur


def error(stat):
    return 0.0 if stat is None or math.isnan(stat["ci95_half_width"]) else stat["ci95_half_width"]


def plot_delay_energy(bars, out_base):
    """bars: (label, sweep_dir, combination, policy)."""
    ur.use_style()
    sweeps = {}
    rows = []
    for label, directory, combination, policy in bars:
        sweep = sweeps.setdefault(directory, ur.Sweep(directory))
        if sweep.stat(combination, policy, "energy_j") is None:
            raise SystemExit(f"{directory}/summary.csv has no combination '{combination}' with policy '{policy}' "
                             f"(combinations: {', '.join(sweep.combinations())})")
        rows.append({"label": label, "energy": sweep.stat(combination, policy, "energy_j"),
                     "delay": {p: sweep.stat(combination, policy, f"mean_delay_s_p{p}") for p in range(1, 5)}})
    priorities = [p for p in range(1, 5) if any(r["delay"][p] is not None for r in rows)]
    n_seeds = int(rows[0]["energy"]["n"])

    fig, (ax_delay, ax_energy) = ur.plt.subplots(1, 2, figsize=(7.16, 2.8), constrained_layout=True,
                                                 gridspec_kw={"width_ratios": [2.2, 1]})
    width = 0.8 / len(priorities)
    for k, p in enumerate(priorities):
        xs = [i - 0.4 + width * (k + 0.5) for i in range(len(rows))]
        means = [r["delay"][p]["mean"] if r["delay"][p] else 0.0 for r in rows]
        ax_delay.bar(xs, means, width * 0.92, yerr=[error(r["delay"][p]) for r in rows], capsize=2,
                     color=ur.PRIORITY_COLOURS[p], edgecolor="0.25", linewidth=0.5,
                     error_kw={"elinewidth": 0.8, "ecolor": "0.1"}, label=f"priority {p} ({ur.PRIORITY_NAMES[p]})")
    ax_delay.set_xticks(range(len(rows)))
    ax_delay.set_xticklabels([r["label"] for r in rows])
    ax_delay.set_ylabel("Mean service delay (s)")
    ax_delay.set_title("(a) Service delay by priority class", loc="left")
    ax_delay.legend(ncol=2, frameon=False, loc="upper left")
    low, high = ax_delay.get_ylim()
    ax_delay.set_ylim(0, high * 1.25)

    energy = [r["energy"]["mean"] / 1000 for r in rows]
    colours = [ur.BAR_COLOURS[i % len(ur.BAR_COLOURS)] for i in range(len(rows))]
    ax_energy.bar(range(len(rows)), energy, 0.6, yerr=[error(r["energy"]) / 1000 for r in rows], capsize=3,
                  color=colours, edgecolor="0.25", linewidth=0.5, error_kw={"elinewidth": 0.8, "ecolor": "0.1"})
    for i, e in enumerate(energy):
        ax_energy.annotate(f"{e:.1f}", xy=(i, e), xytext=(0, 3), textcoords="offset points", ha="center",
                           va="bottom", fontsize=7)
    ax_energy.set_xticks(range(len(rows)))
    ax_energy.set_xticklabels([r["label"] for r in rows])
    ax_energy.set_ylabel("UAV energy (kJ)")
    ax_energy.set_title("(b) Energy of the tour", loc="left")
    ax_energy.set_ylim(0, max(energy) * 1.18)
    fig.text(0.5, -0.02, f"Mean over {n_seeds} seeds; error bars: 95% confidence interval (Student t)",
             ha="center", va="top", fontsize=7, color="0.3")
    return ur.save_figure(fig, out_base)


def parse_bar(text):
    label, sep, rest = text.partition("=")
    parts = rest.rsplit(":", 2)
    if not sep or not label or len(parts) != 3 or not all(parts):
        raise argparse.ArgumentTypeError(f"'{text}': expected LABEL=SWEEP_DIR:COMBINATION:POLICY")
    return (label, *parts)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bar", action="append", type=parse_bar, required=True,
                        help="LABEL=SWEEP_DIR:COMBINATION:POLICY")
    parser.add_argument("--out", required=True, help="output file name without extension (.png and .svg)")
    args = parser.parse_args()
    print("\n".join(plot_delay_energy(args.bar, args.out)))


if __name__ == "__main__":
    sys.exit(main())
