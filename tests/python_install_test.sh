#!/usr/bin/env bash
# pip install . as a user does it, offline: a fresh virtual environment on Debian's python3 (with its
# system packages: numpy), Debian's pip without build isolation, the project built by setup.py with CMake
# (reusing BUILD_DIR, already built: no compilation), then uavsim imported from the environment alone, its
# metadata read, and greedy's tour of scenario 1 stepped and run to the command's revenue.
# Usage: python_install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(realpath "$1")
source_dir=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
unset PYTHONPATH
/usr/bin/python3 -m venv --system-site-packages "$work/venv"
(cd "$source_dir" && UAVSIM_BUILD_DIR=$build UAVSIM_BUILD_JOBS=1 \
  "$work/venv/bin/python" -m pip install --no-build-isolation --no-index --quiet --disable-pip-version-check .) \
  > "$work/pip.log" 2>&1 || { cat "$work/pip.log"; echo "FAIL: pip install"; exit 1; }
out=$(cd "$work" && "$work/venv/bin/python" - "$work/venv" <<'PY'
import importlib.metadata, os, sys, uavsim
assert uavsim.__file__.startswith(sys.argv[1]), uavsim.__file__
assert importlib.metadata.version("uavsim") == uavsim.__version__, importlib.metadata.version("uavsim")
env = uavsim.Env()
env.reset()
total = 0.0
for node in [4, 2, 1, 0, 3, 5]:
    total += env.step(node)[1]
run = uavsim.run(None, {"training.episodes": 0}, policies={"greedy": None})["runs"][0]["evaluation"]
print(importlib.metadata.version("uavsim"), f"{total:.1f}", f"{run['revenue']:.1f}", os.path.basename(os.path.dirname(uavsim.__file__)))
PY
) || { echo "FAIL: importing uavsim from the virtual environment: $out"; exit 1; }
version=$(sed -n 's/^project(uavsim VERSION \([^ ]*\).*/\1/p' "$source_dir/CMakeLists.txt")
[[ $out == "$version -11432.2 -11432.2 uavsim" ]] || { echo "FAIL: the installed package printed '$out'"; exit 1; }
echo "pip install: uavsim $version in a fresh virtual environment"
