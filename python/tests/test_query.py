"""Indexing and queries: by a stored sequence, a file, a Motion from numpy."""
import math

import numpy as np
import pytest

import motiondb


def test_build_index_reports_progress(empty, captures):
    empty.ingest(captures)
    calls = []
    report = empty.build_index(progress=lambda done, total, stage: calls.append((done, total, stage)))
    assert report["sequences"] == 8 and report["patterns"] > 0
    assert report["seconds"] > 0 and report["cpu_seconds"] > 0
    stages = report["stage_cpu_seconds"]
    assert stages["features"] > 0 and stages["write"] >= 0
    assert sum(stages.values()) <= report["cpu_seconds"] * 1.5 + 0.1
    assert calls and all(isinstance(stage, str) for _, _, stage in calls)
    assert empty.index_stat()["exists"]


def test_build_index_over_its_memory_limit_is_refused(empty, captures):
    empty.ingest(captures)
    with pytest.raises(motiondb.ResourceLimit, match="estimated peak memory"):
        empty.build_index(memory_limit=1 << 20)
    assert not empty.index_stat()["exists"]
    report = empty.build_index()
    assert 0 < report["estimated_allocated_bytes"] <= report["memory_limit_bytes"]
    assert report["estimated_peak_bytes"] > report["estimated_allocated_bytes"]


def test_a_progress_callback_that_raises_stops_the_build_from_python(empty, captures):
    empty.ingest(captures)

    def boom(done, total, stage):
        raise KeyError("stop")

    with pytest.raises(KeyError):
        empty.build_index(progress=boom)


def test_query_by_stored_sequence(indexed):
    first = indexed.sequences()[0]
    hits = indexed.query(seq=first.name, frames=(0, 90), top=5)
    assert 1 <= len(hits) <= 5
    assert all(h.id != first.id for h in hits)  # a stored example leaves itself out
    h = hits[0]
    assert isinstance(h.name, str) and h.score > 0
    begin, end = h.frames
    assert 0 <= begin < end <= indexed.sequence(h.id).frames
    assert set(h.node_scores) == set(motiondb.NODES) and len(h.node_scores) == 18
    assert h.index_score is None and all(s is None for s in h.node_scores.values())  # not asked for
    scores = [x.score for x in hits]
    assert scores == sorted(scores, reverse=True)


def test_preload_changes_no_result(indexed):
    first = indexed.sequences()[0]
    before = [(h.id, h.score) for h in indexed.query(seq=first.name, top=5)]
    indexed.preload()
    assert [(h.id, h.score) for h in indexed.query(seq=first.name, top=5)] == before


def test_query_with_index_scores(indexed):
    first = indexed.sequences()[0]
    plain = indexed.query(seq=first.name, top=5)
    scored = indexed.query(seq=first.name, top=5, index_scores=True)
    assert [h.id for h in scored] == [h.id for h in plain]  # the same hits, with the index's view of them
    assert all(0 <= h.index_score <= 1 and h.node_scores["body"] is not None for h in scored)


def test_query_a_part(indexed):
    hits = indexed.query(seq=1, node="left_arm_chain", top=3, exact=False)
    assert len(hits) == 3 and all(h.distance is None and h.score == h.index_score for h in hits)
    exact = indexed.query(seq=1, node="left_arm_chain", top=3)
    assert all(h.distance >= 0 for h in exact)
    assert [h.distance for h in exact] == sorted(h.distance for h in exact)


def test_query_where_filters_by_tags(indexed):
    content = indexed.sequence(2).tags["content"]
    hits = indexed.query(seq=1, top=50, where={"content": content, "studio": "synth"})
    assert hits and all(indexed.sequence(h.id).tags["content"] == content for h in hits)
    assert len(hits) == sum(1 for s in indexed.sequences() if s.tags.get("content") == content and s.id != 1)
    assert indexed.query(seq=1, where={"studio": "no such studio"}) == []


def test_query_by_file_finds_the_capture(indexed, captures):
    name = indexed.sequences()[3].name
    hits = indexed.query(file=captures / name, top=1)
    assert hits[0].name == name


def test_query_by_a_motion_built_in_numpy(indexed):
    s = indexed.sequences()[5]
    m = indexed.motion(s.id)
    m.channels[:, 0] += 250.0  # somewhere else in the room: the same movement
    hits = indexed.query(motion=m, top=1)
    assert hits[0].id == s.id
    with pytest.raises(motiondb.InvalidArgument, match="one of"):
        indexed.query(seq=1, motion=m)
    bad = motiondb.Motion(m.skeleton, np.full((30, m.skeleton.channel_count), np.nan, np.float32))
    with pytest.raises(motiondb.InvalidArgument, match="non-finite"):
        indexed.query(motion=bad)


def test_query_without_an_index(empty, captures):
    empty.ingest(captures)
    with pytest.raises(motiondb.NotFound):
        empty.query(seq=1)
    with pytest.raises(motiondb.NotFound):
        empty.preload()
