#!/usr/bin/python3
"""Baseline: the paper's Double Q-learning as a plain Python program with dict-based tables.

The same problem as uavsim (a scenario file: nodes, UAV start and speed, P(V) of Table I, the revenue's
weights, the schedule), the same algorithm as uavsim's double-q default (van Hasselt 2010: a fair coin
picks the table to update, epsilon-greedy on Q_A + Q_B, ties to the lowest index), the same schedule
(epsilon 1 until epsilon_hold, linear to 0 at epsilon_zero). Its own random stream (Python's), so its
episodes differ from uavsim's; it prints the tour it learned so that one can see it learned the same.

Two layouts of the tables, both plain dicts: --tables=row (the default: state -> list of the n action
values) and --tables=pair (the textbook form: (state, action) -> value, absent pairs 0).

Usage: double_q_dict.py SCENARIO.ini [--episodes N] [--repeat R] [--tables row|pair]
Prints one JSON object: decisions, the best wall and CPU seconds over R runs, decisions per second.
This is a yardstick for bench/, not part of uavsim.
"""
import argparse
import json
import math
import random
import time


def read_scenario(path):
    """The keys this baseline needs, from uavsim's INI grammar ('#' comments, [section], key = value)."""
    section, values, nodes = "", {}, []
    for raw in open(path):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        if line.startswith("["):
            section = line[1:-1] + "."
            continue
        key, value = (part.strip() for part in line.split("=", 1))
        if section + key == "nodes.node":
            x, y, priority = value.split()
            nodes.append((float(x), float(y), int(priority)))
        else:
            values[section + key] = value
    return values, nodes


def propulsion_power_w(v):
    """P(V), Zeng et al. 2019 eq. 12 with the paper's Table I."""
    p0, pi, u, v0, d0, rho, s, a = 29.4, 206.5, 96.0, 7.5, 0.9, 1.225, 0.1, 0.181
    return (p0 * (1 + 3 * v * v / (u * u)) + pi * math.sqrt(math.sqrt(1 + v ** 4 / (4 * v0 ** 4)) - v * v / (2 * v0 * v0))
            + 0.5 * d0 * rho * s * a * v ** 3)


def train(values, nodes, episodes, rng, tables="row"):
    n = len(nodes)
    start = tuple(float(c) for c in values.get("uav.start_m", "0 0").split())
    speed = float(values.get("uav.speed_mps", 5))
    w1, w2, w3 = (float(values.get("revenue." + w, d)) for w, d in (("w1", 30), ("w2", 7.5), ("w3", 0.1)))
    alpha = float(values.get("training.alpha", 0.5))
    gamma = float(values.get("training.gamma", 0.95))
    hold = int(values.get("training.epsilon_hold", 1000))
    zero = int(values.get("training.epsilon_zero", 6400))
    power_w = propulsion_power_w(speed)
    places = [start] + [(x, y) for x, y, _ in nodes]
    # legs[from][to]: (flight seconds, energy joules)
    legs = [[(math.dist(places[f], places[t + 1]) / speed, power_w * math.dist(places[f], places[t + 1]) / speed)
             for t in range(n)] for f in range(n + 1)]
    initial = (0, tuple(p for _, _, p in nodes))
    q_a, q_b = {}, {}
    zeros = [0.0] * n

    def value(q, state, action):  # the greedy tour at the end reads either layout through this
        return q.get(state, zeros)[action] if tables == "row" else q.get((state, action), 0.0)

    decisions = 0
    for episode in range(1, episodes + 1):
        epsilon = 1.0 if episode <= hold else 0.0 if episode >= zero else (zero - episode) / (zero - hold)
        state = initial
        while True:
            location, omega = state
            waiting = [i for i in range(n) if omega[i] > 0]
            if not waiting:
                break
            if tables == "row":
                if epsilon > 0 and rng.random() < epsilon:
                    action = rng.choice(waiting)
                else:
                    a, b = q_a.get(state, zeros), q_b.get(state, zeros)
                    action = max(waiting, key=lambda i: (a[i] + b[i], -i))
            else:
                if epsilon > 0 and rng.random() < epsilon:
                    action = rng.choice(waiting)
                else:
                    action = max(waiting, key=lambda i: (q_a.get((state, i), 0.0) + q_b.get((state, i), 0.0), -i))
            flight_s, energy_j = legs[location][action]
            sp = omega[action]
            revenue = w1 * sp - w2 * (sum(omega) - sp) * flight_s - w3 * energy_j
            next_omega = list(omega)
            next_omega[action] = 0
            next_state = (action + 1, tuple(next_omega))
            updated, other = (q_a, q_b) if rng.random() < 0.5 else (q_b, q_a)
            target = revenue
            next_waiting = [i for i in range(n) if next_omega[i] > 0]
            if tables == "row":
                if next_waiting:
                    row = updated.get(next_state, zeros)
                    best = max(next_waiting, key=lambda i: (row[i], -i))
                    target += gamma * other.get(next_state, zeros)[best]
                row = updated.setdefault(state, [0.0] * n)
                row[action] += alpha * (target - row[action])
            else:
                if next_waiting:
                    best = max(next_waiting, key=lambda i: (updated.get((next_state, i), 0.0), -i))
                    target += gamma * other.get((next_state, best), 0.0)
                old = updated.get((state, action), 0.0)
                updated[(state, action)] = old + alpha * (target - old)
            decisions += 1
            state = next_state
    # The learned tour, exploration off.
    order, state = [], initial
    while any(state[1]):
        waiting = [i for i in range(n) if state[1][i] > 0]
        action = max(waiting, key=lambda i: (value(q_a, state, i) + value(q_b, state, i), -i))
        omega = list(state[1])
        omega[action] = 0
        order.append(action + 1)
        state = (action + 1, tuple(omega))
    return decisions, order


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario")
    parser.add_argument("--episodes", type=int)
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--tables", choices=("row", "pair"), default="row")
    args = parser.parse_args()
    values, nodes = read_scenario(args.scenario)
    episodes = args.episodes or int(values.get("training.episodes", 8000))
    best_wall, best_cpu = math.inf, math.inf
    for r in range(args.repeat):
        wall, cpu = time.perf_counter(), time.process_time()
        decisions, order = train(values, nodes, episodes, random.Random(r + 1), args.tables)
        best_wall = min(best_wall, time.perf_counter() - wall)
        best_cpu = min(best_cpu, time.process_time() - cpu)
    print(json.dumps({"baseline": "python-dict-double-q", "tables": args.tables, "episodes": episodes, "decisions": decisions,
                      "wall_s": best_wall, "cpu_s": best_cpu, "decisions_per_s": decisions / best_cpu,
                      "order": order}))


if __name__ == "__main__":
    main()
