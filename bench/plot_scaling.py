#!/usr/bin/python3
"""Writes the scaling curves of docs/performance.md from bench_scaling's JSON lines (scripts/bench
--scaling): the data (CSV), the tables (markdown) and the plot (PNG and SVG). Of the runs of a point, the
fastest is kept (the least disturbed on a shared machine); its memory is its own process's.

Usage: plot_scaling.py SCALING.jsonl OUT_DIR
"""
import csv
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def fastest(runs, key, time):
    best = {}
    for r in runs:
        k = key(r)
        if k not in best or r[time] < best[k][time]:
            best[k] = r
    return [best[k] for k in sorted(best)]


def main():
    runs = [json.loads(line) for line in open(sys.argv[1]) if line.strip()]
    out = pathlib.Path(sys.argv[2])
    out.mkdir(parents=True, exist_ok=True)

    dq = fastest([r for r in runs if r["policy"] == "double-q"], lambda r: (r["table"], r["nodes"]), "run_cpu_s")
    opt = fastest([r for r in runs if r["policy"] == "optimal"], lambda r: r["nodes"], "build_cpu_s")

    dq_rows = []
    for r in dq:
        dq_rows.append({
            "nodes": r["nodes"], "table": r["table"], "episodes": r["episodes"], "decisions": r["decisions"],
            "run_cpu_s": r["run_cpu_s"], "ns_per_decision": r["run_cpu_s"] / r["decisions"] * 1e9,
            "state_keys": (r["nodes"] + 1) * 5 ** r["nodes"], "stored_states": r["stored_states"],
            "table_bytes": r["table_bytes"],
            "bytes_per_stored_state": r["table_bytes"] / r["stored_states"],
            "peak_rss_kib": r["peak_rss_kib"], "rss_growth_kib": r["rss_after_kib"] - r["rss_before_kib"],
            "gap_percent": 100.0 * (r["optimum"] - r["discounted_return"]) / abs(r["optimum"]),
        })
    opt_rows = [{"nodes": r["nodes"], "build_cpu_s": r["build_cpu_s"], "table_bytes": r["table_bytes"],
                 "peak_rss_kib": r["peak_rss_kib"], "rss_growth_kib": r["peak_rss_kib"] - r["rss_before_kib"]}
                for r in opt]
    for name, rows in (("scaling-double-q.csv", dq_rows), ("scaling-optimal.csv", opt_rows)):
        with open(out / name, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)

    md = ["| nodes | table | (n+1) 5^n keys | stored states | ns/decision (CPU) | training run, CPU ms | "
          "table bytes | bytes per stored state | peak RSS MiB | gap to optimum |",
          "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in dq_rows:
        md.append(f"| {r['nodes']} | {r['table']} | {r['state_keys']:.3g} | {r['stored_states']:,} | "
                  f"{r['ns_per_decision']:.0f} | {1e3 * r['run_cpu_s']:.1f} | {r['table_bytes']:,} | "
                  f"{r['bytes_per_stored_state']:,.0f} | {r['peak_rss_kib'] / 1024:.1f} | {r['gap_percent']:.2f}% |")
    md += ["", "| nodes | optimal: table build, CPU s | table bytes | peak RSS MiB |", "|---:|---:|---:|---:|"]
    for r in opt_rows:
        md.append(f"| {r['nodes']} | {r['build_cpu_s']:.4f} | {r['table_bytes']:,} | {r['peak_rss_kib'] / 1024:.1f} |")
    (out / "scaling.md").write_text("\n".join(md) + "\n")

    plt.rcParams["svg.hashsalt"] = "uavsim"
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    for table, style in (("hashed", "o-"), ("dense", "s--")):
        rows = [r for r in dq_rows if r["table"] == table]
        if not rows:
            continue
        n = [r["nodes"] for r in rows]
        axes[0][0].plot(n, [r["ns_per_decision"] for r in rows], style, label=f"double-q, {table} table")
        axes[0][1].plot(n, [r["peak_rss_kib"] / 1024 for r in rows], style, label=f"peak RSS, {table} table")
        if table == "hashed":
            axes[0][1].plot(n, [r["table_bytes"] / 2 ** 20 for r in rows], "^:", label="Q-table bytes (hashed)")
    axes[0][0].set(title="double-q, 8000 episodes: CPU time per decision", xlabel="nodes", ylabel="ns per decision")
    axes[0][1].set(title="double-q: memory", xlabel="nodes", ylabel="MiB")
    n = [r["nodes"] for r in opt_rows]
    axes[1][0].semilogy(n, [r["build_cpu_s"] for r in opt_rows], "o-", label="optimal: table build")
    axes[1][0].set(title="optimal: CPU time to build (n + 1) 2^n values", xlabel="nodes", ylabel="s")
    axes[1][1].semilogy(n, [r["peak_rss_kib"] / 1024 for r in opt_rows], "o-", label="peak RSS")
    axes[1][1].semilogy(n, [r["table_bytes"] / 2 ** 20 for r in opt_rows], "^:", label="table bytes")
    axes[1][1].set(title="optimal: memory", xlabel="nodes", ylabel="MiB")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(out / "scaling.png", dpi=110)
    fig.savefig(out / "scaling.svg", metadata={"Date": None})
    print((out / "scaling.md").read_text(), end="")


if __name__ == "__main__":
    main()
