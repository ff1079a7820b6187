#!/usr/bin/env bash
# uavsim as a consumer gets it: install into a temporary prefix, check what the prefix holds, then use it
# from the prefix alone: the CMake package (tests/module/consumer), pkg-config, the installed command with
# the out-of-tree plugin of examples/custom-policy, and the SimGrid program of examples/embed, whose sample
# outputs in the documents are checked against what they print (scripts/render-samples --only=examples).
# Usage: install_test.sh BUILD_DIR SOURCE_DIR CMAKE CXX VERSION
set -uo pipefail
build=$1
source_dir=$2
cmake=$3
cxx=$4
version=$5
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
libdir=$(sed -n 's/^CMAKE_INSTALL_LIBDIR:[A-Z]*=//p' "$build/CMakeCache.txt")  # lib, or lib/<triplet> for /usr
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
step() { echo "--- $* ($SECONDS s)"; }
unset LD_LIBRARY_PATH PKG_CONFIG_PATH CMAKE_PREFIX_PATH

step "install"
"$cmake" --install "$build" --prefix "$prefix" > "$work/install.log" || { cat "$work/install.log"; fail "install"; exit 1; }

# What the prefix holds: every public header (and the generated version.hpp), no private one.
for f in bin/uavsim include/uavsim/version.hpp "$libdir/cmake/uavsim/uavsimConfig.cmake" \
         "$libdir/cmake/uavsim/uavsimConfigVersion.cmake" "$libdir/pkgconfig/uavsim.pc"; do
  [[ -e "$prefix/$f" ]] || fail "the prefix lacks $f"
done
# One library per layer (docs/module.md, "What links what"; cmake/install.cmake's UAVSIM_COMPONENTS).
components="common model nn learn plan policy run train scenario persistence output sim"
for c in $components; do
  [[ -e "$prefix/$libdir/libuavsim_$c.so" ]] || fail "the prefix lacks $libdir/libuavsim_$c.so"
  [[ -e "$prefix/$libdir/pkgconfig/uavsim-$c.pc" ]] || fail "the prefix lacks $libdir/pkgconfig/uavsim-$c.pc"
done
(cd "$source_dir/include" && find uavsim -name '*.hpp') | sort > "$work/source-headers"
(cd "$prefix/include" && find uavsim -name '*.hpp' ! -path uavsim/version.hpp) | sort > "$work/installed-headers"
cmp -s "$work/source-headers" "$work/installed-headers" ||
  fail "installed headers differ from include/: $(diff "$work/source-headers" "$work/installed-headers" | tr '\n' ' ')"
[[ -z $(find "$prefix" -name '*.in' -o -name 'default_scenario.hpp') ]] || fail "private files installed"

step "the installed command runs from the prefix alone"
[[ $("$prefix/bin/uavsim" --version) == "uavsim $version" ]] || fail "installed uavsim --version: $("$prefix/bin/uavsim" --version 2>&1)"
ldd "$prefix/bin/uavsim" | grep libuavsim_ > "$work/ldd"
for c in $components; do
  grep -q "libuavsim_$c\.so" "$work/ldd" || fail "installed uavsim does not load libuavsim_$c.so: $(cat "$work/ldd")"
done
[[ $(wc -l < "$work/ldd") -eq $(wc -w <<<"$components") ]] || fail "installed uavsim loads other libraries: $(cat "$work/ldd")"
while read -r _ _ path _; do
  [[ $(realpath "$path") == "$(realpath "$prefix/$libdir")"/* ]] || fail "installed uavsim loads $path, outside the prefix"
done < "$work/ldd"

step "the Python package imports from the prefix"
# Where the prefix's Python looks (python/CMakeLists.txt: the interpreter's scheme, lib/python3.X/site-packages),
# the extension finding uavsim's libraries in the prefix, and the distribution's metadata beside the package.
pydir=$prefix/$(sed -n 's/^UAVSIM_PYTHON_INSTALL_DIR:[A-Z]*=//p' "$build/CMakeCache.txt")
if [[ -d $build/python/uavsim ]]; then
  extension=$(ls "$pydir"/uavsim/_uavsim*.so 2>/dev/null | head -1)
  [[ -e $pydir/uavsim/__init__.py && -n $extension ]] || fail "the prefix lacks $pydir/uavsim"
  if [[ -n $extension ]]; then
    ldd "$extension" | grep libuavsim_ > "$work/ldd-python"
    while read -r _ _ path _; do
      [[ $(realpath "$path") == "$(realpath "$prefix/$libdir")"/* ]] || fail "the Python module loads $path, outside the prefix"
    done < "$work/ldd-python"
  fi
  # Greedy's tour stepped in the model environment, and greedy run in the simulation by uavsim.run(): both
  # from the installed package alone (not the build tree's), both the command's -11432.2 on scenario 1.
  python_out=$(cd "$work" && PYTHONPATH=$pydir /usr/bin/python3 -c '
import importlib.metadata, sys, uavsim
assert uavsim.__file__.startswith(sys.argv[1]), uavsim.__file__
assert importlib.metadata.version("uavsim") == uavsim.__version__
env = uavsim.Env()
env.reset()
total = sum(env.step(node)[1] for node in [4, 2, 1, 0, 3, 5])
run = uavsim.run(None, {"training.episodes": 0}, policies={"greedy": None})["runs"][0]["evaluation"]
revenue = run["revenue"]
print(uavsim.__version__, f"{total:.1f}", f"{revenue:.1f}", " ".join(map(str, run["order"])))
' "$pydir" 2>&1) || fail "importing uavsim from the prefix: $python_out"
  [[ $python_out == "$version -11432.2 -11432.2 5 3 2 1 4 6" ]] || fail "the installed Python package printed '$python_out'"
fi

step "the layers below sim need no SimGrid"
# (outputs captured before grep -q: a pipe closed early fails the writer with SIGPIPE under pipefail)
for c in $components; do
  dynamic=$(readelf -d "$prefix/$libdir/libuavsim_$c.so") || fail "readelf libuavsim_$c.so"
  [[ $c == sim ]] || ! grep -i 'NEEDED.*simgrid' <<<"$dynamic" || fail "libuavsim_$c.so needs SimGrid"
  grep -q "SONAME.*libuavsim_$c\.so\.[0-9]*\.[0-9]*\]" <<<"$dynamic" ||
    fail "libuavsim_$c.so has no SONAME .so.MAJOR.MINOR"
done
(cd "$prefix/include" && find uavsim -name '*.hpp' ! -path 'uavsim/sim/*' | sort | sed 's/.*/#include "&"/') > "$work/model.cpp"
# shellcheck disable=SC2046
"$cxx" -std=c++20 -M -I"$prefix/include" $(pkg-config --cflags eigen3) "$work/model.cpp" > "$work/model.deps" ||
  fail "the model headers do not preprocess"
grep -qi simgrid "$work/model.deps" && fail "a header outside uavsim/sim includes SimGrid: $(grep -i simgrid "$work/model.deps" | head -3)"

step "the CMake package"
"$cmake" -S "$source_dir/tests/module/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DUAVSIM_PREFIX="$prefix" -DUAVSIM_EXPECTED_VERSION="$version" \
  > "$work/consumer.log" 2>&1 || { cat "$work/consumer.log"; fail "the CMake package checks"; }

step "pkg-config"
export PKG_CONFIG_PATH=$prefix/$libdir/pkgconfig
[[ $(pkg-config --modversion uavsim) == "$version" ]] || fail "pkg-config --modversion uavsim"
flags=$(pkg-config --cflags --libs uavsim-model) || fail "pkg-config uavsim-model"
grep -qi simgrid <<<"$flags" && fail "uavsim-model.pc brings SimGrid: $flags"
flags=$(pkg-config --libs uavsim) || fail "pkg-config uavsim"
grep -q -- -lsimgrid <<<"$flags" || fail "uavsim.pc lacks SimGrid: $flags"
printf '%s\n' '#include <cstdio>' '#include "uavsim/model/propulsion.hpp"' '#include "uavsim/version.hpp"' \
  'int main() { std::printf("%s %.3f\n", uavsim::kVersion, uavsim::propulsion_power_w({}, 5.0)); }' > "$work/pc.cpp"
# shellcheck disable=SC2046
"$cxx" -std=c++20 $(pkg-config --cflags uavsim-model) "$work/pc.cpp" -o "$work/pc" $(pkg-config --libs uavsim-model) \
  -Wl,-rpath,"$prefix/$libdir" || fail "a program built with pkg-config uavsim-model"
[[ $("$work/pc") == "$version 215.836" ]] || fail "the pkg-config program printed '$("$work/pc")'"
unset PKG_CONFIG_PATH

# An example configured against the prefix only, then built.
build_example() {
  local name=$1
  "$cmake" -S "$source_dir/examples/$name" -B "$work/$name" -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_CXX_COMPILER="$cxx" > "$work/$name.log" 2>&1 &&
    "$cmake" --build "$work/$name" >> "$work/$name.log" 2>&1 || { cat "$work/$name.log"; fail "building examples/$name"; return 1; }
  grep -q "^uavsim_DIR:PATH=$prefix/$libdir/cmake/uavsim\$" "$work/$name/CMakeCache.txt" ||
    fail "examples/$name found uavsim elsewhere: $(grep '^uavsim_DIR' "$work/$name/CMakeCache.txt")"
}

step "examples/custom-policy: a plugin built out of tree, run by the installed command"
if build_example custom-policy; then
  plugin=$work/custom-policy/priority_policies.so
  dynamic=$(readelf -d "$plugin") || fail "readelf the plugin"
  grep -i 'NEEDED.*simgrid' <<<"$dynamic" && fail "the plugin needs SimGrid"
  help=$("$prefix/bin/uavsim" --plugin="$plugin" --policy=help) || fail "--policy=help with the plugin"
  for p in highest-priority-nearest priority-distance greedy; do grep -qx "$p" <<<"$help" || fail "--policy=help lacks $p"; done
  "$prefix/bin/uavsim" --plugin="$plugin" --policy=greedy,highest-priority-nearest,priority-distance \
    --output="$work/plugin-run" || fail "the plugin's run exited $?"
  "$prefix/bin/uavsim" --plugin="$plugin" --policy=priority-distance --priority_distance.metres_per_level=0.000001 \
    --output="$work/plugin-run-near" || fail "the plugin's run with metres_per_level exited $?"
  /usr/bin/python3 - "$source_dir/scenarios/paper-scenario1.ini" "$work/plugin-run/summary.json" \
    "$work/plugin-run-near/summary.json" <<'PY' || fail "the plugin's policies did not serve as they claim"
import json, math, re, sys
nodes = [tuple(map(float, m.groups())) for m in re.finditer(r"^node = (\S+) (\S+) (\S+)", open(sys.argv[1]).read(), re.M)]
def tour(score):
    at, waiting, order = (0.0, 0.0), list(range(len(nodes))), []
    while waiting:
        best = max(waiting, key=lambda i: (score(at, i, waiting), -i))
        order.append(best + 1); waiting.remove(best); at = nodes[best][:2]
    return order
dist = lambda at, i: math.dist(at, nodes[i][:2])
expected = {
    "highest-priority-nearest": tour(lambda at, i, w: (nodes[i][2] == max(nodes[j][2] for j in w), -dist(at, i))),
    "priority-distance": tour(lambda at, i, w: nodes[i][2] - dist(at, i) / 100.0),
}
runs = {r["policy"]: r["evaluation"]["order"] for r in json.load(open(sys.argv[2]))["runs"]}
for name, order in expected.items():
    assert runs[name] == order, (name, runs[name], order)
near = json.load(open(sys.argv[3]))["runs"][0]["evaluation"]["order"]
assert near == runs["greedy"], ("metres_per_level -> 0 should be greedy", near, runs["greedy"])
assert runs["highest-priority-nearest"] != runs["greedy"]
print("plugin orders:", runs)
PY
fi

step "examples/embed: a SimGrid program of its own with uavsim's actors"
if build_example embed; then
  for args in "double-q 300" "greedy 0"; do
    read -r policy episodes <<<"$args"
    # shellcheck disable=SC2086
    "$work/embed/embed" $args > "$work/embed.out" 2>"$work/embed.err" ||
      { cat "$work/embed.err"; fail "embed $args exited $?"; continue; }
    cat "$work/embed.out"
    /usr/bin/python3 - "$policy" "$episodes" "$work/embed.out" <<'PY' || fail "embed $args printed something unexpected"
import re, sys
policy, episodes = sys.argv[1], int(sys.argv[2])
out = open(sys.argv[3]).read()
rounds = (episodes if policy != "greedy" else 0) + 1
assert f"6 nodes, policy {policy}, {rounds - 1} training episodes" in out
m = re.search(r"ground-station: (\d+) deliveries, (\d+) bytes", out)
assert int(m[1]) == 6 * rounds and int(m[2]) == 6 * rounds * 20000, m.groups()
last = re.search(r"last round \(episode (\d+)\): ([\d ]+)", out)
uav = re.search(r"uav: evaluation order: ([\d ]+)", out)
assert int(last[1]) == rounds and last[2].split() == uav[1].split(), (last.groups(), uav[1])
assert sorted(map(int, uav[1].split())) == [1, 2, 3, 4, 5, 6]
hover = {int(n): (int(u), float(h), float(p)) for n, u, h, p in
         re.findall(r"node-(\d): (\d+) uploads, mean hover ([\d.]+) s \(predicted ([\d.]+) s\)", out)}
assert sorted(hover) == [1, 2, 3, 4, 5, 6] and all(u == rounds for u, _, _ in hover.values()), hover
# 54 Mbit/s stations (nodes 3, 5, 6) upload faster than 18 Mbit/s ones (1, 2, 4); both as predicted.
assert max(hover[n][1] for n in (3, 5, 6)) < min(hover[n][1] for n in (1, 2, 4)), hover
for n, (_, h, p) in hover.items():
    assert abs(h - p) <= 1e-6 * p, (n, h, p)
assert re.search(r"uav: energy [\d.]+ kJ", out)
PY
  done
fi

step "the examples' sample outputs in their READMEs and docs/module.md (scripts/render-samples)"
if [[ -e $work/custom-policy/priority_policies.so && -x $work/embed/embed ]]; then
  "$source_dir/scripts/render-samples" --check --only=examples --examples="$work" --uavsim="$prefix/bin/uavsim" \
    --jobs=2 || fail "an example's sample output is out of date (run scripts/render-samples)"
fi

step "the prefix moved elsewhere still works"
mv "$prefix" "$work/moved"
[[ $("$work/moved/bin/uavsim" --version) == "uavsim $version" ]] || fail "the moved uavsim: $("$work/moved/bin/uavsim" --version 2>&1)"
flags=$(PKG_CONFIG_PATH=$work/moved/$libdir/pkgconfig pkg-config --cflags uavsim-sim) || fail "pkg-config after the move"
grep -q -- "-I$work/moved/$libdir/pkgconfig/.*include" <<<"$flags" || fail "the moved .pc files do not follow: $flags"

step "done"
if ((failures)); then
  echo "$failures failure(s)"
  exit 1
fi
echo "all install checks passed"
