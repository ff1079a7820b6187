#!/usr/bin/env python3
"""The folders of src/ and include/uavsim/ are layers: a file may include its own folder's headers and
those of the layers below it, never one above. The layers are written once, in docs/module.md (the line
`layers: A < B, C < ...` of its section "How the source is layered"); this test reads them there and the
#include "..." lines of every file, and fails on an include of a layer above (a folder cycle is one), on a
folder that no layer names, and on an entry of KNOWN_EXCEPTIONS that no longer happens.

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


def main():
    source_dir = sys.argv[1]
    levels = read_layers(source_dir)
    problems = []
    seen_exceptions = set()
    for path, number, folder, target in includes(source_dir):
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
    for p in sorted(set(problems)):
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
