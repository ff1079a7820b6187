#!/usr/bin/env python3
"""The folders of src/ and include/uavsim/ are layers: a file may include its own folder's headers and
those of the layers below it, never one above. The layers are written once, in docs/module.md (the line
`layers: A < B, C < ...` of its section "How the source is layered"); this test reads them there and the
#include "..." lines of every file, and fails on an include of a layer above (a folder cycle is one), on a
folder that no layer names, and on an entry of KNOWN_EXCEPTIONS that no longer happens.

The build follows the folders too (the top-level CMakeLists.txt): each layer with sources has its library
uavsim_<layer>, which compiles sources of src/<layer>/ only and links no layer above it (nor one of its own
level), and whose links, followed through the libraries they link, reach every layer its files include;
every source of src/ is compiled by its layer's library (cli/'s by uavsim_cli or the executable uavsim),
and no other library is named after a layer that is not one.

Usage: layering_test.py SOURCE_DIR"""

import os
import re
import sys

# Includes that break the layering today, (file, folder it includes): each to be removed when the code
# is fixed (the list only shrinks). None since issue 26.
KNOWN_EXCEPTIONS = set()

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def read_layers(source_dir):
    """{folder: level} from docs/module.md's `layers:` line."""
    path = os.path.join(source_dir, "docs", "module.md")
    for line in open(path, encoding="utf-8"):
        if line.startswith("layers:"):
            levels = {}
            for level, group in enumerate(line[len("layers:"):].split("<")):
                for folder in group.split(","):
                    levels[folder.strip()] = level
            return levels
    sys.exit(f"{path}: no 'layers:' line")


def includes(source_dir):
    """(file relative to SOURCE_DIR, its folder, the folder it includes) for every quoted include between
    two folders of src/ or include/uavsim/."""
    for base in ("src", os.path.join("include", "uavsim")):
        top = os.path.join(source_dir, base)
        for directory, _, files in os.walk(top):
            for name in sorted(files):
                path = os.path.join(directory, name)
                parts = os.path.relpath(path, top).split(os.sep)
                if len(parts) < 2:
                    continue  # include/uavsim/version.hpp.in: no folder
                with open(path, encoding="utf-8", errors="replace") as f:
                    for number, line in enumerate(f, 1):
                        match = INCLUDE.match(line)
                        if not match:
                            continue
                        target = match.group(1).split("/")
                        if target[0] == "uavsim":
                            target = target[1:]
                        if len(target) < 2:
                            continue  # a header of the file's own folder, or a generated one
                        yield os.path.relpath(path, source_dir), number, parts[0], target[0]


# Targets that are no layer's: the warnings every target takes, uavsim::uavsim (all the layers).
NOT_LAYERS = {"uavsim_warnings", "uavsim_all"}
COMMAND = "uavsim"  # the executable, part of cli/ as uavsim_cli is


def cmake_commands(source_dir):
    """(command, first argument, other arguments, line) for every add_library, add_executable and
    target_link_libraries of the top-level CMakeLists.txt, comments dropped."""
    path = os.path.join(source_dir, "CMakeLists.txt")
    text = "\n".join(re.sub(r"#.*", "", line) for line in open(path, encoding="utf-8").read().split("\n"))
    for match in re.finditer(r"\b(add_library|add_executable|target_link_libraries)\s*\(([^()]*)\)", text):
        arguments = match.group(2).split()
        line = text.count("\n", 0, match.start()) + 1
        yield match.group(1), arguments[0], arguments[1:], line


def build_problems(source_dir, levels, included):
    """What breaks the layering in the build; `included` is {folder: folders its files include}."""
    problems = []
    sources = {}  # target -> its sources under src/
    links = {}    # uavsim_<layer> -> the layers it links
    interface = set()
    where = {}
    for command, target, arguments, line in cmake_commands(source_dir):
        where.setdefault(target, line)
        if command in ("add_library", "add_executable"):
            if "INTERFACE" in arguments:
                interface.add(target)
            sources[target] = [a for a in arguments if a.startswith("src/")]
        else:
            for a in arguments:
                if a.startswith("uavsim_") and a not in NOT_LAYERS:
                    links.setdefault(target, []).append((a[len("uavsim_"):], line))
    layer_of = {}
    for target in sources:
        if target == COMMAND:
            layer_of[target] = "cli"
        elif target.startswith("uavsim_") and target not in NOT_LAYERS and target not in interface:
            layer = target[len("uavsim_"):]
            if layer not in levels:
                problems.append(f"CMakeLists.txt:{where[target]}: library {target} is named after no layer of docs/module.md")
                continue
            layer_of[target] = layer
    compiled = {}
    for target, layer in layer_of.items():
        for source in sources[target]:
            compiled.setdefault(source, []).append(target)
            folder = source.split("/")[1]
            if folder != layer:
                problems.append(f"CMakeLists.txt:{where[target]}: {target} compiles {source}, a source of {folder}/, not of {layer}/")
        for below, line in links.get(target, []):
            if below not in levels:
                problems.append(f"CMakeLists.txt:{line}: {target} links uavsim_{below}, which is no layer")
            elif levels[below] > levels[layer]:
                problems.append(f"CMakeLists.txt:{line}: {target} links uavsim_{below}, a layer above it")
            elif levels[below] == levels[layer] and below != layer:
                problems.append(f"CMakeLists.txt:{line}: {target} links uavsim_{below}, a layer of the same level")
    libraries = {layer: target for target, layer in layer_of.items() if target != COMMAND}
    top = os.path.join(source_dir, "src")
    for directory, _, files in os.walk(top):
        for name in sorted(files):
            if not name.endswith(".cpp"):
                continue
            source = os.path.relpath(os.path.join(directory, name), source_dir).replace(os.sep, "/")
            folder = source.split("/")[1]
            if folder not in libraries:
                problems.append(f"{source}: its layer {folder}/ has no library uavsim_{folder} in CMakeLists.txt")
            elif source not in compiled:
                problems.append(f"{source}: compiled by no library of CMakeLists.txt (uavsim_{folder} should)")
            elif len(compiled[source]) > 1:
                problems.append(f"{source}: compiled by {', '.join(sorted(compiled[source]))}")

    def reach(layer):
        """The layers uavsim_<layer> links, through the libraries it links."""
        seen, queue = set(), [layer]
        while queue:
            for below, _ in links.get(libraries.get(queue.pop(), ""), []):
                if below not in seen:
                    seen.add(below)
                    queue.append(below)
        return seen

    for layer, target in sorted(libraries.items()):
        reached = reach(layer)
        for below in sorted(included.get(layer, set()) - reached - {layer}):
            if below in libraries:
                problems.append(f"CMakeLists.txt:{where[target]}: {target} does not link uavsim_{below} (directly or "
                                f"through a layer it links), whose headers {layer}/ includes")
    return problems


def main():
    source_dir = sys.argv[1]
    levels = read_layers(source_dir)
    problems = []
    seen_exceptions = set()
    included = {}
    for path, number, folder, target in includes(source_dir):
        if folder != target:
            included.setdefault(folder, set()).add(target)
        for f in (folder, target):
            if f not in levels:
                problems.append(f"{path}:{number}: folder '{f}' is in no layer of docs/module.md")
        if folder not in levels or target not in levels or folder == target:
            continue
        if levels[target] > levels[folder]:
            if (path, target) in KNOWN_EXCEPTIONS:
                seen_exceptions.add((path, target))
                continue
            problems.append(f"{path}:{number}: {folder}/ includes {target}/, a layer above it")
        elif levels[target] == levels[folder]:
            problems.append(f"{path}:{number}: {folder}/ includes {target}/, a folder of the same layer")
    for path, target in sorted(KNOWN_EXCEPTIONS - seen_exceptions):
        problems.append(f"{path} no longer includes {target}/: remove it from KNOWN_EXCEPTIONS")
    problems += build_problems(source_dir, levels, included)
    for p in sorted(set(problems)):
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
