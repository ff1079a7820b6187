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

from . import _uavsim, spaces
from ._process import describe_status, error_payload, fork, raise_payload

ENGINES = ("model", "simulation")
RENDER_MODES = ("ansi", "rgb_array")
# The simulation's episodes are its training episodes, whose record it reserves up front: a bound keeps that
# (virtual) reservation small.
DEFAULT_MAX_EPISODES = 1_000_000
_OWN_KEYS = ("policy", "training.episodes", "training.engine")
# What an observation's node rows and the UAV's position are bound by: positions by the layout, the priority
# 0 (served) .. 4, the waiting flag 0 or 1.
MAX_PRIORITY = 4


def _command_line(scenario, overrides):
    from . import command_line
    return command_line(scenario, overrides)


try:
    import gymnasium as _gymnasium
    _EnvBase = _gymnasium.Env
    try:
        from gymnasium.vector import AutoresetMode as _AutoresetMode
        SAME_STEP = _AutoresetMode.SAME_STEP
    except ImportError:  # Gymnasium 0.29: no modes, and its vector environments reset on the same step
        SAME_STEP = "SameStep"
except ImportError:
    _gymnasium = None
    SAME_STEP = "SameStep"  # gymnasium.vector.AutoresetMode.SAME_STEP's value

    class _EnvBase:
        """What gymnasium.Env gives an environment, for when Gymnasium is not installed: np_random (seeded by
        reset(seed=...)), unwrapped, spec, render_mode, metadata, close() and the context manager."""

        metadata = {"render_modes": []}
        render_mode = None
        spec = None
        _np_random = None
        _np_random_seed = None

        def reset(self, *, seed=None, options=None):
            if seed is not None:
                self._np_random, self._np_random_seed = spaces.np_random(seed)

        @property
        def np_random(self):
            """A numpy Generator for the environment's own draws (uavsim's engines make none)."""
            if self._np_random is None:
                self._np_random, self._np_random_seed = spaces.np_random()
            return self._np_random

        @np_random.setter
        def np_random(self, value):
            self._np_random, self._np_random_seed = value, -1

        @property
        def np_random_seed(self):
            if self._np_random is None:
                self._np_random, self._np_random_seed = spaces.np_random()
            return self._np_random_seed

        @property
        def unwrapped(self):
            return self

        def close(self):
            pass

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.close()
            return False


def _bounds(problems, rows, padded):
    """The observation space of layouts PROBLEMS shown in ROWS node rows (PADDED: some rows are padding,
    all zero): positions within the layouts' bounding box, priorities 0..4, waiting 0 or 1."""
    xs, ys = [], []
    for p in problems:
        for location in range(p.node_count + 1):
            x, y = p.position_of(location)
            xs.append(x)
            ys.append(y)
    if padded:
        xs.append(0.0)
        ys.append(0.0)
    low = np.array([min(xs), min(ys), 0.0, 0.0])
    high = np.array([max(xs), max(ys), MAX_PRIORITY, 1.0])
    return spaces.Dict({"nodes": spaces.Box(np.tile(low, (rows, 1)), np.tile(high, (rows, 1)), dtype=np.float64),
                        "uav": spaces.Box(low[:2], high[:2], dtype=np.float64)})


def _check_render_mode(render_mode):
    if render_mode is not None and render_mode not in RENDER_MODES:
        raise ValueError(f"render_mode = {render_mode!r}: must be None, 'ansi' or 'rgb_array'")
    return render_mode


def render_text(obs, time_s, actions):
    """The 'ansi' rendering: the clock, the UAV's place, the tour so far and each node's row."""
    lines = [f"t = {time_s:.1f} s, UAV at ({obs['uav'][0]:g}, {obs['uav'][1]:g}) m, tour so far: "
             + (" ".join(str(a) for a in actions) or "-")]
    for i, (x, y, priority, waiting) in enumerate(obs["nodes"]):
        state = f"waiting, priority {int(priority)}" if waiting else "served"
        lines.append(f"  node {i}: ({x:g}, {y:g}) m, {state}")
    return "\n".join(lines) + "\n"


def render_image(obs, start, actions, time_s):
    """The 'rgb_array' rendering (matplotlib's Agg, no window): the nodes (filled: waiting, by priority),
    the tour so far from the start, the UAV; an H x W x 3 uint8 array."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    figure = Figure(figsize=(4, 4), dpi=100)
    canvas = FigureCanvasAgg(figure)
    axes = figure.add_subplot()
    nodes = obs["nodes"]
    waiting = nodes[:, 3] > 0
    axes.scatter(nodes[waiting, 0], nodes[waiting, 1], c=nodes[waiting, 2], cmap="viridis", vmin=1,
                 vmax=MAX_PRIORITY, s=60, label="waiting")
    axes.scatter(nodes[~waiting, 0], nodes[~waiting, 1], facecolors="none", edgecolors="grey", s=60, label="served")
    path = np.array([start] + [nodes[a, :2] for a in actions])
    axes.plot(path[:, 0], path[:, 1], color="tab:red", linewidth=1)
    axes.plot([obs["uav"][0]], [obs["uav"][1]], marker="^", color="tab:red", markersize=10)
    axes.set_title(f"t = {time_s:.1f} s", fontsize=9)
    axes.set_aspect("equal", adjustable="datalim")
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[:, :, :3].copy()


class Env(_EnvBase):
    """One layout as an environment (a gymnasium.Env when Gymnasium is installed).

    Env(scenario=None, overrides=None, engine="model", *, render_mode=None, max_episodes=1_000_000)

    scenario, overrides  as for run(): a scenario file (None: the paper's scenario 1) and dotted keys
    engine               "model": the engine-free model world (fast); "simulation": the SimGrid simulation
    render_mode          None, "ansi" (render() returns text) or "rgb_array" (an image, through matplotlib)
    max_episodes         engine="simulation": the episodes it can run (reset() raises after them)

    Observations are dicts of numpy arrays: obs["nodes"] (n x 4: x_m, y_m, priority (0 once served),
    waiting (1 or 0)) and obs["uav"] (x_m, y_m), within observation_space. Actions are node indices,
    0-based (action_space: Discrete(n)); only integral numbers are actions (ValueError for anything else:
    nothing is truncated). info["action_mask"] marks the waiting nodes, info["time_s"] is the time since the
    episode's start, and after a step info["served"] says whether the node's upload completed. The reward
    is eq. 5's R of the step; `terminated` is true when no node waits; `truncated` is always false.
    """

    metadata = {"render_modes": list(RENDER_MODES), "render_fps": 4}

    def __init__(self, scenario=None, overrides=None, engine="model", *, render_mode=None,
                 max_episodes=DEFAULT_MAX_EPISODES):
        if engine not in ENGINES:
            raise ValueError(f"engine = '{engine}': must be model or simulation")
        self.render_mode = _check_render_mode(render_mode)
        args = _command_line(scenario, overrides)
        if engine == "model":
            self._start_model(_uavsim.ModelEnv(args))
        else:
            self.engine = engine
            self._native = _SimulationCore(args, overrides, max_episodes)
            self.problem = None  # in the simulation's process
            self._layout = _model_problem(args)  # the same layout, read here for the spaces and render()
            self.node_count = self.num_actions = self._native.node_count
            self._spaces(self._layout)

    def _start_model(self, native):
        self.engine = "model"
        self._native = native
        self.problem = native.problem
        self.node_count = self.num_actions = self.problem.node_count
        self.step = native.step  # the bound native method itself: no Python frame per step
        self._spaces(self.problem)

    def _spaces(self, problem):
        n = self.node_count
        if problem is not None:
            self.observation_space = _bounds([problem], n, padded=False)
        else:  # a platform file: the model cannot read the layout
            inf = np.inf
            self.observation_space = spaces.Dict({
                "nodes": spaces.Box(np.tile([-inf, -inf, 0.0, 0.0], (n, 1)), np.tile([inf, inf, MAX_PRIORITY, 1.0], (n, 1)),
                                    dtype=np.float64),
                "uav": spaces.Box(-inf, inf, (2,), dtype=np.float64)})
        self.action_space = spaces.Discrete(n)

    def reset(self, *, seed=None, options=None):
        """Starts an episode: (obs, info). Both engines are deterministic: `seed` seeds np_random alone
        (Gymnasium's rule) and `options` changes nothing. In the simulation, an episode left unfinished is
        first completed in the simulation (lowest waiting node first), unseen."""
        super().reset(seed=seed)
        return self._native.reset()

    def step(self, action):
        """Serves node `action`: (obs, reward, terminated, truncated, info). ValueError, the environment
        unchanged, if the action is not an integral number, the node is not waiting or the episode is over."""
        return self._native.step(action)

    @property
    def state(self):
        """engine="model": the current State (a copy)."""
        self._model_only("Env.state")
        return self._native.state

    def get_state(self):
        """engine="model": where the environment is (an EnvState, which pickles), for set_state()."""
        self._model_only("Env.get_state()")
        return self._native.snapshot()

    def set_state(self, state):
        """engine="model": back to STATE (from get_state() of this environment or of one of the same scenario):
        the episode's steps are replayed, so that what follows is what followed then, bit for bit."""
        self._model_only("Env.set_state()")
        self._native.restore(state)

    def _model_only(self, what):
        if self.engine != "model":
            raise AttributeError(f"{what}: engine='model' only (the simulation's state is in its process)")

    def render(self):
        """render_mode 'ansi': the state as text; 'rgb_array': an image (H x W x 3 uint8); None: nothing."""
        if self.render_mode is None:
            return None
        obs, info, actions = self._view()
        if self.render_mode == "ansi":
            return render_text(obs, info["time_s"], actions)
        layout = self.problem if self.engine == "model" else self._layout
        start = layout.position_of(0) if layout is not None else (0.0, 0.0)
        return render_image(obs, start, actions, info["time_s"])

    def _view(self):
        if self.engine == "model":
            obs, info = _uavsim.observe(self.problem, self._native.state)
            return obs, info, self._native.snapshot().actions
        return self._native.view()

    def close(self):
        """Ends the simulation's process (engine="simulation"); nothing to do for the model."""
        if self.engine == "simulation":
            self._native.close()

    def __getstate__(self):
        if self.engine != "model":
            raise TypeError("an Env(engine='simulation') does not pickle or copy: its simulation is a process")
        return {"args": self._native.args, "snapshot": self._native.snapshot(), "render_mode": self.render_mode,
                "np_random": (getattr(self, "_np_random", None), getattr(self, "_np_random_seed", None))}

    def __setstate__(self, saved):
        self.render_mode = saved["render_mode"]
        self._np_random, self._np_random_seed = saved["np_random"]
        native = _uavsim.ModelEnv(saved["args"])
        native.restore(saved["snapshot"])
        self._start_model(native)


def _model_problem(args):
    """The DecisionProblem of ARGS as the model engine reads it, or None (a SimGrid platform file's)."""
    try:
        return _uavsim.ModelEnv(args).problem
    except ValueError:
        return None


def _checked_actions(actions, num_envs):
    """ACTIONS as an int64 array of NUM_ENVS: integers only, nothing truncated (ValueError)."""
    array = np.asarray(actions)
    if array.dtype.kind not in "iu":
        raise ValueError(f"step(): actions {array} ({array.dtype}) are not node indices: give integers, "
                         "an int array or a list of int")
    if array.shape != (num_envs,):
        raise ValueError(f"step(): {num_envs} actions expected, one per environment")
    return array.astype(np.int64)


class VectorEnv:
    """Several layouts stepped in one call, with Gymnasium's vector API (same-step autoreset).

    VectorEnv(scenarios, overrides=None, engine="model")

    scenarios  a list, one entry per environment (a scenario file or None), or a number n: n environments
               of the default scenario (then give each its layout through overrides)
    overrides  one dict for all, or a list of dicts, one per environment

    Observations stack the environments' along a first axis: obs["nodes"] (m x N x 4, N the largest node
    count; a smaller layout's extra rows are zero and masked), obs["uav"] (m x 2); rewards, terminated,
    truncated and info["served"], info["time_s"] are arrays of m; info["action_mask"] is m x N. Every
    action is checked before any environment steps (a refused step changes nothing). An environment whose
    episode ends is reset in the same step (Gymnasium's AutoresetMode.SAME_STEP): its row then shows its
    next episode's first observation, and info["final_obs"], info["final_info"] its episode's last, and
    info["episode"] its return "r" and length "l", each with its mask (info["_final_obs"], ...).
    """

    metadata = {"autoreset_mode": SAME_STEP}
    render_mode = None
    spec = None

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
        self.closed = False
        self._np_random = None
        args = [_command_line(s, o) for s, o in zip(scenarios, overrides)]
        if engine == "model":
            self._native = _uavsim.VectorModelEnv(args)
            self.step = self._native.step
            self.rows = self._native.rows
            self.problems = [self._native.problem(i) for i in range(self.num_envs)]
        else:
            self._specs = list(zip(args, overrides))
            self._envs = [_SimulationCore(a, o, DEFAULT_MAX_EPISODES) for a, o in self._specs]
            self._broken = False
            self.rows = max(e.node_count for e in self._envs)
            self.problems = [None] * self.num_envs  # in the simulations' processes
        layouts = self.problems if engine == "model" else [_model_problem(a) for a in args]
        known = [p for p in layouts if p is not None]
        padded = len(known) < len(layouts) or min(p.node_count for p in known) < self.rows
        self.single_observation_space = _bounds(known, self.rows, padded)
        self.single_action_space = spaces.Discrete(self.rows)
        self.observation_space = spaces.batch_space(self.single_observation_space, self.num_envs)
        self.action_space = spaces.batch_space(self.single_action_space, self.num_envs)

    @property
    def unwrapped(self):
        return self

    @property
    def np_random(self):
        if self._np_random is None:
            self._np_random, _ = spaces.np_random()
        return self._np_random

    def reset(self, *, seed=None, options=None):
        """Starts an episode in every environment: (obs, info). `seed` seeds np_random alone (the
        engines are deterministic). With engine="simulation", reset() also restarts an environment whose
        process failed in an earlier step."""
        if seed is not None:
            self._np_random, _ = spaces.np_random(seed if isinstance(seed, (int, np.integer)) else seed[0])
        if self.engine == "model":
            return self._native.reset()
        for i, e in enumerate(self._envs):
            if e.closed:  # it failed: a new simulation in its place
                self._envs[i] = _SimulationCore(*self._specs[i], DEFAULT_MAX_EPISODES)
        shown = self._all(lambda e: e.send_reset(), lambda e: e.receive_reset())
        self._broken = False
        self._returns = np.zeros(self.num_envs)
        self._lengths = np.zeros(self.num_envs, dtype=np.int64)
        return self._stack(shown)

    def _all(self, send, receive, which=None):
        """SEND to each environment (of WHICH), then RECEIVE from each, whatever fails: every pipe stays
        in step. If one failed, the VectorEnv needs a reset() and the first failure is raised, naming its
        environment."""
        which = range(self.num_envs) if which is None else which
        failures, sent, out = [], [], {}
        for i in which:
            try:
                send(self._envs[i])
                sent.append(i)
            except BaseException as error:  # noqa: B036 (Ctrl-C too: the others are still answered)
                failures.append((i, error))
        for i in sent:
            try:
                out[i] = receive(self._envs[i])
            except BaseException as error:  # noqa: B036
                failures.append((i, error))
        if failures:
            self._broken = True
            i, error = min(failures, key=lambda f: f[0])
            if not isinstance(error, Exception):  # Ctrl-C: as it is
                raise error
            try:
                named = type(error)(f"environment {i}: {error}")
            except Exception:  # an exception type that takes other arguments
                named = RuntimeError(f"environment {i}: {type(error).__name__}: {error}")
            raise named from error
        return [out[i] for i in which]

    def step(self, actions):
        """One action per environment: (obs, rewards, terminated, truncated, info)."""
        if self._broken:
            raise RuntimeError("VectorEnv: an environment failed in an earlier step: call reset()")
        actions = _checked_actions(actions, self.num_envs)
        for i, (e, a) in enumerate(zip(self._envs, actions)):  # all checked before any steps
            refusal = e.refusal(a)
            if refusal:
                raise ValueError(f"environment {i}: {refusal}")
        results = self._all(lambda e, it=iter(actions): e.send_action(int(next(it))), lambda e: e.receive_step())
        rewards = np.array([r[1] for r in results])
        terminated = np.array([r[2] for r in results])
        self._returns += rewards  # as the episode loop sums an episode's revenue, step by step from 0
        self._lengths += 1
        ended = [i for i in range(self.num_envs) if terminated[i]]
        restarted = dict(zip(ended, self._all(lambda e: e.send_reset(), lambda e: e.receive_reset(), ended)))
        info = {}
        for i in ended:
            _same_step_info(info, i, self.num_envs, results[i][0], results[i][4], self._returns[i], self._lengths[i])
            self._returns[i], self._lengths[i] = 0.0, 0
        shown = [restarted[i] if i in restarted else (r[0], r[4]) for i, r in enumerate(results)]
        obs, stacked = self._stack(shown)
        info.update(stacked)
        info["served"] = np.array([r[4]["served"] for r in results])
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
        if self.engine == "simulation" and not self.closed:
            for e in self._envs:
                e.close()
        self.closed = True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


def _same_step_info(info, e, m, obs, last, episode_return, length):
    """Adds environment E's ended episode to INFO as Gymnasium's same-step vector environments and its
    RecordEpisodeStatistics do (the model engine's VectorEnv does the same natively): final_obs (an object
    array), final_info (its info batched), episode (r, l), each with its mask."""
    if "final_obs" not in info:
        objects = lambda: np.full(m, None, dtype=object)  # noqa: E731
        none = lambda: np.zeros(m, dtype=bool)  # noqa: E731
        info.update({"final_obs": objects(), "_final_obs": none(), "final_info": {
            "action_mask": objects(), "_action_mask": none(), "time_s": np.zeros(m), "_time_s": none(),
            "served": none(), "_served": none()}, "_final_info": none(),
            "episode": {"r": np.zeros(m), "l": np.zeros(m, dtype=np.int64)}, "_episode": none()})
    info["final_obs"][e] = obs
    final = info["final_info"]
    final["action_mask"][e], final["time_s"][e], final["served"][e] = last["action_mask"], last["time_s"], last["served"]
    for mask in (final["_action_mask"], final["_time_s"], final["_served"], info["_final_obs"], info["_final_info"],
                 info["_episode"]):
        mask[e] = True
    info["episode"]["r"][e], info["episode"]["l"][e] = episode_return, length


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
        self.mask = None  # the waiting nodes, from the last observation
        self.last = None  # the last observation and info, and the episode's actions (render())
        self.actions = []
        self.node_count = self._receive("ready")[1]

    def _receive(self, expected):
        try:
            message = self.connection.recv()
        except (EOFError, ConnectionResetError):  # it ended (reset: with our last message unread)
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
        if message[0] != expected:  # never, while the two sides keep in step: end it rather than go on wrong
            self._kill()
            raise RuntimeError(f"the simulation's process answered {message[0]!r} where {expected!r} was due")
        return message

    def send_reset(self):
        self._check_open()
        self.connection.send(("reset",))

    def receive_reset(self):
        _, obs, info = self._receive("obs")
        self.done = False
        self.mask, self.last, self.actions = info["action_mask"], (obs, info), []
        return obs, info

    def reset(self):
        self.send_reset()
        return self.receive_reset()

    def refusal(self, node):
        """Why NODE cannot be the next step (None if it can): checked here, before the simulation is asked."""
        if self.done:
            return "the episode is over: call reset() before step()"
        if not 0 <= node < self.node_count or not self.mask[node]:
            return (f"action {node} is not a waiting node (nodes are 0-based; info['action_mask'] marks the "
                    "waiting ones)")
        return None

    def send_action(self, action):
        self._check_open()
        refusal = self.refusal(action)
        if refusal:
            raise ValueError(refusal)
        self.connection.send(("act", action))
        self.actions.append(action)

    def receive_step(self):
        _, obs, reward, terminated, info = self._receive("step")
        self.done = terminated
        self.mask, self.last = info["action_mask"], (obs, info)
        return obs, reward, terminated, False, info

    def step(self, action):
        self.send_action(_uavsim.action_index(action))
        return self.receive_step()

    def view(self):
        """The last observation, its info and the episode's actions (render())."""
        if self.last is None:
            raise RuntimeError("render(): call reset() first")
        return self.last + (list(self.actions),)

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
