"""Env and VectorEnv: the decision problem as a Gymnasium-style environment.

engine="model" steps the engine-free ModelWorld in this process (the native ModelEnv: the episode loop's
own step, no SimGrid). engine="simulation" steps the SimGrid simulation in a child process: the simulation
runs the scenario with one policy, the environment's, whose choose() sends the state to this process and
waits for the action, so every step is the simulation's (uploads through SimGrid's network, faults,
batteries), its revenue computed from what the simulation measured, as for any policy.
"""

import multiprocessing
import os
import signal

import numpy as np

from . import _uavsim
from ._process import describe_status, error_payload, fork, raise_payload

ENGINES = ("model", "simulation")
# The simulation's episodes are its training episodes, whose record it reserves up front: a bound keeps that
# (virtual) reservation small.
DEFAULT_MAX_EPISODES = 1_000_000
_OWN_KEYS = ("policy", "training.episodes", "training.engine")


def _command_line(scenario, overrides):
    from . import command_line
    return command_line(scenario, overrides)


class Env:
    """One layout as an environment.

    Env(scenario=None, overrides=None, engine="model", max_episodes=1_000_000)

    scenario, overrides  as for run(): a scenario file (None: the paper's scenario 1) and dotted keys
    engine               "model": the engine-free model world (fast); "simulation": the SimGrid simulation
    max_episodes         engine="simulation": the episodes it can run (reset() raises after them)

    Observations are dicts of numpy arrays: obs["nodes"] (n x 4: x_m, y_m, priority (0 once served),
    waiting (1 or 0)) and obs["uav"] (x_m, y_m). Actions are node indices, 0-based; info["action_mask"]
    marks the waiting nodes, info["time_s"] is the time since the episode's start, and after a step
    info["served"] says whether the node's upload completed. The reward is eq. 5's R of the step;
    `terminated` is true when no node waits; `truncated` is always false.
    """

    metadata = {"render_modes": []}
    render_mode = None

    def __init__(self, scenario=None, overrides=None, engine="model", *, max_episodes=DEFAULT_MAX_EPISODES):
        if engine not in ENGINES:
            raise ValueError(f"engine = '{engine}': must be model or simulation")
        self.engine = engine
        args = _command_line(scenario, overrides)
        if engine == "model":
            self._native = _uavsim.ModelEnv(args)
            self.problem = self._native.problem
            self.node_count = self.problem.node_count
            self.step = self._native.step  # the bound native method itself: no Python frame per step
        else:
            self._native = _SimulationCore(args, overrides, max_episodes)
            self.problem = None  # in the simulation's process
            self.node_count = self._native.node_count
        self.num_actions = self.node_count

    def reset(self, *, seed=None, options=None):
        """Starts an episode: (obs, info). Both engines are deterministic: `seed` and `options` change
        nothing (Gymnasium's signature). In the simulation, an episode left unfinished is first completed
        in the simulation (lowest waiting node first), unseen."""
        return self._native.reset()

    def step(self, action):
        """Serves node `action`: (obs, reward, terminated, truncated, info). ValueError if the node is
        not waiting or the episode is over."""
        return self._native.step(action)

    @property
    def state(self):
        """engine="model": the current State (a copy)."""
        if self.engine != "model":
            raise AttributeError("Env.state: the simulation's state is in its process (see the observation)")
        return self._native.state

    def close(self):
        """Ends the simulation's process (engine="simulation"); nothing to do for the model."""
        if self.engine == "simulation":
            self._native.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


class VectorEnv:
    """Several layouts stepped in one call.

    VectorEnv(scenarios, overrides=None, engine="model")

    scenarios  a list, one entry per environment (a scenario file or None), or a number n: n environments
               of the default scenario (then give each its layout through overrides)
    overrides  one dict for all, or a list of dicts, one per environment

    Observations stack the environments' along a first axis: obs["nodes"] (m x N x 4, N the largest node
    count; a smaller layout's extra rows are zero and masked), obs["uav"] (m x 2); rewards, terminated,
    truncated and info["served"], info["time_s"] are arrays of m; info["action_mask"] is m x N. An
    environment whose episode ends is reset in the same step: its row then shows its next episode's first
    observation (its terminated entry says the episode ended).
    """

    def __init__(self, scenarios, overrides=None, engine="model"):
        if engine not in ENGINES:
            raise ValueError(f"engine = '{engine}': must be model or simulation")
        if isinstance(scenarios, int):
            scenarios = [None] * scenarios
        scenarios = list(scenarios)
        if not scenarios:
            raise ValueError("VectorEnv needs at least one environment")
        if overrides is None or isinstance(overrides, dict):
            overrides = [overrides] * len(scenarios)
        overrides = list(overrides)
        if len(overrides) != len(scenarios):
            raise ValueError(f"VectorEnv: {len(overrides)} overrides for {len(scenarios)} environments")
        self.engine = engine
        self.num_envs = len(scenarios)
        args = [_command_line(s, o) for s, o in zip(scenarios, overrides)]
        if engine == "model":
            self._native = _uavsim.VectorModelEnv(args)
            self.step = self._native.step
            self.rows = self._native.rows
            self.problems = [self._native.problem(i) for i in range(self.num_envs)]
        else:
            self._envs = [_SimulationCore(a, o, DEFAULT_MAX_EPISODES) for a, o in zip(args, overrides)]
            self.rows = max(e.node_count for e in self._envs)
            self.problems = [None] * self.num_envs

    def reset(self, *, seed=None, options=None):
        """Starts an episode in every environment: (obs, info)."""
        if self.engine == "model":
            return self._native.reset()
        for e in self._envs:
            e.send_reset()
        return self._stack([e.receive_reset() for e in self._envs])

    def step(self, actions):
        """One action per environment: (obs, rewards, terminated, truncated, info)."""
        actions = np.asarray(actions)
        if actions.shape != (self.num_envs,):
            raise ValueError(f"step(): {self.num_envs} actions expected, one per environment")
        for e, a in zip(self._envs, actions):
            e.send_action(int(a))
        results = []
        for i, e in enumerate(self._envs):
            try:
                results.append(e.receive_step())
            except ValueError as error:
                raise ValueError(f"environment {i}: {error}") from None
        rewards = np.array([r[1] for r in results])
        terminated = np.array([r[2] for r in results])
        # Same-step autoreset, as the model engine does: a finished environment shows its next episode.
        shown = []
        for e, r, done in zip(self._envs, results, terminated):
            if done:
                e.send_reset()
        for e, r, done in zip(self._envs, results, terminated):
            if done:
                obs, info = e.receive_reset()
                info["served"] = r[4]["served"]
                shown.append((obs, info))
            else:
                shown.append((r[0], r[4]))
        obs, info = self._stack(shown)
        info["served"] = np.array([s[1]["served"] for s in shown])
        return obs, rewards, terminated, np.zeros(self.num_envs, dtype=bool), info

    def _stack(self, observations):
        m, rows = self.num_envs, self.rows
        nodes = np.zeros((m, rows, 4))
        mask = np.zeros((m, rows), dtype=bool)
        for i, (obs, info) in enumerate(observations):
            n = obs["nodes"].shape[0]
            nodes[i, :n] = obs["nodes"]
            mask[i, :n] = info["action_mask"]
        return ({"nodes": nodes, "uav": np.stack([o["uav"] for o, _ in observations])},
                {"action_mask": mask, "time_s": np.array([i["time_s"] for _, i in observations])})

    def close(self):
        if self.engine == "simulation":
            for e in self._envs:
                e.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


# ---- the simulation engine ---------------------------------------------------------------------------

class _Closed(Exception):
    """Raised in the simulation's choose() when the environment closes: it ends the run."""


class _EnvPolicy:
    """The environment's policy, in the simulation's process: each decision goes to the parent and its
    action comes back; every step's outcome goes back as (obs, reward, terminated, info)."""

    learns = True  # so that the simulation runs its training episodes: the environment's episodes

    def __init__(self, context, connection):
        self.problem, self.connection = context.problem, connection
        self.steps = 0
        self.skipping = False  # finishing an episode that reset() abandoned, unseen
        self.pending_reset = False  # a reset() to answer with the next episode's first state
        connection.send(("ready", self.problem.node_count))

    def begin_episode(self, context):
        self.steps = 0

    def choose(self, state):
        if self.skipping:
            return state.waiting()[0]
        if self.pending_reset:
            self.pending_reset = False
            self.connection.send(("obs",) + tuple(_uavsim.observe(self.problem, state)))
        while True:
            message = self.connection.recv()
            if message[0] == "act":
                node = message[1]
                if not state.is_waiting(node):
                    self.connection.send(("invalid", f"action {node} is not a waiting node (nodes are 0-based; "
                                                     "info['action_mask'] marks the waiting ones)"))
                    continue
                self.steps += 1
                return node
            if message[0] == "reset":
                if self.steps == 0:
                    self.connection.send(("obs",) + tuple(_uavsim.observe(self.problem, state)))
                    continue
                self.skipping, self.pending_reset = True, True
                return state.waiting()[0]
            raise _Closed()

    def observe(self, transition):
        if self.skipping:
            return
        obs, info = _uavsim.observe(self.problem, transition.next_state)
        info["served"] = transition.served
        self.connection.send(("step", obs, transition.revenue, transition.next_state.terminal, info))

    def end_episode(self):
        self.skipping = False


class _SimulationCore:
    """One simulation in a child process, stepped through a pipe."""

    def __init__(self, args, overrides, max_episodes):
        for key in _OWN_KEYS:
            if overrides and key in overrides:
                raise ValueError(f"Env(engine='simulation'): {key} is the environment's own")
        if not isinstance(max_episodes, int) or max_episodes < 1:
            raise ValueError(f"max_episodes = {max_episodes!r}: must be a positive integer")
        _uavsim.check_env_scenario(args)  # here, before the child: a fleet would make one policy per UAV
        args = args + ["--policy=python-env", f"--training.episodes={max_episodes}", "--training.engine=simulation"]
        here, there = multiprocessing.Pipe()

        def child():
            here.close()
            spec = ("python-env", "the Python environment's actions", [], lambda c: _EnvPolicy(c, there))
            try:
                _uavsim.run_simulation(args, [spec])
                there.send(("exhausted",))
            except _Closed:
                pass
            except BaseException as error:
                there.send(error_payload(error))
                raise

        self.pid = fork(child)
        there.close()
        self.connection = here
        self.closed = False
        self.done = True
        self.node_count = self._receive("ready")[1]

    def _receive(self, expected):
        try:
            message = self.connection.recv()
        except EOFError:
            _, status = os.waitpid(self.pid, 0)
            self.closed = True
            raise RuntimeError(f"the simulation's process ended {describe_status(status)}") from None
        except BaseException:
            self._kill()
            raise
        if message[0] == "error":
            self._reap()
            raise_payload(message)
        if message[0] == "exhausted":
            self._reap()
            raise RuntimeError("the simulation has run its max_episodes episodes (Env(max_episodes=...))")
        if message[0] == "invalid":
            raise ValueError(message[1])
        assert message[0] == expected, message
        return message

    def send_reset(self):
        self._check_open()
        self.connection.send(("reset",))

    def receive_reset(self):
        _, obs, info = self._receive("obs")
        self.done = False
        return obs, info

    def reset(self):
        self.send_reset()
        return self.receive_reset()

    def send_action(self, action):
        self._check_open()
        if self.done:
            raise ValueError("the episode is over: call reset() before step()")
        self.connection.send(("act", action))

    def receive_step(self):
        _, obs, reward, terminated, info = self._receive("step")
        self.done = terminated
        return obs, reward, terminated, False, info

    def step(self, action):
        self.send_action(int(action))
        return self.receive_step()

    def _check_open(self):
        if self.closed:
            raise RuntimeError("the environment is closed")

    def _reap(self):
        if not self.closed:
            self.closed = True
            os.waitpid(self.pid, 0)

    def _kill(self):
        if not self.closed:
            self.closed = True
            os.kill(self.pid, signal.SIGKILL)
            os.waitpid(self.pid, 0)

    def close(self):
        if self.closed:
            return
        try:
            self.connection.send(("close",))
        except OSError:
            pass
        self._reap()
        self.connection.close()

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass
