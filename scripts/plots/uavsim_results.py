"""Readers of uavsim's outputs and the figure style shared by the plotting scripts.

Everything plotted comes from the files uavsim writes (README "Outputs"): a run's summary.json,
episodes.csv and trajectory.csv, and a sweep's runs.csv and summary.csv (docs/studies.md). Nothing here
knows a result.
"""

import csv
import json
import math
import os

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

# Priority colours (Okabe-Ito, readable with colour-blindness): 1 low .. 4 very high.
PRIORITY_NAMES = {1: "low", 2: "medium", 3: "high", 4: "very high"}
PRIORITY_COLOURS = {1: "#009E73", 2: "#F0E442", 3: "#E69F00", 4: "#D55E00"}
# Bars of policies: the baseline first (grey), then shades of blue, apart from the priority colours.
BAR_COLOURS = ["0.6", "#08519c", "#3182bd", "#6baed6", "#9ecae1", "#c6dbef"]

STYLE = {
    "font.size": 9,
    "axes.titlesize": 10,
    "axes.labelsize": 9,
    "legend.fontsize": 8,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "savefig.dpi": 300,
    "savefig.bbox": "tight",
    "svg.hashsalt": "uavsim",  # stable ids: the same data give the same SVG
    "svg.fonttype": "path",
}


def use_style():
    plt.rcParams.update(STYLE)


def save_figure(fig, base):
    """Writes BASE.png and BASE.svg, without timestamps, so the same data give the same files."""
    os.makedirs(os.path.dirname(os.path.abspath(base)), exist_ok=True)
    fig.savefig(base + ".png", metadata={"Software": None})
    fig.savefig(base + ".svg", dpi=150, metadata={"Date": None, "Creator": None})  # dpi: of rasterized parts only
    plt.close(fig)
    return [base + ".png", base + ".svg"]


def read_summary(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        return json.load(f)


def policy_run(summary, policy):
    for run in summary["runs"]:
        if run["policy"] == policy:
            return run
    raise SystemExit(f"{summary['scenario']}: no policy '{policy}' in the run "
                     f"(it has {', '.join(r['policy'] for r in summary['runs'])})")


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def read_episodes(run_dir, policy):
    """The training episodes of `policy`: lists of episode, epsilon, revenue, energy_j."""
    episodes, epsilon, revenue, energy = [], [], [], []
    for row in read_csv(os.path.join(run_dir, "episodes.csv")):
        if row["policy"] != policy:
            continue
        episodes.append(int(row["episode"]))
        epsilon.append(float(row["epsilon"]))
        revenue.append(float(row["revenue"]))
        energy.append(float(row["energy_j"]))
    return {"episode": episodes, "epsilon": epsilon, "revenue": revenue, "energy_j": energy}


def read_legs(run_dir, policy):
    """The evaluation legs of `policy`, in order (a fleet's: UAV by UAV): dicts with uav (1-based; 1 for one
    UAV), to (1-based node), x, y, distance_m."""
    legs = [r for r in read_csv(os.path.join(run_dir, "trajectory.csv")) if r["policy"] == policy]
    legs.sort(key=lambda r: (int(r.get("uav") or 1), int(r["leg"])))
    return [{"uav": int(r.get("uav") or 1), "to": int(r["to"]), "x": float(r["x"]), "y": float(r["y"]),
             "distance_m": float(r["distance_m"])} for r in legs]


class Sweep:
    """A sweep's directory: its runs.csv (one row per run and policy) and summary.csv (or copies of them
    named PREFIXruns.csv and PREFIXsummary.csv)."""

    def __init__(self, directory, prefix=""):
        self.directory = directory
        self.runs = read_csv(os.path.join(directory, prefix + "runs.csv"))
        self.summary = read_csv(os.path.join(directory, prefix + "summary.csv"))

    def run_dirs(self, combination=None, policy=None):
        """The run directories (absolute) of a combination, in seed order."""
        rows = [r for r in self.runs
                if (combination is None or r["combination"] == combination)
                and (policy is None or r["policy"] == policy)]
        rows.sort(key=lambda r: int(r["seed"]))
        seen, dirs = set(), []
        for r in rows:
            d = os.path.join(self.directory, r["run_dir"])
            if d not in seen:
                seen.add(d)
                dirs.append(d)
        return dirs

    def rows(self, combination, policy):
        return [r for r in self.runs if r["combination"] == combination and r["policy"] == policy]

    def stat(self, combination, policy, metric):
        """summary.csv's row for one metric: n, mean, ci95_half_width... as floats (None if absent)."""
        for r in self.summary:
            if r["combination"] == combination and r["policy"] == policy and r["metric"] == metric:
                return {k: float(r[k]) for k in ("n", "mean", "stddev", "ci95_half_width", "ci95_low", "ci95_high")}
        return None

    def combinations(self):
        seen = []
        for r in self.runs:
            if r["combination"] not in seen:
                seen.append(r["combination"])
        return seen


def moving_average(values, window):
    """Trailing mean over `window` episodes, from the window-th episode on."""
    out, total = [], 0.0
    for i, v in enumerate(values):
        total += v
        if i >= window:
            total -= values[i - window]
        if i >= window - 1:
            out.append(total / window)
    return out


# ---- tables and generated documents -------------------------------------------------------------------

def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        w.writerows(rows)


def ci(stat, scale=1.0, digits=1):
    """A summary.csv row as "mean ± half-width" (the 95% CI), "—" for none, the mean alone for n = 1."""
    if stat is None:
        return "—"
    mean = stat["mean"] * scale
    half = stat["ci95_half_width"] * scale
    if math.isnan(half):
        return f"{mean:.{digits}f}"
    return f"{mean:.{digits}f} ± {half:.{digits}f}"


def write_or_check(path, text, check):
    """Writes TEXT to PATH, or with check compares them; returns [PATH] if they differ."""
    if check:
        with open(path) as f:
            return [] if f.read() == text else [path]
    with open(path, "w") as f:
        f.write(text)
    print(path)
    return []


def replace_block(path, begin, end, block):
    """The text of PATH with everything from the line BEGIN to the line END replaced by BLOCK (which holds
    both markers)."""
    with open(path) as f:
        text = f.read()
    if begin not in text or end not in text:
        raise SystemExit(f"{path}: no generated block ({begin} ... {end})")
    before, rest = text.split(begin, 1)
    _, after = rest.split(end, 1)
    return before + block + after
