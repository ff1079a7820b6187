"""uavsim.run(): the command's run in Python, with Python policies."""

import json
import os

import re

import pytest

from conftest import (BINARY, SCENARIO1, SCENARIO2, command, command_summary, nearest_neighbour_order,
                      scenario_nodes, without_wall)


def nearest(state, problem):
    """the nearest waiting node, ties to the lowest index"""
    return min(state.waiting(), key=lambda i: (problem.distance_m(state.location, i), i))


def test_run_on_scenario1_equals_the_commands_summary(uavsim, tmp_path):
    # The contract: the same content as the command's summary.json, wall-clock fields aside.
    expected = command_summary(tmp_path, SCENARIO1)
    got = uavsim.run(SCENARIO1)
    assert without_wall(got) == without_wall(expected)
    assert [r["policy"] for r in got["runs"]] == ["greedy", "double-q"]
    assert got["runs"][1]["episodes"] == 8000
    # The wall-clock fields are there, as in the command's file.
    assert got["runs"][1]["training"]["wall_s"] >= 0


def test_python_nearest_node_policy_gives_greedys_order_and_revenue(uavsim, tmp_path):
    # A Python policy first in its simulation, as greedy is in the command's: both evaluate from the same
    # simulated clock, so every number is the same to the last bit.
    expected = command_summary(tmp_path, SCENARIO1, "--policy=greedy")["runs"][0]["evaluation"]
    got = uavsim.run(SCENARIO1, policies={"nearest": nearest, "greedy": None})
    mine, greedy = got["runs"]
    assert mine["policy"] == "nearest" and mine["episodes"] == 0  # a function does not learn
    # Greedy's tour worked out here from the scenario file, 1-based as in the outputs.
    independent = [i + 1 for i in nearest_neighbour_order(scenario_nodes(SCENARIO1))]
    assert expected["order"] == mine["evaluation"]["order"] == greedy["evaluation"]["order"] == independent
    for key in ("revenue", "discounted_return", "energy_j", "distance_m", "duration_s"):
        assert mine["evaluation"][key] == expected[key], key
        # Greedy after it in the same simulation: a later clock, the same numbers but for the last bits.
        assert greedy["evaluation"][key] == pytest.approx(expected[key], rel=1e-12), key


def test_output_writes_the_commands_files(uavsim, tmp_path):
    args = {"training.episodes": 300, "revenue.w1": 30000}
    command(SCENARIO2, "--training.episodes=300", "--revenue.w1=30000", f"--output={tmp_path / 'command'}")
    got = uavsim.run(SCENARIO2, args, output=tmp_path / "python")
    for name in ("episodes.csv", "trajectory.csv"):
        assert (tmp_path / "python" / name).read_text() == (tmp_path / "command" / name).read_text(), name
    with open(tmp_path / "python" / "summary.json") as f:
        written = json.load(f)
    with open(tmp_path / "command" / "summary.json") as f:
        expected = json.load(f)
    assert without_wall(written) == without_wall(expected)
    assert without_wall(got) == without_wall(written)
    assert "greedy" in got.table and "double-q" in got.table


def test_runs_again_in_the_same_process(uavsim):
    # SimGrid allows one engine per process: each run is a process of its own, so runs repeat exactly.
    first = uavsim.run(SCENARIO2, {"training.episodes": 200})
    second = uavsim.run(SCENARIO2, {"training.episodes": 200})
    assert without_wall(first) == without_wall(second)
    third = uavsim.run(SCENARIO1, {"training.episodes": 0}, policies={"greedy": None})
    assert third["scenario"] == "paper-scenario-1"


class Failing:
    """fails at its third decision"""

    def __init__(self, context):
        self.calls = 0

    def choose(self, state):
        self.calls += 1
        if self.calls == 3:
            return self.explode()
        return state.waiting()[0]

    def explode(self):
        return 1 / 0


def test_a_python_exception_stops_the_run_and_reaches_the_caller(uavsim):
    with pytest.raises(ZeroDivisionError) as caught:
        uavsim.run(SCENARIO1, policies={"failing": Failing})
    cause = caught.value.__cause__
    assert isinstance(cause, uavsim.RemoteTraceback)
    assert "in explode" in cause.text and "return 1 / 0" in cause.text and "ZeroDivisionError" in cause.text
    # The next run is not affected.
    assert uavsim.run(SCENARIO1, {"training.episodes": 0}, policies={"greedy": None})["runs"][0]["policy"] == "greedy"


def test_a_bad_choice_names_the_policy_and_its_0_based_node(uavsim):
    with pytest.raises(ValueError, match="policy 'zero' chose node 0, which is not waiting to be served"):
        uavsim.run(SCENARIO1, policies={"zero": lambda state, problem: 0})
    with pytest.raises(TypeError, match="choose\\(\\) returned None \\(NoneType\\), not a node index"):
        uavsim.run(SCENARIO1, policies={"none": lambda state, problem: None})


@pytest.mark.parametrize("args, overrides", [
    (["--revenue.w1=abc"], {"revenue.w1": "abc"}),
    (["--policy=greedy,nope"], {"policy": "greedy,nope"}),
    (["--uav.speed_mps=-1"], {"uav.speed_mps": -1}),
    (["--no_such.key=1"], {"no_such.key": 1}),
])
def test_bad_input_is_the_commands_one_line_message(uavsim, args, overrides):
    _, stderr = command(SCENARIO1, *args, status=2)
    expected = stderr.strip().removeprefix("uavsim: ")
    with pytest.raises(ValueError) as caught:
        uavsim.run(SCENARIO1, overrides)
    assert str(caught.value) == expected
    assert caught.value.__cause__ is None  # the library's message alone: no traceback of ours attached
    with pytest.raises(ValueError) as caught:
        uavsim.Env(SCENARIO1, overrides)
    assert str(caught.value) == expected


def test_a_missing_scenario_and_a_bad_output_dir(uavsim, tmp_path):
    _, stderr = command("no-such.ini", status=2)
    with pytest.raises(ValueError) as caught:
        uavsim.run("no-such.ini")
    assert str(caught.value) == stderr.strip().removeprefix("uavsim: ")
    blocker = tmp_path / "file"
    blocker.write_text("")
    _, stderr = command(SCENARIO1, f"--output={blocker / 'out'}", status=2)
    with pytest.raises(ValueError) as caught:
        uavsim.run(SCENARIO1, output=blocker / "out")
    assert str(caught.value) == stderr.strip().removeprefix("uavsim: ")


def test_a_learner_class_gets_the_training_loop(uavsim):
    import uavsim as u

    class Counter(u.Policy):
        """counts what the loop tells it, acts as greedy"""
        learns = True
        options = {"scale": ("1", "a number to show options reach the policy")}

        def __init__(self, context):
            super().__init__(context)
            self.problem = context.problem
            self.scale = float(context.options["scale"])
            self.draws = [context.rng.below(100) for _ in range(3)]
            self.episodes, self.learned, self.observed, self.epsilons = 0, 0, 0, []

        def begin_episode(self, context):
            if context.learning:
                self.episodes += 1
                self.epsilons.append(context.epsilon)

        def choose(self, state):
            return nearest(state, self.problem)

        def learn(self, transition):
            assert transition.next_state.waiting_count == transition.state.waiting_count - 1
            self.learned += 1

        def observe(self, transition):
            self.observed += 1

        def info(self):
            return {"episodes": self.episodes, "learned": self.learned, "observed": self.observed,
                    "scale": self.scale, "draws": self.draws, "last_epsilon": self.epsilons[-1]}

    got = u.run(SCENARIO1, {"training.episodes": 50, "training.epsilon_hold": 10, "training.epsilon_zero": 40,
                            "counter.scale": 2.5}, policies={"counter": Counter, "greedy": None})
    counter, greedy = got["runs"]
    info = counter["policy_info"]
    assert counter["episodes"] == 50 and info["episodes"] == "50"
    assert info["learned"] == str(50 * 6)
    assert info["observed"] == str(51 * 6)  # the evaluation round is observed, not learned from
    assert info["scale"] == "2.5"
    assert info["last_epsilon"] == "0.0"
    assert counter["evaluation"]["order"] == greedy["evaluation"]["order"]
    # The policy's generator is seeded from the scenario's seed and its name: the same draws again.
    again = u.run(SCENARIO1, {"training.episodes": 50, "counter.scale": 2.5}, policies={"counter": Counter})
    assert again["runs"][0]["policy_info"]["draws"] == info["draws"]


def test_typed_options_are_checked_when_read_and_given_typed(uavsim):
    import uavsim as u

    class Typed(u.Policy):
        """nearest, with typed options"""
        options = {"weight": {"default": "0.5", "help": "a real in [0, 1]", "kind": "real", "min": 0, "max": 1},
                   "depth": {"default": "3", "kind": "integer", "min": 1, "max": 10},
                   "mode": {"default": "fast", "kind": "choice", "choices": ["fast", "slow"]},
                   "label": ("x", "a text option, as before")}

        def __init__(self, context):
            super().__init__(context)
            self.problem, self.got = context.problem, dict(context.options)

        def choose(self, state):
            return nearest(state, self.problem)

        def info(self):
            return {k: f"{type(v).__name__}:{v}" for k, v in self.got.items()}

    got = u.run(SCENARIO1, {"typed.weight": 0.25, "typed.depth": 7}, policies={"typed": Typed})
    assert got["runs"][0]["policy_info"] == {"weight": "float:0.25", "depth": "int:7", "mode": "str:fast",
                                             "label": "str:x"}
    # A bad value is refused when the scenario is read, as the scenario's own keys are.
    for key, value, problem in (("typed.weight", "2", "must be in [0, 1]"), ("typed.depth", "0", "must be in 1..10"),
                                ("typed.mode", "medium", "must be one of fast, slow"),
                                ("typed.weight", "abc", "not a number")):
        with pytest.raises(ValueError, match=re.escape(f"{key} = '{value}': {problem}")):
            u.run(SCENARIO1, {key: value}, policies={"typed": Typed})
    with pytest.raises(TypeError, match="kind 'float'"):
        u.run(SCENARIO1, policies={"bad": type("Bad", (u.Policy,), {"options": {"k": {"default": "1", "kind": "float"}}})})


def test_run_flies_a_fleet_as_the_command_does(uavsim, tmp_path):
    # A fleet through run(): the command's summary, wall-clock fields aside; and run() refuses a policy file
    # with a fleet, as the command does.
    expected = command_summary(tmp_path, SCENARIO1, "--policy=greedy", "--fleet.uavs=3")
    got = uavsim.run(SCENARIO1, {"policy": "greedy", "fleet.uavs": 3})
    assert without_wall(got) == without_wall(expected)
    assert got["fleet"]["uavs"] == 3 and len(got["runs"][0]["evaluation"]["uavs"]) == 3
    with pytest.raises(ValueError, match="--policy-out holds one UAV's tables"):
        uavsim.run(SCENARIO1, {"policy": "double-q", "fleet.uavs": 2}, policy_out=str(tmp_path / "p.json"))
