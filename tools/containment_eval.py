#!/usr/bin/env python3
"""Retrieval of a short stretch of a multi-action take (a query with frames=).

`motiondb eval` queries whole captures. This script measures the other case
a motion database meets: the example is a short stretch of a longer take, and
what it should find are the captures that contain that action somewhere. It
reads labels with a `segments` column ("FRAME:ACTION,FRAME:ACTION,...", as
`motiondb synth` writes them). Every capture with two or more segments gives
one query per segment: the `--seconds` around the segment's middle
(`db.query(seq=NAME, frames=(A, B))`). The relevant items are the other
captures whose segments include that action. It prints P@10 per action and
overall.

Usage: tools/containment_eval.py DB LABELS [--seconds S] [--index-only]
       [--node NODE] [--max-candidates N] [--module-dir DIR]
Uses the motiondb Python module (--module-dir, default build/python, is put on
the path); the database is opened read-only, once.
"""
import argparse
import collections
import os
import sys


def read_segments(path):
    """name -> [(first frame, action)], from the labels' segments column."""
    with open(path, encoding="utf-8") as f:
        header = f.readline().rstrip("\n").split("\t")
        if "segments" not in header:
            sys.exit(f"containment_eval: {path}: no 'segments' column")
        col = header.index("segments")
        out = {}
        for number, line in enumerate(f, start=2):
            fields = line.rstrip("\n").split("\t")
            if len(fields) <= col or not fields[col]:
                continue
            try:
                out[fields[0]] = [(int(s.split(":", 1)[0]), s.split(":", 1)[1]) for s in fields[col].split(",")]
            except (ValueError, IndexError):
                sys.exit(f"containment_eval: {path}:{number}: bad segments '{fields[col]}'")
        return out


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("db")
    p.add_argument("labels")
    p.add_argument("--seconds", type=float, default=1.5, help="query length (default 1.5 s)")
    p.add_argument("--index-only", action="store_true", help="the index's own ranking (KMP + soft alignment), no exact stage")
    p.add_argument("--node", default="body", help="body node to match (default body)")
    p.add_argument("--max-candidates", type=int, default=None, help="candidates the index stage passes on at most (0: all)")
    p.add_argument("--module-dir", default="build/python", help="where the motiondb module was built")
    a = p.parse_args()
    if os.path.isdir(a.module_dir):
        sys.path.insert(0, a.module_dir)
    import motiondb

    segments = read_segments(a.labels)
    try:
        db = motiondb.open(a.db, read_only=True)
    except motiondb.Error as e:
        sys.exit(f"containment_eval: {e}")
    stored = {s.name: s for s in db.sequences()}
    actions = {name: {act for _, act in segs} for name, segs in segments.items()}
    precision = collections.defaultdict(list)
    for name in sorted(segments):
        segs = segments[name]
        if len(segs) < 2 or name not in stored:
            continue
        half = max(1, int(a.seconds * stored[name].fps / 2))
        bounds = [first for first, _ in segs] + [stored[name].frames]
        for (first, act), end in zip(segs, bounds[1:]):
            mid = (first + end) // 2
            lo, hi = max(first, mid - half), min(end, mid + half)
            hits = db.query(seq=name, frames=(lo, hi), top=11, node=a.node, exact=not a.index_only,
                            max_candidates=a.max_candidates)
            names = [h.name for h in hits if h.name != name][:10]
            if names:
                precision[act].append(sum(act in actions.get(h, ()) for h in names) / len(names))
    db.close()
    if not precision:
        sys.exit("containment_eval: no capture with two or more labelled segments")
    every = [v for vs in precision.values() for v in vs]
    print(f"{'action':<16}{'queries':>8}{'P@10':>8}")
    for act, vs in sorted(precision.items()):
        print(f"{act:<16}{len(vs):>8}{sum(vs) / len(vs):>8.3f}")
    print(f"{'all':<16}{len(every):>8}{sum(every) / len(every):>8.3f}")


if __name__ == "__main__":
    main()
