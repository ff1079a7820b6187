#!/usr/bin/python3
"""Compares a reproduction's rerun data with the committed data, file by file and row by row.

    compare_data.py COMMITTED_DIR RERUN_DIR FILE... [--learners=P,...] [--rel-tol=X] [--subset]

Each FILE is a CSV file (or any text file) present in both directories. A CSV row is matched by its key:
(combination, seed, policy) in a sweep's runs.csv, (combination, policy, metric) in its summary.csv,
else its position. A row of a deterministic policy (any not in --learners) must be the committed row as
text, exactly: uavsim writes every number in its shortest round-trip form, so equal doubles are equal
text. The one column normalised is `scenario`, where a generated layout's path (…/layouts/layout-3.ini)
depends on where the reproduction wrote it. A learner's row (its `policy` is in --learners, or the file is
named in --learner-files) must have the same text in every column that is not a number (the service order
among them) and every number within a relative --rel-tol of the committed one (and, for summary.csv's
spread columns, within rel-tol of the row's mean). Another file (a layout) must be equal as text.
--subset: the rerun may hold fewer rows than the committed file (a same-seed subset); otherwise both hold
the same keys. Every difference is one line on stdout; the exit status is 1 if there is any.
"""

import argparse
import csv
import math
import os
import re
import sys

SPREAD = {"stddev", "ci95_half_width", "ci95_low", "ci95_high"}


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def key_of(row, index):
    if {"combination", "seed", "policy"} <= row.keys():
        return (row["combination"], row["seed"], row["policy"])
    if {"combination", "policy", "metric"} <= row.keys():
        return (row["combination"], row["policy"], row["metric"])
    for column in ("seed", "case", "round", "node"):
        if column in row:
            return (column, row[column])
    return ("row", index)


def normal(column, value):
    if column == "scenario":
        return re.sub(r"^.*/(layouts/[^/]+\.ini)$", r"\1", value)
    return value


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def close(a, b, rel, scale=0.0):
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return abs(a - b) <= rel * max(abs(a), abs(b), scale)


def compare_csv(name, committed, rerun, learners, learner_file, rel, subset):
    problems, compared, learned, identical = [], 0, 0, 0
    old = {key_of(r, k): r for k, r in enumerate(read(committed))}
    new = {key_of(r, k): r for k, r in enumerate(read(rerun))}
    missing = [k for k in old if k not in new]
    if missing and not subset:
        problems.append(f"{name}: the rerun lacks {len(missing)} committed row(s), the first {missing[0]}")
    for k, row in new.items():
        if k not in old:
            problems.append(f"{name}: the rerun has a row the committed data lacks: {k}")
            continue
        ref = old[k]
        if list(ref) != list(row):
            problems.append(f"{name}: columns differ: {list(ref)} against {list(row)}")
            break
        compared += 1
        learner = learner_file or row.get("policy") in learners
        learned += learner
        identical += learner and all(normal(c, ref[c]) == normal(c, row[c]) for c in ref)
        scale = abs(number(ref.get("mean", "")) or 0.0)
        for column in ref:
            a, b = normal(column, ref[column]), normal(column, row[column])
            if a == b:
                continue
            x, y = number(a), number(b)
            if learner and x is not None and y is not None and close(x, y, rel, scale if column in SPREAD else 0.0):
                continue
            kind = "learner, tolerance %g" % rel if learner else "deterministic, exact"
            problems.append(f"{name} {k} {column}: committed {a}, rerun {b} ({kind})")
    return problems, compared, learned, identical


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("committed")
    parser.add_argument("rerun")
    parser.add_argument("files", nargs="+")
    parser.add_argument("--learners", default="", help="policies whose rows are compared within --rel-tol")
    parser.add_argument("--learner-files", default="", help="files all of whose rows are a learner's")
    parser.add_argument("--rel-tol", type=float, default=1e-6)
    parser.add_argument("--subset", action="store_true")
    args = parser.parse_args()
    learners = set(filter(None, args.learners.split(",")))
    learner_files = set(filter(None, args.learner_files.split(",")))
    problems, rows, learned, identical = [], 0, 0, 0
    for name in args.files:
        committed, rerun = os.path.join(args.committed, name), os.path.join(args.rerun, name)
        for path in (committed, rerun):
            if not os.path.exists(path):
                problems.append(f"{name}: no {path}")
        if problems and problems[-1].startswith(f"{name}: no "):
            continue
        if name.endswith(".csv"):
            p, n, m, s = compare_csv(name, committed, rerun, learners, name in learner_files, args.rel_tol, args.subset)
            problems += p
            rows += n
            learned += m
            identical += s
        elif open(committed).read() != open(rerun).read():
            problems.append(f"{name}: differs from the committed file")
    for p in problems[:40]:
        print(p)
    if len(problems) > 40:
        print(f"... and {len(problems) - 40} more")
    print(f"compared {rows} rows of {len(args.files)} files ({rows - learned} exactly, {learned} learners' within "
          f"a relative {args.rel_tol:g}, {identical} of them identical): {len(problems)} difference(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
