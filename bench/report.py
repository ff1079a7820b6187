#!/usr/bin/python3
"""Prints the table of scripts/bench from the results it gathered (Google Benchmark JSON, the Python
baseline's and the fresh uavsim runs' JSON lines) over its rounds. Per measurement: the best (minimum)
and the median time per decision over the rounds; on a shared machine the minimum is the least disturbed.

Usage: report.py RESULTS_DIR  (writes RESULTS_DIR/summary.md and prints it)
"""
import json
import pathlib
import statistics
import sys


def google_benchmark(paths):
    """name -> list of the runs of every round (aggregates dropped)."""
    runs = {}
    for b in (b for path in paths for b in json.loads(path.read_text())["benchmarks"]):
        if b.get("run_type") != "aggregate" and "error_occurred" not in b:
            runs.setdefault(b["run_name"], []).append(b)
        if b.get("error_occurred"):
            sys.exit(f"report.py: {b['run_name']}: {b.get('error_message')}")
    return runs


def per_decision_ns(runs, name):
    """Best and median CPU ns per decision from the time_per_decision counter (seconds)."""
    values = sorted(r["time_per_decision"] * 1e9 for r in runs[name])
    return values[0], statistics.median(values)


def json_lines(path):
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def main():
    results = pathlib.Path(sys.argv[1])
    model = google_benchmark(sorted(results.glob("bench_model-*.json")))
    simulation = google_benchmark(sorted(results.glob("bench_simulation-*.json")))
    floor = google_benchmark(sorted(results.glob("bench_simgrid_floor-*.json")))
    python = json_lines(results / "python.jsonl")
    fresh = json_lines(results / "fresh.jsonl")
    startup = json_lines(results / "startup.jsonl")

    rows = []  # (what, best ns, median ns, note)
    for layout in ("row", "pair"):
        runs = [r for r in python if r["tables"] == layout]
        values = sorted(r["cpu_s"] / r["decisions"] * 1e9 for r in runs)
        rows.append((f"baseline: plain Python, dict tables ({layout})", values[0], statistics.median(values),
                     f"learned tour {' '.join(map(str, runs[0]['order']))}"))
    rows.append(("baseline: dense C++ loop (the floor)", *per_decision_ns(model, "BM_DenseFloor"), "same draws, same tour"))
    train = model["BM_TrainModel"]
    allocs = train[0]["allocs_per_decision"]
    rows.append(("uavsim engine=model, training loop", *per_decision_ns(model, "BM_TrainModel"),
                 f"{allocs:.4f} allocations per decision"))
    for engine in ("model", "simulation"):
        runs = [r for r in fresh if r["engine"] == engine]
        values = sorted(r["wall_s"] / r["decisions"] * 1e9 for r in runs)
        rows.append((f"uavsim engine={engine}, a whole run (summary.json wall_s)", values[0], statistics.median(values),
                     "fresh process, wall clock: first touches included"))
    rows.append(("baseline: bare SimGrid, one decision's activities", *per_decision_ns(floor, "BM_SimGridFloor"),
                 f"{floor['BM_SimGridFloor'][0]['allocs_per_decision']:.2f} allocations per decision"))
    rows.append(("uavsim engine=simulation, training", *per_decision_ns(simulation, "BM_TrainSimulation"),
                 f"{simulation['BM_TrainSimulation'][0]['allocs_per_decision']:.2f} allocations per decision"))

    def best(what):
        return next(r[1] for r in rows if r[0] == what)

    python_row = best("baseline: plain Python, dict tables (row)")
    python_pair = best("baseline: plain Python, dict tables (pair)")
    dense = best("baseline: dense C++ loop (the floor)")
    ours = best("uavsim engine=model, training loop")
    sg_floor = best("baseline: bare SimGrid, one decision's activities")
    sg_ours = best("uavsim engine=simulation, training")
    touch = min(r["time_per_page"] for r in model["BM_FirstTouch"]) * 1e6
    start_cpu = sorted(r["cpu_s"] for r in startup)
    start_wall = sorted(r["wall_s"] for r in startup)
    build = min(r["cpu_time"] for r in model["BM_BuildPolicy"])

    out = ["| what (paper scenario 1, double-q, 6 nodes) | best ns/decision | median | decisions/s (best) | note |",
           "|---|---:|---:|---:|---|"]
    for what, b, m, note in rows:
        out.append(f"| {what} | {b:,.1f} | {m:,.1f} | {1e9 / b:,.3g} | {note} |")
    out += ["",
            f"- engine=model training against plain Python: {python_row / ours:.0f}x (row tables), "
            f"{python_pair / ours:.0f}x (pair tables); the dense floor is {python_row / dense:.0f}x and "
            f"{python_pair / dense:.0f}x.",
            f"- engine=model training against the dense floor: {ours / dense:.2f} times its time per decision.",
            f"- engine=simulation training against bare SimGrid: {sg_ours / sg_floor:.2f} times its time per decision.",
            f"- building the double-q policy: {build:.1f} us; first touch of a fresh 4 KiB page: {touch:.1f} us.",
            f"- starting a uavsim process (uavsim --version): {start_cpu[0]:.3f} s of CPU at best "
            f"(median {statistics.median(start_cpu):.3f}), {start_wall[0]:.3f} s wall.",
            "",
            "CPU time (Google Benchmark's, and the Python baseline's process time) unless said otherwise; "
            "best of the rounds (each round runs every measurement once)."]
    text = "\n".join(out) + "\n"
    (results / "summary.md").write_text(text)
    print(text, end="")


if __name__ == "__main__":
    main()
