"""examples/python/, each run reduced as a user would run it, and what it prints checked against the
command's own numbers where it quotes them."""

import os
import re
import subprocess
import sys

import pytest

from conftest import PYTHON_DIR, SCENARIO1, SOURCE_DIR, command_summary

EXAMPLES = os.path.join(SOURCE_DIR, "examples", "python")


def example(name, *args, cwd=None):
    env = dict(os.environ, UAVSIM_PYTHON_DIR=PYTHON_DIR)
    p = subprocess.run([sys.executable, os.path.join(EXAMPLES, name), *args], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True, env=env, cwd=cwd)
    assert p.returncode == 0, p.stderr
    return p.stdout


def found(out):
    lines = [line for line in out.splitlines() if line.startswith("found: ")]
    assert len(lines) == 1, out
    return lines[0]


def test_weights_study(tmp_path):
    figure = tmp_path / "w.png"
    out = example("weights_study.py", "--values=30,30000", "--seeds=1", "--episodes=2000", f"--figure={figure}")
    assert figure.stat().st_size > 10000 and figure.read_bytes()[:4] == b"\x89PNG"
    rows = re.findall(r"^\s*(\S+) (greedy|double-q)\s+(\S+)\s+(\S+)  (.*)$", out, re.M)
    assert len(rows) == 4
    # Greedy's tour does not depend on the weights; under DQL1's w1 double-q flies a longer one than greedy.
    assert rows[0][2] == rows[2][2] == "25.514" and rows[0][4] == rows[2][4] == "5 1 2 4 6 3"
    assert float(rows[3][2]) > float(rows[2][2]) and float(rows[1][2]) < float(rows[0][2])
    assert "double-q's energy goes from 21.48" in found(out)


def test_python_policy_in_the_simulation(tmp_path):
    out = example("python_policy.py")
    assert "urgent-first" in out and "the policy made 6 decisions in the simulation" in found(out)
    table = {m[0]: (m[1], m[2]) for m in re.findall(r"^(\S+)\s+0\s+(\S+)\s+(\S+)", out, re.M)}
    assert (table["greedy"][0], table["optimal"][0]) == ("-6298.9", "-5935.5")  # the command's (README, weight-sets)
    # The exact optimum maximises the discounted return: no policy exceeds it.
    assert float(table["urgent-first"][1]) <= float(table["optimal"][1])


def test_dqn_beats_greedy(tmp_path):
    pytest.importorskip("torch")
    out = example("dqn.py", "--episodes=300")
    line = found(out)
    assert line.startswith("found: the DQN (300 episodes) beats greedy in the simulation")
    revenue, greedy = map(float, re.search(r"revenue (\S+) against (\S+),", line).groups())
    expected = command_summary(tmp_path, SCENARIO1, "--policy=greedy")["runs"][0]["evaluation"]["revenue"]
    assert greedy == round(expected, 1) and revenue > greedy
    # The network's tour earns the same in the model as in the simulation (no data to upload).
    assert f"(in the model: {revenue:.1f})" in line
