"""What RL libraries expect of uavsim.Env and uavsim.VectorEnv: strict actions, Gymnasium's spaces and rules
(those of gymnasium.utils.env_checker, written here from its documentation, since Gymnasium is not a Debian
package), atomic vector steps, and state that can be kept (pickle, deepcopy, get_state/set_state)."""

import copy
import inspect
import math
import os
import pickle
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from conftest import PYTHON_DIR, SCENARIO1, SCENARIO2, nearest_neighbour_order, scenario_nodes

ORDER1 = nearest_neighbour_order(scenario_nodes(SCENARIO1))  # greedy's tour, worked out independently


def rewards_of(env, order):
    return [env.step(node)[1] for node in order]


def not_actions():
    """Values that are not integral numbers, each of which would be truncated to a valid node by int()."""
    values = [1.7, np.float32(1.7), np.float64(2.0), np.array(2.9), np.array([2]), True, np.bool_(True), "1", None]
    try:
        import torch
        values += [torch.tensor(2.9), torch.tensor([2]), torch.tensor(True)]
    except ImportError:
        pass
    return values


# ---- strict actions ------------------------------------------------------------------------------------

def test_only_integral_numbers_are_actions_in_the_model(uavsim):
    env = uavsim.Env(SCENARIO1)
    env.reset()
    before = env.get_state()
    for value in not_actions():
        with pytest.raises(ValueError, match="is not a node index"):
            env.step(value)
        assert env.get_state() == before, value  # nothing stepped
    # Integral numbers of every kind are the node they say.
    fresh = uavsim.Env(SCENARIO1)
    fresh.reset()
    expected = rewards_of(fresh, ORDER1)
    kinds = [int, np.int64, np.uint8, lambda k: np.array(k), lambda k: np.array(k, dtype=np.int32)]
    try:
        import torch
        kinds.append(lambda k: torch.tensor(k))
    except ImportError:
        pass
    for kind in kinds:
        env.reset()
        assert [env.step(kind(node))[1] for node in ORDER1] == expected


def test_only_integral_numbers_are_actions_in_the_simulation(uavsim):
    with uavsim.Env(SCENARIO1, engine="simulation") as env:
        env.reset()
        for value in (4.7, np.float32(4.7), np.array(4.2), True):
            with pytest.raises(ValueError, match="is not a node index"):
                env.step(value)
        _, _, _, _, info = env.step(np.int64(4))  # the environment is still at its first step
        assert info["action_mask"].tolist() == [True] * 4 + [False, True]


@pytest.mark.parametrize("engine", ["model", "simulation"])
def test_vector_actions_are_integers_and_checked_before_any_step(uavsim, engine):
    overrides = [{"nodes.node": ["25 75 3", "100 50 2", "200 150 1"]}, {"nodes.node": ["50 50 1", "150 50 4"]}]
    with uavsim.VectorEnv(2, overrides, engine=engine) as vec, \
            uavsim.VectorEnv(2, overrides, engine=engine) as fresh:
        vec.reset()
        fresh.reset()
        for actions in (np.array([1.7, 0.2]), [1.0, 0.0], np.array([True, False])):
            with pytest.raises(ValueError, match="are not node indices"):
                vec.step(actions)
        # Environment 1 has no node 2: refused before environment 0 steps.
        with pytest.raises(ValueError, match="environment 1: action 2 is not a waiting node"):
            vec.step([0, 2])
        with pytest.raises(ValueError, match="2 actions expected"):
            vec.step([0])
        got = vec.step(np.array([0, 1], dtype=np.int32))
        expected = fresh.step([0, 1])
        assert got[1].tolist() == expected[1].tolist()  # environment 0's first step, not its second
        assert got[2].tolist() == [False, False]


def test_run_names_the_policy_and_its_0_based_node(uavsim):
    with pytest.raises(ValueError, match="policy 'zero' chose node 0, which is not waiting to be served "
                                         r"\(nodes are 0-based"):
        uavsim.run(SCENARIO1, policies={"zero": lambda state, problem: 0})
    with pytest.raises(TypeError, match="policy 'float': choose\\(\\) returned 0.0 \\(float\\), not a node index"):
        uavsim.run(SCENARIO1, policies={"float": lambda state, problem: float(state.waiting()[0])})


# ---- spaces --------------------------------------------------------------------------------------------

def test_spaces_behave_as_gymnasiums(uavsim):
    spaces = uavsim.spaces
    d = spaces.Discrete(6)
    assert d.n == 6 and d.shape == () and d.dtype == np.int64 and d.start == 0
    assert d.contains(5) and 5 in d and d.contains(np.int32(0)) and not d.contains(6) and not d.contains(1.0)
    d.seed(7)
    first = [d.sample() for _ in range(20)]
    d.seed(7)
    assert [d.sample() for _ in range(20)] == first and all(0 <= a < 6 for a in first)
    mask = np.array([0, 1, 0, 0, 1, 0], dtype=np.int8)
    draws = {int(d.sample(mask=mask)) for _ in range(200)}
    assert draws == {1, 4}
    assert d.sample(mask=np.zeros(6, dtype=np.int8)) == 0  # no action allowed: start, as Gymnasium
    if not spaces.GYMNASIUM:
        with pytest.raises(AssertionError, match="np.int8"):
            d.sample(mask=mask.astype(bool))  # Gymnasium's masks are int8
    box = spaces.Box(np.zeros((2, 3)), np.ones((2, 3)), dtype=np.float64)
    assert box.shape == (2, 3) and box.dtype == np.float64 and box.low.tolist() == [[0.0] * 3] * 2
    assert box.contains(np.full((2, 3), 0.5)) and not box.contains(np.full((2, 3), 1.5))
    assert not box.contains(np.zeros(3)) and box.contains(box.sample())
    both = spaces.Dict({"a": d, "b": box})
    assert both["a"] is d and set(both.keys()) == {"a", "b"}
    assert both.contains({"a": 2, "b": np.zeros((2, 3))}) and not both.contains({"a": 2})
    both.seed(3)
    s1 = both.sample()
    both.seed(3)
    s2 = both.sample()
    assert s1["a"] == s2["a"] and np.array_equal(s1["b"], s2["b"])
    multi = spaces.batch_space(d, 3)
    assert multi.shape == (3,) and multi.nvec.tolist() == [6, 6, 6] and multi.contains(np.array([0, 5, 2]))
    assert not multi.contains(np.array([0, 6, 2]))
    assert spaces.batch_space(box, 4).shape == (4, 2, 3)


def test_the_random_agent_of_the_docs(uavsim):
    # action_space.sample(mask=...) with the info's mask never picks a served node: an episode has n steps.
    env = uavsim.Env(SCENARIO1)
    env.action_space.seed(1)
    obs, info = env.reset(seed=1)
    steps, terminated = 0, False
    while not terminated:
        node = env.action_space.sample(mask=info["action_mask"].astype(np.int8))
        assert info["action_mask"][node]
        obs, reward, terminated, truncated, info = env.step(node)
        steps += 1
    assert steps == 6


# ---- Gymnasium's rules (env_checker), written from its documentation -----------------------------------

def shares_memory(a, b):
    if isinstance(a, dict):
        return any(shares_memory(a[k], b[k]) for k in a)
    return isinstance(a, np.ndarray) and np.shares_memory(a, b)


def equal(a, b):
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(equal(a[k], b[k]) for k in a)
    return np.array_equal(a, b)


def check_env_rules(env, exact_rewards=True):
    spaces = sys.modules["uavsim"].spaces
    assert isinstance(env.observation_space, spaces.Space) and isinstance(env.action_space, spaces.Space)
    assert env.unwrapped is env and env.spec is None
    signature = inspect.signature(env.reset)
    assert "seed" in signature.parameters and "options" in signature.parameters
    # reset() returns (obs, info), the observation in the space.
    obs, info = env.reset()
    assert isinstance(info, dict) and env.observation_space.contains(obs)
    # A seeded reset seeds np_random: the same seed twice, the same observation and generator.
    obs1, _ = env.reset(seed=123)
    state = copy.deepcopy(env.unwrapped.np_random.bit_generator.state)
    obs2, _ = env.reset(seed=123)
    assert equal(obs1, obs2) and env.unwrapped.np_random.bit_generator.state == state
    env.reset(seed=None)  # no seed: np_random goes on, not reseeded
    assert env.unwrapped.np_random.bit_generator.state == state
    env.reset(seed=456)
    assert env.unwrapped.np_random.bit_generator.state != state
    # Step determinism: the same seed and action, the same step.
    outcomes = []
    for _ in range(2):
        env.action_space.seed(123)
        action = env.action_space.sample()
        env.reset(seed=123)
        outcomes.append(env.step(action))
    (o1, r1, t1, u1, i1), (o2, r2, t2, u2, i2) = outcomes
    assert equal(o1, o2) and t1 == t2 and u1 == u2
    if exact_rewards:
        assert r1 == r2 and equal(i1, i2)
    else:  # the simulation's clock goes on from episode to episode: the last bits differ
        assert r1 == pytest.approx(r2, rel=1e-12) and i1["time_s"] == pytest.approx(i2["time_s"], rel=1e-12)
    # A whole episode: each step's types, the observation in the space and never shared with an earlier one.
    obs, info = env.reset()
    terminated = False
    while not terminated:
        previous = obs
        obs, reward, terminated, truncated, info = env.step(int(np.flatnonzero(info["action_mask"])[0]))
        assert isinstance(reward, float) and np.isfinite(reward)
        assert isinstance(terminated, bool) and truncated is False and isinstance(info, dict)
        assert env.observation_space.contains(obs) and not shares_memory(obs, previous)
    # Render modes: declared with render_fps, each returning its kind.
    assert env.render_mode in env.metadata["render_modes"] + [None] and "render_fps" in env.metadata
    env.close()
    env.close()  # twice is allowed


@pytest.mark.parametrize("overrides", [None, {"nodes.node": ["-40 10 2", "30 -20 4", "5 60 1"]},
                                       {"radio.range_m": 80, "nodes.data_bytes": 20000}])
def test_env_follows_gymnasiums_rules(uavsim, overrides):
    check_env_rules(uavsim.Env(SCENARIO2, overrides))


def test_the_simulation_env_follows_gymnasiums_rules(uavsim):
    with uavsim.Env(SCENARIO1, engine="simulation") as env:
        check_env_rules(env, exact_rewards=False)


def test_spaces_of_an_env(uavsim):
    nodes = scenario_nodes(SCENARIO1)
    env = uavsim.Env(SCENARIO1)
    assert env.action_space.n == 6
    box = env.observation_space["nodes"]
    assert box.shape == (6, 4) and box.dtype == np.float64
    xs, ys = [0.0] + [x for x, _, _ in nodes], [0.0] + [y for _, y, _ in nodes]  # the start is (0, 0)
    assert box.low[0].tolist() == [min(xs), min(ys), 0, 0] and box.high[0].tolist() == [max(xs), max(ys), 4, 1]
    assert env.observation_space["uav"].shape == (2,)


def test_render(uavsim):
    env = uavsim.Env(SCENARIO1, render_mode="ansi")
    env.reset()
    env.step(4)
    text = env.render()
    assert text.startswith("t = 38.1 s, UAV at (75, 175) m, tour so far: 4\n")
    assert "  node 4: (75, 175) m, served\n" in text and "  node 0: (275, 125) m, waiting, priority 1\n" in text
    image = uavsim.Env(SCENARIO1, render_mode="rgb_array")
    image.reset()
    pixels = image.render()
    assert pixels.dtype == np.uint8 and pixels.ndim == 3 and pixels.shape[2] == 3 and pixels.std() > 0
    assert uavsim.Env(SCENARIO1).render() is None
    with pytest.raises(ValueError, match="render_mode = 'human'"):
        uavsim.Env(SCENARIO1, render_mode="human")


def test_with_gymnasium_installed_env_is_a_gymnasium_env(tmp_path):
    # Gymnasium is not a Debian package: a stand-in package named gymnasium, with the names uavsim uses,
    # shows that uavsim then builds on it.
    fake = tmp_path / "gymnasium"
    (fake / "vector").mkdir(parents=True)
    (fake / "__init__.py").write_text(textwrap.dedent("""
        class Env:
            spec = None
            render_mode = None
            _np_random = None
            def reset(self, *, seed=None, options=None):
                self.seeded = seed
            @property
            def unwrapped(self):
                return self
        from . import spaces
    """))
    (fake / "spaces.py").write_text(textwrap.dedent("""
        class Space:
            def __init__(self, *args, **kwargs):
                self.args, self.kwargs = args, kwargs
        class Box(Space): pass
        class Dict(Space):
            def __getitem__(self, key):
                return self.args[0][key]
        class Discrete(Space): pass
        class MultiDiscrete(Space): pass
    """))
    (fake / "vector" / "__init__.py").write_text("class AutoresetMode:\n    SAME_STEP = 'gym-same-step'\n")
    (fake / "vector" / "utils.py").write_text("def batch_space(space, n):\n    return ('batched', space, n)\n")
    script = textwrap.dedent(f"""
        import sys
        sys.path[:0] = [{str(tmp_path)!r}, {PYTHON_DIR!r}]
        import gymnasium, uavsim
        env = uavsim.Env({SCENARIO1!r})
        assert isinstance(env, gymnasium.Env) and uavsim.spaces.GYMNASIUM
        assert isinstance(env.action_space, gymnasium.spaces.Discrete) and env.action_space.args == (6,)
        assert isinstance(env.observation_space, gymnasium.spaces.Dict)
        env.reset(seed=5)
        assert env.seeded == 5
        vec = uavsim.VectorEnv(2)
        assert vec.metadata["autoreset_mode"] == "gym-same-step" and vec.action_space[0] == "batched"
        print("ok")
    """)
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert out.stdout == "ok\n", out.stderr


# ---- vector environments -------------------------------------------------------------------------------

LAYOUTS = [["25 75 3", "100 50 2", "200 150 1"], ["50 50 1", "150 50 4"], ["10 290 2", "290 10 3", "150 150 4", "40 40 1"]]


@pytest.mark.parametrize("engine", ["model", "simulation"])
def test_vector_env_spaces_autoreset_and_episode_statistics(uavsim, engine):
    overrides = [{"nodes.node": nodes} for nodes in LAYOUTS]
    orders = [nearest_neighbour_order([tuple(map(float, n.split())) for n in nodes]) for nodes in LAYOUTS]
    singles = []
    for o, order in zip(overrides, orders):
        single = uavsim.Env(None, o)
        single.reset()
        steps = [single.step(node) for node in order]
        singles.append(steps)
    with uavsim.VectorEnv(3, overrides, engine=engine) as vec:
        assert vec.num_envs == 3 and vec.single_action_space.n == 4
        assert vec.single_observation_space["nodes"].shape == (4, 4)
        assert vec.observation_space["nodes"].shape == (3, 4, 4) and vec.action_space.shape == (3,)
        assert vec.metadata["autoreset_mode"] in ("SameStep", getattr(vec.metadata["autoreset_mode"], "value", None))
        obs, info = vec.reset()
        assert vec.observation_space.contains(obs)
        for k in range(4):
            obs, rewards, terminated, truncated, info = vec.step([order[k % len(order)] for order in orders])
            assert vec.observation_space.contains(obs)
            ended = [(k + 1) % len(order) == 0 for order in orders]
            assert terminated.tolist() == ended
            if not any(ended):
                assert "final_obs" not in info and "episode" not in info
                continue
            assert info["_final_obs"].tolist() == ended and info["_episode"].tolist() == ended
            for e in range(3):
                if not ended[e]:
                    assert info["final_obs"][e] is None and info["episode"]["l"][e] == 0
                    continue
                last_obs, _, _, _, last_info = singles[e][-1]
                assert equal(info["final_obs"][e], last_obs)
                assert info["final_info"]["action_mask"][e].tolist() == last_info["action_mask"].tolist()
                assert info["final_info"]["time_s"][e] == pytest.approx(last_info["time_s"], rel=1e-12)
                assert info["episode"]["l"][e] == len(orders[e])
                total = 0.0
                for step in singles[e]:
                    total += step[1]
                assert info["episode"]["r"][e] == pytest.approx(total, rel=1e-9 if engine == "simulation" else 0)
                # Same-step autoreset: the row is the next episode's start.
                assert obs["nodes"][e, :len(orders[e]), 3].tolist() == [1.0] * len(orders[e])


def test_a_simulation_worker_killed_mid_step_leaves_the_vector_env_in_step(uavsim):
    overrides = [{"nodes.node": nodes} for nodes in LAYOUTS[:2]]
    with uavsim.VectorEnv(2, overrides, engine="simulation") as vec:
        vec.reset()
        worker = vec._envs[1]
        send = worker.send_action

        def killed_mid_step(action):
            os.kill(worker.pid, signal.SIGSTOP)  # so that it cannot answer before it dies
            send(action)
            os.kill(worker.pid, signal.SIGKILL)  # it has its action: it dies in its step

        worker.send_action = killed_mid_step
        with pytest.raises(RuntimeError, match="environment 1: the simulation's process ended killed by signal 9"):
            vec.step([0, 0])
        with pytest.raises(RuntimeError, match="call reset"):
            vec.step([1, 1])
        obs, info = vec.reset()  # a new simulation for environment 1, environment 0's pipe still in step
        assert info["action_mask"].sum(axis=1).tolist() == [3, 2]
        model = uavsim.VectorEnv(2, overrides)
        model.reset()
        for actions in ([0, 1], [1, 0]):
            got, expected = vec.step(actions)[1], model.step(actions)[1]
            assert got == pytest.approx(expected, rel=1e-9)


# ---- state that can be kept ----------------------------------------------------------------------------

def test_state_and_problem_pickle(uavsim, tmp_path):
    env = uavsim.Env(SCENARIO2)
    env.reset()
    env.step(2)
    state = env.state
    for copied in (pickle.loads(pickle.dumps(state)), copy.deepcopy(state), copy.copy(state)):
        assert copied == state and copied.priority == state.priority and copied.time_s == state.time_s
        assert env.problem.step(copied, 0).revenue == env.problem.step(state, 0).revenue
    problem = pickle.loads(pickle.dumps(env.problem))
    assert problem.gamma == env.problem.gamma == 0.95  # [training] gamma of the file
    assert problem.node_count == 6 and problem.distance_m(0, 3) == env.problem.distance_m(0, 3)
    assert copy.deepcopy(env.problem).step(state, 0).revenue == env.problem.step(state, 0).revenue
    # A pickle reads its scenario again: a changed layout is refused.
    path = tmp_path / "s.ini"
    path.write_text(open(SCENARIO2).read())
    saved = pickle.dumps(uavsim.Env(path).problem)
    path.write_text(open(SCENARIO2).read().replace("node = 75 175 2", "node = 76 175 2"))
    with pytest.raises(ValueError, match="no longer gives the pickled problem"):
        pickle.loads(saved)


@pytest.mark.parametrize("overrides", [None, {"faults.silent": 5}, {"uav.battery_j": 45000}])
def test_a_copied_env_continues_as_the_original(uavsim, overrides):
    env = uavsim.Env(SCENARIO1, overrides)
    for _ in range(2):  # a second episode: the model world's clock has gone on
        env.reset()
        env.step(ORDER1[0])
    env.step(ORDER1[1])
    copies = [pickle.loads(pickle.dumps(env)), copy.deepcopy(env), copy.copy(env)]
    expected = rewards_of(env, ORDER1[2:])
    for c in copies:
        assert rewards_of(c, ORDER1[2:]) == expected  # bit for bit
    env.reset()
    again = copy.deepcopy(env)
    assert rewards_of(again, ORDER1) == rewards_of(env, ORDER1)


def test_get_state_and_set_state(uavsim):
    env = uavsim.Env(SCENARIO1, {"faults.silent": 5})
    env.reset()
    env.step(ORDER1[0])
    env.step(ORDER1[1])
    saved = env.get_state()
    assert saved.actions == ORDER1[:2] and pickle.loads(pickle.dumps(saved)) == saved
    first = rewards_of(env, ORDER1[2:])
    env.reset()
    env.step(ORDER1[3])
    env.set_state(saved)
    assert rewards_of(env, ORDER1[2:]) == first
    other = uavsim.Env(SCENARIO1, {"faults.silent": 5})  # another environment of the same scenario
    other.set_state(pickle.loads(pickle.dumps(saved)))
    assert rewards_of(other, ORDER1[2:]) == first
    small = uavsim.Env(None, {"nodes.node": ["25 75 3", "100 50 2"]})
    small.reset()
    before = small.get_state()
    with pytest.raises(ValueError, match="not a step of this environment's scenario"):
        small.set_state(saved)
    assert small.get_state() == before


def test_with_the_shared_medium_an_episode_can_be_shorter_than_n(uavsim):
    # docs/python.md: the nodes collected in range leave the waiting set in the same step.
    env = uavsim.Env(SCENARIO1, {"radio.range_m": 200, "nodes.data_bytes": 20000})
    obs, info = env.reset()
    steps, terminated = 0, False
    while not terminated:
        waiting_before = int(info["action_mask"].sum())
        obs, _, terminated, _, info = env.step(int(np.flatnonzero(info["action_mask"])[0]))
        assert int(info["action_mask"].sum()) <= waiting_before - 1
        steps += 1
    assert steps < 6


# ---- the two engines' rewards ---------------------------------------------------------------------------

def generated_layout(seed, n):
    rng = np.random.default_rng(seed)
    cells = rng.choice(36, size=n, replace=False)
    return [f"{25 + 50 * (c % 6)} {25 + 50 * (c // 6)} {rng.integers(1, 5)}" for c in cells]


class Recorder:
    """greedy written here: its transitions' revenues, as the simulation computed them"""

    def __init__(self, context):
        self.problem, self.revenues = context.problem, []

    def choose(self, state):
        return min(state.waiting(), key=lambda i: (self.problem.distance_m(state.location, i), i))

    def observe(self, transition):
        self.revenues.append(transition.revenue)

    def info(self):
        return {"revenues": " ".join(x.hex() for x in self.revenues)}


def test_the_engines_agree_bit_for_bit(uavsim):
    # The simulation measures a leg's flight and hover as differences of SimGrid's clock, (t + d) - t, which
    # rounds unless t is 0; the model world measures them on a clock of its own the same way, so the two
    # engines' rewards are equal to the bit. Eq. 5 over the clock's differences, worked out here for the
    # paper's zero data, is the simulation's reward; with data, both engines' rewards are compared.
    for seed in range(48):
        nodes = generated_layout(seed, 10)
        settings = {"nodes.node": nodes}
        if seed % 2:
            settings.update({"nodes.data_bytes": 1000 * seed + 0.5, "radio.latency_s": 0.0037})
        run = uavsim.run(None, {**settings, "training.episodes": 0}, policies={"recorder": Recorder})["runs"][0]
        simulated = [float.fromhex(x) for x in run["policy_info"]["revenues"].split()]
        order = [i - 1 for i in run["evaluation"]["order"]]
        env = uavsim.Env(None, settings)
        env.reset()
        problem, state = env.problem, env.problem.initial_state()
        for node, reward in zip(order, simulated):
            if seed % 2 == 0:
                leg = problem.step(state, node).leg
                t = state.time_s  # the simulation's clock: greedy's evaluation is its first episode, from 0
                flight_s = (t + leg.flight_s) - t
                hover_s = ((t + flight_s) + leg.hover_s) - (t + flight_s)
                energy_j = problem.flight_power_w * flight_s + problem.hover_power_w * hover_s
                assert problem.revenue(state, node, flight_s + hover_s, energy_j) == reward
            assert env.step(node)[1] == reward, f"layout {seed}, node {node}"
            state = problem.next_state(state, node)


def test_the_engines_agree_bit_for_bit_in_each_episode(uavsim):
    # The model engine's every episode starts its clock at 0, as the simulation's first does, so its rewards
    # repeat to the bit (Gymnasium's determinism); the simulation's clock goes on, so its later episodes
    # agree but for the last bits. Random tours, with data to upload.
    rng = np.random.default_rng(7)
    for seed in range(4):
        settings = {"nodes.node": generated_layout(100 + seed, 10), "nodes.data_bytes": 3000.5 + 1000 * seed}
        with uavsim.Env(None, settings) as model, uavsim.Env(None, settings, engine="simulation") as simulation:
            first_model_rewards = None
            for episode in range(3):
                model.reset()
                simulation.reset()
                tour = [int(node) for node in rng.permutation(10)] if episode < 2 else first_tour
                rewards = [(model.step(node)[1], simulation.step(node)[1]) for node in tour]
                if episode == 0:
                    assert all(m == s for m, s in rewards), f"layout {seed}"
                    first_tour, first_model_rewards = tour, [m for m, _ in rewards]
                else:
                    assert all(math.isclose(m, s, rel_tol=1e-12) for m, s in rewards), f"layout {seed}"
            assert [m for m, _ in rewards] == first_model_rewards  # the first tour again: the same rewards
