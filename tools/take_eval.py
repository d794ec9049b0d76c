#!/usr/bin/env python3
"""Retrieval per take (or per any label column), for chosen queries.

`motiondb eval` averages per class. On a variant collection
(`motiondb variants`) a class mixes takes whose variants all rank alike, so
what decides its mAP is how each take's queries fare; this script prints AP
and P@1 per value of `--by` (default: the `--exclude-column`, e.g. `take`).
With `--queries NAME...` only those sequences are queries (every labelled
sequence stays a candidate and may be relevant): e.g. the real takes ingested
beside the variants of every take, hidden from their own variants with
`--exclude-column take` (their `take` is their own name), which checks that
a real take finds the other takes' variants as its variants do.

The protocol is `eval`'s: leave-one-out over the whole ranking (`query
--top 100000 --max-candidates 0`), items sharing the query's value in
`--exclude-column` left out of the ranking and of the relevant set, queries
without a relevant item skipped.

Usage: tools/take_eval.py DB LABELS [--column class] [--exclude-column take]
       [--by COLUMN] [--queries NAME ...] [--json] [--motiondb build/tools/motiondb/motiondb]
`--json` prints {"overall": {queries, p_at_1, map}, "groups": {VALUE: {label,
queries, p_at_1, map}}} (label: the group's relevance label, or null when its
queries have several), with `eval --json`'s names.
"""
import argparse
import collections
import json
import subprocess
import sys


def read_labels(path):
    """name -> {column: value}, from a TSV whose first column is the name."""
    with open(path, encoding="utf-8") as f:
        header = f.readline().rstrip("\n").split("\t")
        rows = {}
        for line in f:
            cells = line.rstrip("\n").split("\t")
            if cells and cells[0]:
                rows[cells[0]] = dict(zip(header, cells))
        return header, rows


def ranking(motiondb, db, name):
    """Every indexed sequence but the query, best first (names)."""
    run = subprocess.run([motiondb, "query", db, "--seq", name, "--top", "100000", "--max-candidates", "0", "--json"],
                         capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"take_eval: query --seq {name}: {run.stderr.strip()}")
    return [h["name"] for h in json.loads(run.stdout)["hits"] if h["name"] != name]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("db")
    p.add_argument("labels")
    p.add_argument("--column", default="class", help="label column that defines relevance (default class)")
    p.add_argument("--exclude-column", default="", help="leave out items sharing the query's value here (e.g. take)")
    p.add_argument("--by", default="", help="column to report per value of (default: the exclude column)")
    p.add_argument("--queries", nargs="*", default=None, help="only these sequences are queries")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--motiondb", default="build/tools/motiondb/motiondb", help="the CLI")
    a = p.parse_args()
    header, rows = read_labels(a.labels)
    by = a.by or a.exclude_column or a.column
    for c in [a.column, by] + ([a.exclude_column] if a.exclude_column else []):
        if c not in header:
            sys.exit(f"take_eval: {a.labels}: no column '{c}'")
    queries = a.queries if a.queries is not None else list(rows)
    for q in queries:
        if q not in rows:
            sys.exit(f"take_eval: {a.labels}: no row for query '{q}'")

    def hidden(q, n):
        return n == q or (a.exclude_column and rows[n][a.exclude_column] == rows[q][a.exclude_column])

    groups = collections.defaultdict(list)
    labels_of = collections.defaultdict(set)
    for q in queries:
        label = rows[q][a.column]
        relevant = sum(1 for n in rows if not hidden(q, n) and rows[n][a.column] == label)
        if relevant == 0:
            continue
        ranked = [n for n in ranking(a.motiondb, a.db, q) if n in rows and not hidden(q, n)]
        found, precision_sum = 0, 0.0
        for i, n in enumerate(ranked, 1):
            if rows[n][a.column] == label:
                found += 1
                precision_sum += found / i
        p1 = 1.0 if ranked and rows[ranked[0]][a.column] == label else 0.0
        groups[rows[q][by]].append((precision_sum / relevant, p1))
        labels_of[rows[q][by]].add(label)

    def measures(ms):
        n = len(ms)
        return {"queries": n, "p_at_1": sum(m[1] for m in ms) / n if n else 0.0,
                "map": sum(m[0] for m in ms) / n if n else 0.0}

    report = {"groups": {}, "overall": measures([m for ms in groups.values() for m in ms])}
    for value, ms in sorted(groups.items()):
        only = labels_of[value]
        report["groups"][value] = dict(measures(ms), label=next(iter(only)) if len(only) == 1 else None)
    if a.json:
        json.dump(report, sys.stdout, indent=2, sort_keys=True)
        print()
        return
    print(f"{by:32s} {a.column:12s} queries   P@1     AP")
    for value, g in report["groups"].items():
        print(f"{value:32s} {g['label'] or '(several)':12s} {g['queries']:7d} {g['p_at_1']:5.3f}  {g['map']:5.3f}")
    o = report["overall"]
    print(f"{'all (mAP)':45s} {o['queries']:7d} {o['p_at_1']:5.3f}  {o['map']:5.3f}")


if __name__ == "__main__":
    main()
