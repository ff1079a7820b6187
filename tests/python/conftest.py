"""The Python module's tests: BUILD/python on sys.path (UAVSIM_PYTHON_DIR), the built uavsim command to
compare with (UAVSIM_BINARY), the checkout (UAVSIM_SOURCE_DIR). tests/CMakeLists.txt sets all three."""

import json
import os
import re
import subprocess
import sys

import pytest

SOURCE_DIR = os.environ.get("UAVSIM_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BUILD_DIR = os.path.join(SOURCE_DIR, "build")
PYTHON_DIR = os.environ.get("UAVSIM_PYTHON_DIR", os.path.join(BUILD_DIR, "python"))
BINARY = os.environ.get("UAVSIM_BINARY", os.path.join(BUILD_DIR, "uavsim"))
sys.path.insert(0, PYTHON_DIR)

SCENARIO1 = os.path.join(SOURCE_DIR, "scenarios", "paper-scenario1.ini")
SCENARIO2 = os.path.join(SOURCE_DIR, "scenarios", "paper-scenario2.ini")
# What is not reproducible in summary.json: wall-clock times.
WALL_FIELDS = (("training", "wall_s"), ("evaluation", "decisions_wall_s"), ("evaluation", "first_decision_wall_s"))


def command(*args, status=0):
    """The uavsim command's run: (stdout, stderr)."""
    p = subprocess.run([BINARY, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.returncode == status, f"uavsim {' '.join(args)} exited {p.returncode}: {p.stderr}"
    return p.stdout, p.stderr


def command_summary(tmp_path, *args):
    """summary.json of the command's run of ARGS (with --output into TMP_PATH/command)."""
    out = tmp_path / "command"
    command(*args, f"--output={out}")
    with open(out / "summary.json") as f:
        return json.load(f)


def without_wall(summary):
    """SUMMARY with its wall-clock fields removed (a copy)."""
    s = json.loads(json.dumps(summary))
    for run in s["runs"]:
        for section, field in WALL_FIELDS:
            if run.get(section):
                run[section].pop(field, None)
    return s


def scenario_nodes(path):
    """The node lines of a scenario file, read here independently of uavsim: [(x_m, y_m, priority)]."""
    nodes = []
    with open(path) as f:
        for line in f:
            m = re.match(r"\s*node\s*=\s*(\S+)\s+(\S+)\s+(\d)", line)
            if m:
                nodes.append((float(m[1]), float(m[2]), int(m[3])))
    return nodes


def nearest_neighbour_order(nodes, start=(0.0, 0.0)):
    """Greedy's tour computed independently: the nearest unserved node each time, ties to the lowest index."""
    order, here, left = [], start, list(range(len(nodes)))
    while left:
        best = min(left, key=lambda i: (((nodes[i][0] - here[0]) ** 2 + (nodes[i][1] - here[1]) ** 2) ** 0.5, i))
        order.append(best)
        left.remove(best)
        here = nodes[best][:2]
    return order


@pytest.fixture(scope="session")
def uavsim():
    import uavsim as module
    return module
