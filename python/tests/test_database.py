"""Opening, ingesting, listing and reading: motiondb.open and Database."""
import numpy as np
import pytest

import motiondb


def test_open_creates_and_closes(tmp_path):
    with pytest.raises(motiondb.NotFound) as missing:
        motiondb.open(tmp_path / "none")
    assert missing.value.code == "NotFound"
    assert "none" in missing.value.message
    assert isinstance(missing.value, motiondb.Error)
    with motiondb.open(tmp_path / "db", create=True) as db:
        assert not db.closed
        assert db.sequences() == []
    assert db.closed
    with pytest.raises(motiondb.InvalidArgument, match="closed"):
        db.sequences()


def test_ingest_returns_new_ids_and_lists_sequences(empty, captures):
    ids = empty.ingest([captures], tags={"studio": "x"}, labels=captures / "labels.tsv")
    assert len(ids) == 8 and ids == sorted(ids)
    assert empty.ingest(str(captures)) == []  # the same content again: duplicates, nothing new
    seqs = empty.sequences()
    assert [s.id for s in seqs] == ids
    s = seqs[0]
    assert s.name.endswith(".bvh") and s.frames > 0 and s.fps == pytest.approx(30)
    assert s.tags["studio"] == "x" and s.tags["content"]
    assert s.source == "bvh" and s.joints == 21
    assert empty.sequence(s.id).name == s.name == empty.sequence(s.name).name
    walks = empty.sequences(where={"content": "walk"})
    assert walks and all(w.tags["content"] == "walk" for w in walks)


def test_a_bad_file_is_reported_and_the_others_ingest(empty, captures, tmp_path):
    bad = tmp_path / "bad.bvh"
    bad.write_text("HIERARCHY\nROOT Hips\n{\n")
    with pytest.raises(motiondb.InvalidArgument) as e:
        empty.ingest([bad, captures / "labels.tsv", captures])
    assert len(e.value.ingested) == 8
    assert e.value.failures[0][0] == "bad.bvh" and "bad.bvh" in e.value.failures[0][1]
    assert len(empty.sequences()) == 8


def test_motion_channels_and_world_positions(indexed):
    s = indexed.sequences()[0]
    m = indexed.motion(s.name)
    assert m.channels.dtype == np.float32 and m.channels.shape == (s.frames, s.channels)
    assert m.frames == s.frames and m.fps == pytest.approx(s.fps)
    assert len(m.skeleton) == 21 and m.skeleton.joints[0].parent == -1
    assert m.skeleton.channel_names[:3] == ["Hips.Xposition", "Hips.Yposition", "Hips.Zposition"]
    part = indexed.motion(s.id, frames=(10, 70))
    assert np.array_equal(part.channels, m.channels[10:70])
    p = indexed.positions(s.name, frames=(10, 70))
    assert p.dtype == np.float32 and p.shape == (60, 21, 3)
    # The root is where its position channels put it; the rest hang below it.
    assert np.allclose(p[:, 0, :], m.channels[10:70, :3])
    assert np.allclose(p, m.positions(frames=(10, 70)))
    assert (p[:, :, 1].max(axis=1) - p[:, :, 1].min(axis=1)).min() > 100  # a standing body, in cm


def test_errors_carry_code_and_message(indexed):
    with pytest.raises(motiondb.NotFound) as e:
        indexed.motion("no such capture")
    assert e.value.code == "NotFound" and "no such capture" in str(e.value)
    with pytest.raises(motiondb.InvalidArgument):
        indexed.motion(1, frames=(50, 10))
    with pytest.raises(motiondb.InvalidArgument):
        indexed.query(seq=1, node="tail")


def test_frames_past_the_end_are_errors(indexed):
    # The CLI's one rule: begin < end <= the capture's frames; never a shorter range.
    s = indexed.sequences()[0]
    m = indexed.motion(s.id)
    past, beyond = (s.frames + 10, s.frames + 20), (0, s.frames + 1)
    assert indexed.motion(s.id, frames=(None, s.frames)).frames == s.frames
    for frames in (past, beyond):
        with pytest.raises(motiondb.InvalidArgument, match=f"0:{s.frames}"):
            indexed.motion(s.id, frames=frames)
        with pytest.raises(motiondb.InvalidArgument, match=f"0:{s.frames}"):
            indexed.query(seq=s.id, frames=frames)
        with pytest.raises(motiondb.InvalidArgument, match=f"0:{s.frames}"):
            indexed.query(motion=m, frames=frames)
        with pytest.raises(motiondb.InvalidArgument, match=f"0:{s.frames}"):
            m.positions(frames=frames)


def test_verify_stat_remove(empty, captures):
    ids = empty.ingest(captures)
    report = empty.verify()
    assert report.ok and report.records > 8 and report.problems == []
    stat = empty.stat()
    assert stat["sequences"] == 8 and stat["frames"] > 0 and "frames" in stat["tables"]
    empty.remove(ids[0])
    assert len(empty.sequences()) == 7
    with pytest.raises(motiondb.NotFound):
        empty.remove(ids[0])


def test_a_motion_built_in_numpy(indexed):
    m = indexed.motion(2)
    joints = [motiondb.Joint(j.name, j.parent, j.offset, j.channels, j.end_site) for j in m.skeleton.joints]
    skeleton = motiondb.Skeleton(joints)
    values = np.array(m.channels, copy=True)
    built = motiondb.Motion(skeleton, values, fps=m.fps)
    assert built.frames == m.frames
    assert np.array_equal(built.channels, m.channels)
    built.channels[:, 1] += 10  # the array is the motion's own: lift the root 10 cm
    assert np.allclose(built.positions()[:, :, 1], m.positions()[:, :, 1] + 10)
    built.channels = values[:20]
    assert built.frames == 20
    with pytest.raises(motiondb.InvalidArgument):
        built.channels = np.zeros((5, 3), dtype=np.float32)
    with pytest.raises(motiondb.InvalidArgument):
        motiondb.Joint("x", -1, (0, 0, 0), ["Wrotation"])
