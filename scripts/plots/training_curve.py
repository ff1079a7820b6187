#!/usr/bin/python3
"""The learning curve of a ddqn training (the training.csv that uavsim train writes): the validation gap to
ils under greedy decoding, and the mean losses (the TD errors' Huber loss, and DQfD's margin loss where the
training had one), against the training steps.

    training_curve.py --curve training.csv --out BASE      writes BASE.png and BASE.svg
"""

import argparse
import math
import sys

import uavsim_results as ur


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--curve", required=True)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    ur.use_style()
    import matplotlib.pyplot as plt
    rows = ur.read_csv(args.curve)
    steps = [int(r["step"]) / 1000 for r in rows]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(4.2, 3.6), sharex=True)
    top.plot(steps, [100 * float(r["validation_gap"]) for r in rows], color="#D55E00", marker="o", ms=2, lw=1)
    top.set_ylabel("validation gap\nto ils (%)")
    for column, label, style in (("loss", "TD (Huber)", "-"), ("margin_loss", "margin", "--")):
        points = [(s, float(r[column])) for s, r in zip(steps, rows)
                  if r.get(column) and not math.isnan(float(r[column])) and float(r[column]) > 0]
        if points:
            bottom.plot(*zip(*points), color="0.3", lw=1, ls=style, label=label)
    bottom.set_yscale("log")
    bottom.set_ylabel("mean loss")
    if bottom.get_legend_handles_labels()[0]:
        bottom.legend(frameon=False, fontsize=7)
    bottom.set_xlabel("training steps (thousands)")
    ur.save_figure(fig, args.out)


if __name__ == "__main__":
    sys.exit(main())
