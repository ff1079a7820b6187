#!/usr/bin/python3
"""A policy written in Python, run inside the SimGrid simulation by uavsim.run(): the UAV's actor calls it
at every decision. It serves the most urgent node first: the highest priority, nearest among equals, and
"urgent" only up to a distance (an option of the policy: [urgent_first] reach_m, --urgent_first.reach_m).

    python3 examples/python/python_policy.py [--scenario=scenarios/paper-scenario2.ini] [--reach-m=150]

Prints the comparison table of greedy, the Python policy and the exact optimum, and what it found: the mean
delay of the priority-4 and priority-3 nodes and the energy of each.
"""

import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.environ.get("UAVSIM_PYTHON_DIR", os.path.join(ROOT, "build", "python")))
import uavsim  # noqa: E402


class UrgentFirst(uavsim.Policy):
    """highest priority first within reach_m, nearest among equals; beyond reach, nearest"""

    options = {"reach_m": ("150", "how far a node's priority still counts, metres")}

    def __init__(self, context):
        super().__init__(context)
        self.problem = context.problem
        self.reach_m = float(context.options["reach_m"])
        self.decisions = 0

    def choose(self, state):
        self.decisions += 1
        here = state.location

        def score(node):
            d = self.problem.distance_m(here, node)
            urgency = state.priority[node] if d <= self.reach_m else 0
            return (-urgency, d, node)

        return min(state.waiting(), key=score)

    def info(self):
        return {"decisions": self.decisions}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenario", default=os.path.join(ROOT, "scenarios", "paper-scenario2.ini"))
    parser.add_argument("--reach-m", type=float, default=150.0)
    args = parser.parse_args()
    result = uavsim.run(args.scenario, {"urgent_first.reach_m": args.reach_m},
                        policies={"greedy": None, "urgent-first": UrgentFirst, "optimal": None})
    print(result.table, end="")
    delays = {r["policy"]: r["evaluation"]["mean_delay_s_by_priority"] for r in result["runs"]}
    energy = {r["policy"]: r["evaluation"]["energy_j"] / 1000 for r in result["runs"]}
    mine = next(r for r in result["runs"] if r["policy"] == "urgent-first")

    def urgent(policy):
        d = delays[policy]
        return ", ".join(f"p{p} {d[str(p)]:.1f} s" for p in (4, 3) if d.get(str(p)) is not None)

    print(f"found: mean delays urgent-first {urgent('urgent-first')}, greedy {urgent('greedy')}, "
          f"optimal {urgent('optimal')}; energy {energy['urgent-first']:.2f} kJ against greedy's "
          f"{energy['greedy']:.2f} and the optimum's {energy['optimal']:.2f}; the policy made "
          f"{mine['policy_info']['decisions']} decisions in the simulation")


if __name__ == "__main__":
    main()
