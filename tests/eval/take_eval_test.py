#!/usr/bin/env python3
"""tools/take_eval.py measures what `motiondb eval` measures.

On 24 synthetic captures (`motiondb synth`, ingested and indexed in a
temporary folder), the script's overall mAP, P@1 and query count equal
`eval --json`'s, plain and with `--exclude-column style`; its groups are
the per-value means of the same queries, and `--queries` restricts the
queries alone (every labelled capture stays a candidate).

Usage: take_eval_test.py MOTIONDB SOURCE_DIR
"""
import json
import os
import subprocess
import sys
import tempfile


def run(*args):
    return subprocess.run(args, capture_output=True, text=True, check=True).stdout


def check(condition, what):
    if not condition:
        sys.exit(f"take_eval_test: FAILED: {what}")


def main():
    motiondb, source = sys.argv[1], sys.argv[2]
    script = os.path.join(source, "tools", "take_eval.py")
    with tempfile.TemporaryDirectory() as tmp:
        captures, db = os.path.join(tmp, "captures"), os.path.join(tmp, "db")
        labels = os.path.join(captures, "labels.tsv")
        run(motiondb, "synth", captures, "--count", "24", "--seed", "3")
        run(motiondb, "init", db)
        run(motiondb, "ingest", "-q", db, captures, "--labels", labels)
        run(motiondb, "index", "build", db)
        for exclude in ([], ["--exclude-column", "style"]):
            ours = json.loads(run(sys.executable, script, db, labels, "--column", "content", *exclude, "--json",
                                  "--motiondb", motiondb))
            theirs = json.loads(run(motiondb, "eval", db, "--labels", labels, "--column", "content", *exclude,
                                    "--json"))["overall"]
            o = ours["overall"]
            where = f"{exclude or 'all'}: take_eval {o} vs eval {theirs}"
            check(o["queries"] == theirs["queries"] and o["queries"] >= 16, where)
            check(abs(o["map"] - theirs["map"]) < 1e-9 and abs(o["p_at_1"] - theirs["p_at_1"]) < 1e-9, where)
            groups = ours["groups"].values()
            check(sum(g["queries"] for g in groups) == o["queries"], f"{where}: groups do not add up")
            check(abs(sum(g["map"] * g["queries"] for g in groups) / o["queries"] - o["map"]) < 1e-9,
                  f"{where}: group means do not add up")
        # Two queries only: the groups of their values, each query's AP as
        # in the whole run.
        whole = json.loads(run(sys.executable, script, db, labels, "--column", "content", "--by", "file", "--json",
                               "--motiondb", motiondb))["groups"]
        names = sorted(whole)[:2]
        some = json.loads(run(sys.executable, script, db, labels, "--column", "content", "--by", "file",
                              "--queries", *names, "--json", "--motiondb", motiondb))
        check(sorted(some["groups"]) == names, f"--queries {names}: groups {sorted(some['groups'])}")
        for n in names:
            check(abs(some["groups"][n]["map"] - whole[n]["map"]) < 1e-12, f"--queries: AP of {n} differs")
    print("take_eval_test: take_eval.py agrees with motiondb eval")


if __name__ == "__main__":
    main()
