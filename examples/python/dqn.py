#!/usr/bin/python3
"""A small Double DQN in PyTorch, trained on uavsim.Env (the engine-free model) on the paper's scenario 1,
then flown as a Python policy in the SimGrid simulation by uavsim.run(), against greedy.

    python3 examples/python/dqn.py [--episodes=1500] [--seed=1] [--scenario=FILE]

The network sees, per node, its position relative to the UAV, its priority and whether it waits (the
environment's observation), and scores every node; the waiting node of highest score is served. It learns
the undiscounted revenue (gamma = 1: episodes are n steps), so it is measured on what it maximises, eq. 5's
total over the tour. Prints the learning curve every tenth of training and what it found. The suite runs
it reduced (--episodes=300).
"""

import argparse
import os
import sys

import numpy as np
import torch

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.environ.get("UAVSIM_PYTHON_DIR", os.path.join(ROOT, "build", "python")))
import uavsim  # noqa: E402

SCALE = 1000.0  # rewards are thousands: learned in units of 1000


def features(obs, side_m):
    """The network's input: per node (dx, dy) from the UAV over the field's side, priority / 4, waiting."""
    nodes = obs["nodes"]
    rel = (nodes[:, :2] - obs["uav"]) / side_m
    return np.concatenate([rel, nodes[:, 2:3] / 4.0, nodes[:, 3:4]], axis=1).reshape(-1).astype(np.float32)


def network(n):
    return torch.nn.Sequential(torch.nn.Linear(4 * n, 64), torch.nn.ReLU(), torch.nn.Linear(64, 64),
                               torch.nn.ReLU(), torch.nn.Linear(64, n))


def masked_argmax(q, mask):
    return int(torch.where(mask, q, torch.tensor(-np.inf)).argmax())


class DqnPolicy:
    """the trained network's waiting node of highest value"""

    def __init__(self, net, side_m):
        self.net, self.side_m = net, side_m

    def choose(self, state):
        # The simulation hands the policy a State; the environment's observation of it is the same function's.
        obs, info = uavsim.observe(self.problem, state)
        with torch.no_grad():
            q = self.net(torch.from_numpy(features(obs, self.side_m)))
        return masked_argmax(q, torch.from_numpy(info["action_mask"]))


def train(env, episodes, seed):
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    n = env.node_count
    obs, _ = env.reset()
    side_m = max(1.0, float(np.abs(obs["nodes"][:, :2]).max()))
    q, target = network(n), network(n)
    target.load_state_dict(q.state_dict())
    optimiser = torch.optim.Adam(q.parameters(), lr=1e-3)
    capacity, batch = 20000, 64
    s_buf = np.zeros((capacity, 4 * n), np.float32)
    s2_buf = np.zeros((capacity, 4 * n), np.float32)
    a_buf = np.zeros(capacity, np.int64)
    r_buf = np.zeros(capacity, np.float32)
    d_buf = np.zeros(capacity, np.float32)
    m2_buf = np.zeros((capacity, n), bool)
    size = steps = 0
    curve = []
    for episode in range(1, episodes + 1):
        epsilon = max(0.05, 1.0 - episode / (0.6 * episodes))
        obs, info = env.reset()
        x, total = features(obs, side_m), 0.0
        terminated = False
        while not terminated:
            mask = info["action_mask"]
            if rng.random() < epsilon:
                action = int(rng.choice(np.flatnonzero(mask)))
            else:
                with torch.no_grad():
                    action = masked_argmax(q(torch.from_numpy(x)), torch.from_numpy(mask))
            obs, reward, terminated, _, info = env.step(action)
            x2 = features(obs, side_m)
            i = size % capacity
            s_buf[i], a_buf[i], r_buf[i], s2_buf[i], d_buf[i], m2_buf[i] = x, action, reward / SCALE, x2, terminated, info["action_mask"]
            size, steps, total, x = size + 1, steps + 1, total + reward, x2
            if size >= batch:
                idx = rng.integers(0, min(size, capacity), batch)
                s, a, r = torch.from_numpy(s_buf[idx]), torch.from_numpy(a_buf[idx]), torch.from_numpy(r_buf[idx])
                s2, d, m2 = torch.from_numpy(s2_buf[idx]), torch.from_numpy(d_buf[idx]), torch.from_numpy(m2_buf[idx])
                with torch.no_grad():
                    # Double DQN: the online network picks the next node, the target network values it.
                    best = torch.where(m2, q(s2), torch.tensor(-np.inf)).argmax(1, keepdim=True)
                    next_value = target(s2).gather(1, best).squeeze(1) * (1 - d)
                    y = r + next_value  # gamma = 1
                loss = torch.nn.functional.smooth_l1_loss(q(s).gather(1, a.unsqueeze(1)).squeeze(1), y)
                optimiser.zero_grad()
                loss.backward()
                optimiser.step()
            if steps % 200 == 0:
                target.load_state_dict(q.state_dict())
        curve.append(total)
        if episode % max(1, episodes // 10) == 0:
            recent = curve[-max(1, episodes // 10):]
            print(f"episode {episode:6d}  epsilon {epsilon:.2f}  mean revenue of the last {len(recent)}: "
                  f"{np.mean(recent):10.1f}")
    return q, side_m


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenario", default=os.path.join(ROOT, "scenarios", "paper-scenario1.ini"))
    parser.add_argument("--episodes", type=int, default=1500)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    torch.set_num_threads(1)  # a small network: one thread is fastest, and results do not depend on the machine

    env = uavsim.Env(args.scenario)
    net, side_m = train(env, args.episodes, args.seed)
    policy = DqnPolicy(net, side_m)
    policy.problem = env.problem

    # The greedy tour of the trained network in the model...
    obs, info = env.reset()
    model_revenue, terminated = 0.0, False
    while not terminated:
        obs, reward, terminated, _, info = env.step(policy.choose(env.state))
        model_revenue += reward

    # ... and in the simulation, as a policy of uavsim.run(), with greedy beside it.
    class InSimulation(DqnPolicy):
        """the trained DQN"""

        def __init__(self, context):
            super().__init__(net, side_m)
            self.problem = context.problem

    result = uavsim.run(args.scenario, {"training.episodes": 0}, policies={"dqn": InSimulation, "greedy": None})
    dqn, greedy = (r["evaluation"] for r in result["runs"])
    print(result.table, end="")
    verdict = "beats" if dqn["revenue"] > greedy["revenue"] else "does not beat"
    print(f"found: the DQN ({args.episodes} episodes) {verdict} greedy in the simulation: revenue "
          f"{dqn['revenue']:.1f} against {greedy['revenue']:.1f}, energy {dqn['energy_j'] / 1000:.2f} against "
          f"{greedy['energy_j'] / 1000:.2f} kJ, order {' '.join(map(str, dqn['order']))} "
          f"(in the model: {model_revenue:.1f})")


if __name__ == "__main__":
    main()
