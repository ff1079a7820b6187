#!/usr/bin/python3
"""Learning curves as the paper's Fig. 2: accumulated reward (the episode's revenue) and UAV energy per
training episode of a learner, over one or more runs (seeds), with a moving average, a baseline policy's
value as a horizontal line, and the exploration schedule (epsilon) on the right axis.

    scripts/plots/learning_curves.py RUN_DIR [RUN_DIR ...] --out docs/results/fig2-learning-curves

Each RUN_DIR is a uavsim --output directory (or use --sweep DIR [--combination C] for a sweep's runs).
"""

import argparse
import statistics
import sys

import uavsim_results as ur


def crossover_episode(episodes, average, baseline, higher_is_better):
    """The first episode from which the moving average stays at least as good as the baseline to the end
    of training (None if it ends worse)."""
    first = None
    for episode, value in zip(episodes, average):
        good = value >= baseline if higher_is_better else value <= baseline
        if good and first is None:
            first = episode
        elif not good:
            first = None
    return first


def learning_data(run_dirs, policy, baseline, window):
    """Per run: the learner's episodes and moving averages, the baseline's evaluation, the crossovers."""
    runs = []
    for d in run_dirs:
        summary = ur.read_summary(d)
        e = ur.read_episodes(d, policy)
        if len(e["episode"]) < window:
            raise SystemExit(f"{d}: {policy} has {len(e['episode'])} training episodes, fewer than the window {window}")
        base = ur.policy_run(summary, baseline)["evaluation"]
        run = {"dir": d, "seed": summary["seed"], "episodes": e, "baseline_revenue": base["revenue"],
               "baseline_energy_j": base["energy_j"],
               "ma_episode": e["episode"][window - 1:],
               "ma_revenue": ur.moving_average(e["revenue"], window),
               "ma_energy_j": ur.moving_average(e["energy_j"], window)}
        run["revenue_crossover"] = crossover_episode(run["ma_episode"], run["ma_revenue"], base["revenue"], True)
        run["energy_crossover"] = crossover_episode(run["ma_episode"], run["ma_energy_j"], base["energy_j"], False)
        runs.append(run)
    return runs


def plot_learning_curves(run_dirs, out_base, policy="double-q", baseline="greedy", window=100,
                         policy_label="Double Q-learning", baseline_label="Greedy (nearest neighbour)"):
    ur.use_style()
    runs = learning_data(run_dirs, policy, baseline, window)
    fig, grid = ur.plt.subplots(2, 2, figsize=(7.16, 3.3), sharex=True, constrained_layout=True,
                                gridspec_kw={"height_ratios": [4, 1]})
    panels = [("revenue", "Accumulated reward", 1.0, "revenue_crossover", "(a) Accumulated reward"),
              ("energy_j", "UAV energy (kJ)", 1e-3, "energy_crossover",
               "(b) Total UAV energy consumption per episode")]
    first = runs[0]
    n = len(runs)
    legend = {}  # label -> artist, from the first panel, in the order drawn
    for column, (key, ylabel, scale, crossover_key, title) in enumerate(panels):
        ax, eps = grid[0][column], grid[1][column]
        artists = []
        # Every few episodes of the moving averages: ~1500 points a curve are finer than the print (and keep
        # the SVG small).
        step = max(1, len(first["ma_episode"]) // 1500)
        x = first["ma_episode"][::step]
        series = [[v * scale for v in r["ma_" + key][::step]] for r in runs]
        mean = [statistics.fmean(col) for col in zip(*series)]
        artists += ax.plot(x, mean, color="#0072B2", linewidth=1.2, zorder=3,
                           label=f"{policy_label}: {window}-episode moving average" + (f", mean of {n} seeds" if n > 1 else ""))
        if n > 1:
            artists.append(ax.fill_between(x, [min(col) for col in zip(*series)], [max(col) for col in zip(*series)],
                                           color="#0072B2", alpha=0.3, linewidth=0, zorder=2,
                                           label=f"moving average: range over the {n} seeds"))
        artists += ax.plot(first["episodes"]["episode"], [v * scale for v in first["episodes"][key]], color="0.72",
                           linewidth=0.3, rasterized=True, zorder=1, label=f"each episode (seed {first['seed']})")
        base = statistics.fmean(r["baseline_" + key] for r in runs) * scale
        artists.append(ax.axhline(base, color="#D55E00", linestyle="--", linewidth=1.1, zorder=4, label=baseline_label))
        crossovers = [r[crossover_key] for r in runs if r[crossover_key] is not None]
        if crossovers:
            c = statistics.median(crossovers)
            artists.append(ax.axvline(c, color="0.3", linestyle=":", linewidth=0.9, label=(
                "moving average better than greedy from here on" + (" (median of the seeds)" if n > 1 else ""))))
            eps.axvline(c, color="0.3", linestyle=":", linewidth=0.9)
            eps.annotate(f"episode {c:.0f}", xy=(c, 0.55), xytext=(3, 0), textcoords="offset points",
                         ha="left", va="center", fontsize=7, color="0.2")
        if column == 0:
            legend = {a.get_label(): a for a in artists}
        ax.set_ylabel(ylabel)
        ax.set_title(title, loc="left")
        # The exploration schedule, under each panel.
        eps.plot(first["episodes"]["episode"], first["episodes"]["epsilon"], color="0.3", linewidth=1.0)
        eps.set_ylim(-0.05, 1.1)
        eps.set_yticks([0, 1])
        eps.set_ylabel("epsilon")
        eps.set_xlabel("Training episode")
        eps.set_xlim(0, first["episodes"]["episode"][-1])
    fig.legend(list(legend.values()), list(legend.keys()), loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=2,
               frameon=False)
    return ur.save_figure(fig, out_base), runs


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="*", help="uavsim --output directories")
    parser.add_argument("--sweep", help="a sweep directory: plot its runs (of --combination)")
    parser.add_argument("--combination", help="with --sweep: the combination to plot")
    parser.add_argument("--policy", default="double-q")
    parser.add_argument("--baseline", default="greedy")
    parser.add_argument("--window", type=int, default=100, help="moving-average window, episodes")
    parser.add_argument("--out", required=True, help="output file name without extension (.png and .svg)")
    args = parser.parse_args()
    dirs = list(args.runs)
    if args.sweep:
        dirs += ur.Sweep(args.sweep).run_dirs(args.combination, args.policy)
    if not dirs:
        parser.error("give run directories or --sweep")
    if args.window < 1:
        parser.error("--window must be >= 1")
    files, _ = plot_learning_curves(dirs, args.out, args.policy, args.baseline, args.window)
    print("\n".join(files))


if __name__ == "__main__":
    sys.exit(main())
