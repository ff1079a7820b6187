#!/usr/bin/python3
"""Prints scripts/bench --ddqn's comparison from its results: bench_ddqn's Google Benchmark JSON (one file per
round) and ddqn_torch.py's JSON lines (one per round, size and PyTorch configuration, each tagged with its
configuration). Per side and size, a run's figure is the median of its repetitions; over rounds and
configurations each side keeps its best run (on a shared machine, the least disturbed). The last line is
the n = 20 comparison.

Usage: ddqn_report.py RESULTS_DIR  (writes RESULTS_DIR/ddqn.md and prints it)
"""
import json
import pathlib
import re
import sys


def cpp_runs(results):
    """(architecture, n, workers) -> [median steps/s of each round], and the acting forward's us."""
    training, acting = {}, {}
    for path in sorted(results.glob("bench_ddqn-*.json")):
        for b in json.loads(path.read_text())["benchmarks"]:
            if b.get("error_occurred"):
                sys.exit(f"ddqn_report.py: {b['run_name']}: {b.get('error_message')}")
            name = b["run_name"]
            m = re.match(r"BM_DdqnUpdate/(\w+)/n:(\d+)/workers:(\d+)", name)
            if m and b.get("aggregate_name") == "median":
                key = (m.group(1), int(m.group(2)), int(m.group(3)))
                training.setdefault(key, []).append(1e6 / b["real_time"])  # real_time in us per step
            m = re.match(r"BM_ActingForward/n:(\d+)/attention:(\d)", name)
            if m and b.get("run_type") == "iteration":
                acting.setdefault((int(m.group(1)), int(m.group(2))), []).append(b["time_per_decision"] * 1e6)
    return training, acting


def main():
    results = pathlib.Path(sys.argv[1])
    training, acting = cpp_runs(results)
    torch_runs = [json.loads(line) for line in (results / "ddqn_torch.jsonl").read_text().splitlines() if line.strip()]
    lines = ["| n | C++ 2 workers (steps/s) | C++ 1 worker | PyTorch best (steps/s) | its configuration | ratio |",
             "|---|---|---|---|---|---|"]
    last = None
    for n in (20, 100):
        two = max(training.get(("pooled", n, 2), [0.0]))
        one = max(training.get(("pooled", n, 1), [0.0]))
        cpp = max(one, two)
        runs = [r for r in torch_runs if r["n"] == n]
        if not runs or cpp == 0.0:
            continue
        best = max(runs, key=lambda r: r["steps_per_s"])
        ratio = cpp / best["steps_per_s"]
        lines.append(f"| {n} | {two:.1f} | {one:.1f} | {best['steps_per_s']:.1f} | {best['configuration']} | {ratio:.1f} |")
        if n == 20:
            last = f"ddqn training: {cpp:.1f} steps/s, PyTorch: {best['steps_per_s']:.1f} steps/s, ratio {ratio:.1f}"
    lines.append("")
    lines.append("Every PyTorch configuration (median steps/s of each round):")
    configurations = sorted({(r["n"], r["configuration"]) for r in torch_runs})
    for n, configuration in configurations:
        rates = [r["steps_per_s"] for r in torch_runs if r["n"] == n and r["configuration"] == configuration]
        lines.append(f"- n = {n}, {configuration}: {', '.join(f'{x:.1f}' for x in rates)}")
    if ("attention", 20, 2) in training:
        lines.append(f"- C++ attention architecture, n = 20, 2 workers: {max(training[('attention', 20, 2)]):.1f} steps/s")
    for (n, attention), times in sorted(acting.items()):
        lines.append(f"- acting forward pass, one set of {n} items ({'attention' if attention else 'pooled'}): "
                     f"{min(times):.1f} us per decision")
    if last is None:
        sys.exit("ddqn_report.py: no n = 20 result on both sides")
    lines.append("")
    lines.append(last)
    text = "\n".join(lines) + "\n"
    (results / "ddqn.md").write_text(text)
    print(text, end="")


if __name__ == "__main__":
    main()
