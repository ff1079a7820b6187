#!/usr/bin/python3
"""Prints scripts/bench --ddqn's comparison from its results: bench_ddqn's Google Benchmark JSON (one file per
round) and ddqn_torch.py's JSON lines (one per round, size and PyTorch configuration, each tagged with its
configuration). Per side and size, a run's figure is the median of its repetitions; over rounds and
configurations each side keeps its best run (on a shared machine, the least disturbed). The last line is
the n = 20 comparison on the shipped model's network.

Usage: ddqn_report.py RESULTS_DIR  (writes RESULTS_DIR/ddqn.md and prints it)
"""
import json
import pathlib
import re
import sys


def cpp_runs(results):
    """(network, n, workers) -> [median steps/s of each round], and (network, n) -> the acting forward's us."""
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
            m = re.match(r"BM_ActingForward/(\w+)/n:(\d+)", name)
            if m and b.get("run_type") == "iteration":
                acting.setdefault((m.group(1), int(m.group(2))), []).append(b["time_per_decision"] * 1e6)
    return training, acting


NETWORKS = (("shipped", "the shipped model's network (attention, 32 wide, F = 12, G = 6)"),
            ("pooled", "the library's default network (pooled, 64 wide, F = 10, G = 6)"))


def main():
    results = pathlib.Path(sys.argv[1])
    training, acting = cpp_runs(results)
    torch_runs = [json.loads(line) for line in (results / "ddqn_torch.jsonl").read_text().splitlines() if line.strip()]
    lines = ["| network | n | C++ 2 workers (steps/s) | C++ 1 worker | PyTorch best (steps/s) | its configuration "
             "| ratio |",
             "|---|---|---|---|---|---|---|"]
    comparisons = {}
    for network, _ in NETWORKS:
        for n in (20, 100):
            two = max(training.get((network, n, 2), [0.0]))
            one = max(training.get((network, n, 1), [0.0]))
            cpp = max(one, two)
            runs = [r for r in torch_runs if r["network"] == network and r["n"] == n]
            if not runs or cpp == 0.0:
                continue
            best = max(runs, key=lambda r: r["steps_per_s"])
            ratio = cpp / best["steps_per_s"]
            lines.append(f"| {network} | {n} | {two:.1f} | {one:.1f} | {best['steps_per_s']:.1f} | "
                         f"{best['configuration']} | {ratio:.1f} |")
            comparisons[(network, n)] = (cpp, best["steps_per_s"], ratio)
    lines += ["", "Networks: " + "; ".join(f"{name}: {what}" for name, what in NETWORKS) + ".", "",
              "Every PyTorch configuration (median steps/s of each round):"]
    for network, n, configuration in sorted({(r["network"], r["n"], r["configuration"]) for r in torch_runs}):
        rates = [r["steps_per_s"] for r in torch_runs
                 if (r["network"], r["n"], r["configuration"]) == (network, n, configuration)]
        lines.append(f"- {network}, n = {n}, {configuration}: {', '.join(f'{x:.1f}' for x in rates)}")
    for (network, n), times in sorted(acting.items()):
        lines.append(f"- acting forward pass, {network}, one set of {n} items: {min(times):.1f} us per decision")
    if ("shipped", 20) not in comparisons:
        sys.exit("ddqn_report.py: no n = 20 result for the shipped network on both sides")
    cpp, torch_rate, ratio = comparisons[("shipped", 20)]
    lines += ["", f"ddqn training: {cpp:.1f} steps/s, PyTorch: {torch_rate:.1f} steps/s, ratio {ratio:.1f}"]
    text = "\n".join(lines) + "\n"
    (results / "ddqn.md").write_text(text)
    print(text, end="")


if __name__ == "__main__":
    main()
