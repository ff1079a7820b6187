"""uavsim.Env and uavsim.VectorEnv: the decision problem stepped, in the model and in the simulation."""

import math

import numpy as np
import pytest

from conftest import SCENARIO1, SCENARIO2, command_summary, nearest_neighbour_order, scenario_nodes


def greedy_evaluation(tmp_path, scenario, *args):
    summary = command_summary(tmp_path, scenario, "--policy=greedy", "--training.episodes=0", *args)
    return summary["runs"][0]["evaluation"], summary["gamma"]


def step_through(env, order):
    obs, info = env.reset()
    rewards, infos = [], [info]
    terminated = False
    for k, node in enumerate(order):
        assert not terminated
        assert info["action_mask"][node]
        obs, reward, terminated, truncated, info = env.step(node)
        assert truncated is False or truncated == False  # noqa: E712 (numpy bools in vectors)
        rewards.append(reward)
        infos.append(info)
    assert terminated
    return obs, rewards, infos


@pytest.mark.parametrize("scenario", [SCENARIO1, SCENARIO2])
def test_stepping_greedys_order_sums_to_greedys_revenue(uavsim, tmp_path, scenario):
    # The contract: greedy's tour, worked out here from the scenario file, stepped through the model
    # environment, earns the revenue the command reports for greedy.
    order = nearest_neighbour_order(scenario_nodes(scenario))
    evaluation, gamma = greedy_evaluation(tmp_path, scenario)
    assert evaluation["order"] == [i + 1 for i in order]
    env = uavsim.Env(scenario)
    _, rewards, _ = step_through(env, order)
    assert math.isclose(sum(rewards), evaluation["revenue"], rel_tol=1e-12)
    discounted = sum(r * gamma ** k for k, r in enumerate(rewards))
    assert math.isclose(discounted, evaluation["discounted_return"], rel_tol=1e-12)
    # Each reward is eq. 5 over the trajectory's leg as the command wrote it.
    assert len(rewards) == 6


def test_each_reward_is_the_decision_problems_step(uavsim):
    env = uavsim.Env(SCENARIO2, {"revenue.w2": 750})
    problem = env.problem
    assert problem.weights == {"w1": 30.0, "w2": 750.0, "w3": 0.1}
    env.reset()
    state = env.state
    for node in [2, 0, 5, 1, 3, 4]:
        predicted = problem.step(state, node)
        _, reward, _, _, info = env.step(node)
        # The world measures the leg on its clock, (t + d) - t, as the simulation does (docs/python.md): Eq. 5
        # over those durations to the bit, and the decision problem's step but for the last bits.
        t, leg = state.time_s, predicted.leg
        flight_s = (t + leg.flight_s) - t
        hover_s = ((t + flight_s) + leg.hover_s) - (t + flight_s)
        energy_j = problem.flight_power_w * flight_s + problem.hover_power_w * hover_s
        assert reward == problem.revenue(state, node, flight_s + hover_s, energy_j)
        assert math.isclose(reward, predicted.revenue, rel_tol=1e-12)
        expected_next = problem.next_state(state, node)
        state = env.state
        assert list(state.priority) == list(expected_next.priority)
        assert state.time_s == expected_next.time_s == info["time_s"]
        # Eq. 5 by hand: w1 sp - w2 (waiting priorities of the others) t - w3 E.
        leg = predicted.leg
        assert math.isclose(leg.energy_j, problem.flight_power_w * leg.flight_s, rel_tol=1e-12)


def test_observations_masks_and_errors(uavsim):
    nodes = scenario_nodes(SCENARIO1)
    env = uavsim.Env(SCENARIO1)
    assert env.node_count == env.num_actions == 6
    obs, info = env.reset()
    assert obs["nodes"].shape == (6, 4) and obs["uav"].tolist() == [0.0, 0.0]
    assert obs["nodes"][:, 0].tolist() == [x for x, _, _ in nodes]
    assert obs["nodes"][:, 1].tolist() == [y for _, y, _ in nodes]
    assert obs["nodes"][:, 2].tolist() == [p for _, _, p in nodes]
    assert obs["nodes"][:, 3].tolist() == [1.0] * 6
    assert info["action_mask"].tolist() == [True] * 6 and info["time_s"] == 0.0
    obs2, reward, terminated, truncated, info = env.step(np.int64(4))
    assert obs2["uav"].tolist() == [nodes[4][0], nodes[4][1]]
    assert obs2["nodes"][4, 2:].tolist() == [0.0, 0.0] and info["action_mask"][4] == False  # noqa: E712
    assert info["served"] is True and terminated is False and truncated is False and reward < 0
    assert obs["nodes"][4, 3] == 1.0  # an observation already returned is never changed
    with pytest.raises(ValueError, match="action 4 is not a waiting node"):
        env.step(4)
    with pytest.raises(ValueError, match="action 6 is not a waiting node"):
        env.step(6)
    for node in [0, 1, 2, 3, 5]:
        *_, terminated, _, _ = env.step(node)
    assert terminated
    with pytest.raises(ValueError, match="the episode is over: call reset"):
        env.step(0)
    obs, _ = env.reset()
    assert obs["nodes"][:, 3].tolist() == [1.0] * 6


def test_faults_in_the_model_engine(uavsim, tmp_path):
    # node-5 never answers: the UAV gives up after the hover timeout, a failed step (no w1 reward).
    evaluation, _ = greedy_evaluation(tmp_path, SCENARIO1, "--faults.silent=5")
    env = uavsim.Env(SCENARIO1, {"faults.silent": 5})
    order = [i - 1 for i in evaluation["order"]]
    _, rewards, infos = step_through(env, order)
    served = {node: info["served"] for node, info in zip(order, infos[1:])}
    assert served[4] is False and all(served[k] for k in served if k != 4)
    assert math.isclose(sum(rewards), evaluation["revenue"], rel_tol=1e-9)


def test_the_simulation_engine_steps_the_simulation(uavsim, tmp_path):
    # With data to upload the hover is SimGrid's transfer: the same as the model's service time here.
    overrides = {"nodes.data_bytes": 20000}
    order = nearest_neighbour_order(scenario_nodes(SCENARIO1))
    evaluation, _ = greedy_evaluation(tmp_path, SCENARIO1, "--nodes.data_bytes=20000")
    model = uavsim.Env(SCENARIO1, overrides)
    _, model_rewards, _ = step_through(model, order)
    with uavsim.Env(SCENARIO1, overrides, engine="simulation") as env:
        assert env.node_count == 6
        obs, rewards, infos = step_through(env, order)
        assert obs["nodes"][:, 3].tolist() == [0.0] * 6
        for a, b in zip(rewards, model_rewards):
            assert math.isclose(a, b, rel_tol=1e-9)
        assert math.isclose(sum(rewards), evaluation["revenue"], rel_tol=1e-9)
        assert infos[-1]["time_s"] > 0 and infos[-1]["served"] is True
        # An invalid action leaves the environment usable.
        env.reset()
        env.step(order[0])
        with pytest.raises(ValueError, match=f"action {order[0]} is not a waiting node"):
            env.step(order[0])
        # reset() mid-episode: the next episode starts from the initial state, with the same rewards.
        obs, info = env.reset()
        assert info["action_mask"].all() and info["time_s"] == 0.0
        _, again, _ = step_through(env, order)
        assert again == pytest.approx(rewards, rel=1e-9)  # the simulated clock goes on: last bits differ
    with pytest.raises(RuntimeError, match="closed"):
        env.reset()


def test_the_simulation_engine_reports_a_bad_scenario(uavsim):
    with pytest.raises(ValueError, match="revenue.w1 = 'x'"):
        uavsim.Env(SCENARIO1, {"revenue.w1": "x"}, engine="simulation")
    with pytest.raises(ValueError, match="policy is the environment's own"):
        uavsim.Env(SCENARIO1, {"policy": "greedy"}, engine="simulation")
    with pytest.raises(ValueError, match="engine = 'gpu'"):
        uavsim.Env(SCENARIO1, engine="gpu")


@pytest.mark.parametrize("engine", ["model", "simulation"])
def test_an_environment_refuses_a_fleet(uavsim, engine):
    # An environment steps one UAV's decisions; uavsim.run() flies a fleet.
    with pytest.raises(ValueError, match="fleet.uavs = 2: an environment steps one UAV's decisions"):
        uavsim.Env(SCENARIO1, {"fleet.uavs": 2}, engine=engine)


def layout(seed, n):
    rng = np.random.default_rng(seed)
    cells = rng.choice(36, size=n, replace=False)
    return [f"{25 + 50 * (c % 6)} {25 + 50 * (c // 6)} {rng.integers(1, 5)}" for c in cells]


@pytest.mark.parametrize("engine", ["model", "simulation"])
def test_vector_env_steps_several_layouts(uavsim, engine):
    layouts = [layout(1, 5), layout(2, 7), layout(3, 6)]
    overrides = [{"nodes.node": nodes} for nodes in layouts]
    singles = [uavsim.Env(None, o) for o in overrides]
    orders = [nearest_neighbour_order([tuple(map(float, line.split())) for line in nodes]) for nodes in layouts]
    expected = [step_through(env, order)[1] for env, order in zip(singles, orders)]
    with uavsim.VectorEnv(3, overrides, engine=engine) as vec:
        obs, info = vec.reset()
        assert obs["nodes"].shape == (3, 7, 4) and obs["uav"].shape == (3, 2)
        assert info["action_mask"].sum(axis=1).tolist() == [5, 7, 6]
        got = [[], [], []]
        for k in range(9):
            # An environment whose episode ended restarted in the same step (autoreset): its tour again.
            actions = [order[k % len(order)] for order in orders]
            obs, rewards, terminated, truncated, info = vec.step(actions)
            for e in range(3):
                got[e].append(rewards[e])
                assert bool(terminated[e]) == ((k + 1) % len(orders[e]) == 0)
            assert not truncated.any()
        assert info["action_mask"].sum(axis=1).tolist() == [5 - 4, 7 - 2, 6 - 3]
        for e in range(3):
            tours = (expected[e] * 2)[:9]
            assert got[e] == pytest.approx(tours, rel=1e-9 if engine == "simulation" else 1e-15)
