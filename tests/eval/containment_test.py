#!/usr/bin/env python3
"""Containment: a 1.5 s stretch of a multi-action take finds the takes that hold its action.

On the README's collection (`motiondb synth --count 700`, ingested with its
labels and indexed with `--exact-limit 1024` in a temporary folder),
tools/containment_eval.py gives P@10 >= 0.99 over its 255 queries (issue 18
item 6; 1.000 when long hits are compared by their best window, 0.987 when
by the window around KMP's best match) and >= 0.95 for every action.

Usage: containment_test.py MOTIONDB SOURCE_DIR MODULE_DIR
"""
import os
import subprocess
import sys
import tempfile


def run(*args):
    return subprocess.run(args, capture_output=True, text=True, check=True).stdout


def check(condition, what):
    if not condition:
        sys.exit(f"containment_test: FAILED: {what}")


def main():
    motiondb, source, module_dir = sys.argv[1], sys.argv[2], sys.argv[3]
    with tempfile.TemporaryDirectory() as tmp:
        captures, db = os.path.join(tmp, "captures"), os.path.join(tmp, "db")
        labels = os.path.join(captures, "labels.tsv")
        run(motiondb, "synth", captures, "--count", "700")
        run(motiondb, "init", db)
        run(motiondb, "ingest", "-q", db, captures, "--labels", labels)
        run(motiondb, "index", "build", db, "--exact-limit", "1024")
        out = run(sys.executable, os.path.join(source, "tools", "containment_eval.py"), db, labels,
                  "--module-dir", module_dir)
    rows = {f[0]: (int(f[1]), float(f[2])) for f in (line.split() for line in out.splitlines()[1:]) if len(f) == 3}
    check("all" in rows, f"no overall row in\n{out}")
    queries, p_at_10 = rows.pop("all")
    check(queries >= 250, f"{queries} queries, expected 255")
    check(p_at_10 >= 0.99, f"P@10 {p_at_10:.3f} < 0.99\n{out}")
    for action, (_, p) in rows.items():
        check(p >= 0.95, f"{action}: P@10 {p:.3f} < 0.95\n{out}")
    print(f"containment_test: P@10 {p_at_10:.3f} over {queries} queries")


if __name__ == "__main__":
    main()
