#!/usr/bin/python3
"""scripts/bench --python: the per-step cost of uavsim.Env(engine="model").step over a bare pybind11 method
call, and of uavsim.VectorEnv(M, engine="model").step per environment step, side by side: each call timed
alone (time.perf_counter_ns around it, the same for all, so that the timer's own cost cancels in the
difference), medians over every call of ROUNDS rounds.

    bench/python_env_bench.py BUILD/python [--steps=N] [--rounds=R] [--scenario=FILE] [--envs=M]

Its last two lines: "Env.step: A us, bare pybind11 call: B us, overhead: A - B us (medians)" and
"VectorEnv(M).step: V us, per environment step: V / M us, overhead per environment step: (V - B) / M us".
"""

import argparse
import os
import statistics
import sys
import time

import numpy as np


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("python_dir")
    parser.add_argument("--steps", type=int, default=60000)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--scenario", default=None)
    parser.add_argument("--envs", type=int, default=64)
    args = parser.parse_args()
    sys.path.insert(0, args.python_dir)
    import uavsim
    from uavsim import _uavsim

    env = uavsim.Env(args.scenario)
    n = env.node_count
    order = list(range(n))  # any tour: each episode steps every node once
    bare = _uavsim._Bare()
    clock = time.perf_counter_ns
    vec = uavsim.VectorEnv([args.scenario] * args.envs)
    # The same tour in every environment (strict: an int64 array per step); each resets itself after it.
    vec_actions = [np.full(args.envs, node, dtype=np.int64) for node in order]
    env_ns, bare_ns, reset_ns, vec_ns = [], [], [], []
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
        vec.reset()
        for k in range(max(args.steps // args.envs, n)):
            actions = vec_actions[k % n]
            t0 = clock()
            vec.step(actions)
            vec_ns.append(clock() - t0)
    step_us = statistics.median(env_ns) / 1000
    bare_us = statistics.median(bare_ns) / 1000
    print(f"scenario: {args.scenario or 'the embedded paper scenario 1'}, {n} nodes; {len(env_ns)} steps and "
          f"{len(bare_ns)} bare calls over {args.rounds} rounds; reset: {statistics.median(reset_ns) / 1000:.2f} us")
    vec_us = statistics.median(vec_ns) / 1000
    print(f"Env.step: {step_us:.2f} us, bare pybind11 call: {bare_us:.2f} us, overhead: {step_us - bare_us:.2f} us (medians)")
    print(f"VectorEnv({args.envs}).step: {vec_us:.2f} us, per environment step: {vec_us / args.envs:.3f} us, overhead "
          f"per environment step: {(vec_us - bare_us) / args.envs:.3f} us (medians, {len(vec_ns)} vector steps; mean "
          f"per environment step, the steps that end episodes included: {statistics.mean(vec_ns) / 1000 / args.envs:.3f} us)")


if __name__ == "__main__":
    main()
