#!/usr/bin/python3
"""scripts/bench --python: the per-step cost of uavsim.Env(engine="model").step over a bare pybind11 method
call, side by side: each call timed alone (time.perf_counter_ns around it, the same for both, so that the
timer's own cost cancels in the difference), medians over every call of ROUNDS rounds.

    bench/python_env_bench.py BUILD/python [--steps=N] [--rounds=R] [--scenario=FILE]

Its last line: "Env.step: A us, bare pybind11 call: B us, overhead: A - B us (medians)".
"""

import argparse
import os
import statistics
import sys
import time


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("python_dir")
    parser.add_argument("--steps", type=int, default=60000)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--scenario", default=None)
    args = parser.parse_args()
    sys.path.insert(0, args.python_dir)
    import uavsim
    from uavsim import _uavsim

    env = uavsim.Env(args.scenario)
    n = env.node_count
    order = list(range(n))  # any tour: each episode steps every node once
    bare = _uavsim._Bare()
    clock = time.perf_counter_ns
    env_ns, bare_ns, reset_ns = [], [], []
    for _ in range(args.rounds):
        done = 0
        while done < args.steps:
            t0 = clock()
            env.reset()
            reset_ns.append(clock() - t0)
            for node in order:
                t0 = clock()
                env.step(node)
                env_ns.append(clock() - t0)
            done += n
        for k in range(args.steps):
            t0 = clock()
            bare.noop(k)
            bare_ns.append(clock() - t0)
    step_us = statistics.median(env_ns) / 1000
    bare_us = statistics.median(bare_ns) / 1000
    print(f"scenario: {args.scenario or 'the embedded paper scenario 1'}, {n} nodes; {len(env_ns)} steps and "
          f"{len(bare_ns)} bare calls over {args.rounds} rounds; reset: {statistics.median(reset_ns) / 1000:.2f} us")
    print(f"Env.step: {step_us:.2f} us, bare pybind11 call: {bare_us:.2f} us, overhead: {step_us - bare_us:.2f} us (medians)")


if __name__ == "__main__":
    main()
