"""export and read/write: BVH stays exact, glTF keeps the world positions."""
import numpy as np
import pytest

import motiondb


@pytest.mark.parametrize("suffix", [".bvh", ".glb", ".gltf"])
def test_export_a_frame_range(indexed, tmp_path, suffix):
    s = indexed.sequences()[1]
    out = tmp_path / ("clip" + suffix)
    indexed.export(s.name, out, frames=(10, 70))
    back = motiondb.read(out)
    assert back.frames == 60
    original = indexed.positions(s.name, frames=(10, 70))
    if suffix == ".bvh":
        assert np.array_equal(back.channels, indexed.motion(s.name, frames=(10, 70)).channels)
        assert back.source == "bvh"
    else:
        assert back.source == "gltf"  # centimetres written as metres
        assert np.abs(back.positions() - original * 0.01).max() < 1e-5


def test_export_scale_and_format(indexed, tmp_path):
    out = tmp_path / "raw.bin"
    indexed.export(2, out, format="glb", scale=1.0)
    assert out.read_bytes()[:4] == b"glTF"
    with pytest.raises(motiondb.InvalidArgument):
        indexed.export(2, tmp_path / "x.fbx")


def test_write_a_motion(indexed, tmp_path):
    m = indexed.motion(3)
    motiondb.write(m, tmp_path / "m.bvh", frames=(0, 5))
    assert motiondb.read(tmp_path / "m.bvh").frames == 5
