"""Reads from several Python threads at once give what one thread gives."""
import threading

import numpy as np

import motiondb


def test_parallel_reads_and_queries(indexed):
    seqs = indexed.sequences()
    expected = {s.id: ([h.name for h in indexed.query(seq=s.id, top=3)], indexed.positions(s.id)) for s in seqs}
    failures = []

    def worker(offset):
        try:
            for k in range(6):
                s = seqs[(offset + k) % len(seqs)]
                names, positions = expected[s.id]
                assert [h.name for h in indexed.query(seq=s.id, top=3)] == names
                assert np.array_equal(indexed.positions(s.id), positions)
                assert indexed.motion(s.name).frames == s.frames
        except Exception as e:  # reported below: an assert in a thread would be lost
            failures.append(repr(e))

    threads = [threading.Thread(target=worker, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert failures == []
