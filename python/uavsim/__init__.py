"""uavsim in Python: the simulator's runs, its decision problem and Gymnasium-style environments.

    import uavsim
    summary = uavsim.run("scenarios/paper-scenario1.ini", {"training.episodes": 2000},
                         policies={"greedy": None, "nearest": nearest})   # == the command's summary.json
    env = uavsim.Env("scenarios/paper-scenario1.ini")                    # the engine-free model, stepped
    obs, info = env.reset()
    obs, reward, terminated, truncated, info = env.step(4)

A thin face over the C++ library (the extension module uavsim._uavsim, python/bindings.cpp): scenarios are
read by the uavsim command's own parser, steps are the episode loop's own, outputs are the command's own
writers. What this package adds is only what Python needs around them:

- run() and Env(engine="simulation") run each SimGrid simulation in a child process (os.fork), because
  SimGrid allows one engine per process; results and exceptions (with the Python traceback) come back
  through a pipe. Python policies run in that child: what they change in Python objects stays there, and
  what a policy wants to hand back it says through its info() (summary.json's policy_info) or a file.
- Python policies: a function choose(state, problem), a class (one instance per run, built with a
  PolicyContext) or an object with a choose(state) method; Policy is an optional base class.
- Env and VectorEnv follow Gymnasium's API (reset() -> (obs, info), step(a) -> (obs, reward, terminated,
  truncated, info), observation_space and action_space, same-step autoreset) without depending on it (it
  is not a Debian 12 package): uavsim.spaces are Gymnasium's spaces when it is installed, else its own.

Nodes are 0-based everywhere in Python (actions, State.priority, choose()'s answer); the outputs'
`order` is 1-based, as in the command's files. docs/python.md has the whole API with examples.
"""

import json
import os

from . import _uavsim, spaces
from ._process import RemoteTraceback, call_in_child
from ._uavsim import (DecisionProblem, EnvState, EpisodeContext, Leg, PolicyContext, Rng, State, StepOutcome,
                      Transition, __version__)
from ._env import Env, VectorEnv
from ._policies import Policy, policy_specs

__all__ = ["run", "Env", "VectorEnv", "EnvState", "spaces", "Policy", "policies", "read_scenario", "observe", "command_line",
           "State", "DecisionProblem",
           "Transition", "EpisodeContext", "PolicyContext", "Rng", "Leg", "StepOutcome", "RemoteTraceback",
           "RunResult", "__version__"]


class RunResult(dict):
    """summary.json's content as a dict (equal to json.load of the command's file), with the comparison
    table the command prints without --output as `table`."""

    table = ""


def command_line(scenario=None, overrides=None):
    """The uavsim command line of SCENARIO (a path, or None: the embedded paper scenario 1) and OVERRIDES
    (a dict of dotted keys: {"revenue.w1": 30000, "nodes.node": ["25 75 3", "100 50 2"]}): a list or a
    tuple gives the key once per item, True and False are true and false, numbers their shortest text."""
    args = [] if scenario is None else [os.fspath(scenario)]
    for key, value in (overrides or {}).items():
        if not isinstance(key, str) or not key or key.startswith("-") or "=" in key:
            raise ValueError(f"override {key!r}: a key is a dotted scenario key such as 'revenue.w1'")
        for v in value if isinstance(value, (list, tuple)) else [value]:
            args.append(f"--{key}={_text(v)}")
    return args


def _text(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)  # the shortest text that reads back as the same double
    return str(value)


def observe(problem, state):
    """The environments' (obs, info) of STATE of PROBLEM: what a policy trained on Env sees, for a State
    (info: action_mask, time_s)."""
    return _uavsim.observe(problem, state)


def read_scenario(scenario=None, overrides=None):
    """Checks SCENARIO and OVERRIDES as the command would (ValueError with its one-line message) and returns
    a few of the scenario's fields: name, policies, seed, nodes (their count)."""
    return _uavsim.read_scenario(command_line(scenario, overrides))


def policies():
    """The registered policies' names (the built-in ones and those of loaded plugins)."""
    return _uavsim.policy_names()


def run(scenario=None, overrides=None, policies=None, output=None, *, policy_in=None, policy_out=None,
        policy_in_transfer=False, plugins=()):
    """Runs SCENARIO as the uavsim command does and returns summary.json's content (a RunResult).

    scenario   a scenario file, or None: the embedded default (the paper's scenario 1)
    overrides  dotted scenario keys and their values, as on the command line ({"revenue.w1": 30000});
               "cfg" and "log" pass SimGrid options ({"cfg": ["network/model:LV08"]})
    policies   None: the scenario's own; else a dict, run in its order: a registered policy's name with
               None, or a name of your choice (lower case, digits, '-') with a Python policy (a function
               choose(state, problem), a class built with a PolicyContext, or an object with choose(state));
               the name is the policy's in the outputs and the section of its options
    output     a directory: also write the command's files there (summary.json, episodes.csv, ...)
    policy_in, policy_out, policy_in_transfer   as --policy-in, --policy-out and --policy-in-transfer
    plugins    policy plugins (.so) to load first, as --plugin

    The run is a child process of its own (SimGrid allows one engine per process), so run() may be called
    any number of times. Bad input raises ValueError with the command's one-line message; an exception
    raised by a Python policy stops the run and is raised here, its traceback in the simulation's process
    attached as its __cause__ (a RemoteTraceback).
    """
    args = command_line(scenario, overrides)
    specs = []
    if policies is not None:
        if overrides and "policy" in overrides:
            raise ValueError("run(): give the policies either as policies= or as the 'policy' override, not both")
        if not policies:
            raise ValueError("run(): policies names no policy")
        specs = policy_specs(policies)
        args.append("--policy=" + ",".join(policies))
    for option, value in (("output", output), ("policy-in", policy_in), ("policy-out", policy_out)):
        if value is not None:
            args.append(f"--{option}={os.fspath(value)}")
    if output is not None:
        _check_output_dir(os.fspath(output), f"--output={os.fspath(output)}")
    if policy_out is not None:
        _check_output_dir(os.path.dirname(os.fspath(policy_out)) or ".", f"--policy-out={os.fspath(policy_out)}")
    if policy_in_transfer:
        args.append("--policy-in-transfer")
    plugin_paths = [os.fspath(p) for p in plugins]

    def simulate():
        for path in plugin_paths:
            _uavsim.load_plugin(path)
        return _uavsim.run_simulation(args, specs)

    native = call_in_child(simulate)
    result = RunResult(json.loads(native["summary"]))
    result.table = native["table"]
    return result


def _check_output_dir(path, option):
    # As the command checks before it runs anything: the nearest existing ancestor must be a writable directory.
    existing = os.path.abspath(path)
    while not os.path.exists(existing):
        existing = os.path.dirname(existing)
    if not os.path.isdir(existing) or not os.access(existing, os.W_OK | os.X_OK):
        raise ValueError(f"{option}: {existing} is not a writable directory")
