"""Fixtures for the motiondb module's tests: synthetic captures made by the
motiondb CLI (`motiondb synth`, the project's own generator), databases of
them. ctest sets PYTHONPATH to the built module and MOTIONDB_CLI to the CLI."""
import os
import subprocess

import pytest

import motiondb

CAPTURES = 8  # one of each synthetic class


def _cli():
    cli = os.environ.get("MOTIONDB_CLI")
    if not cli:
        pytest.fail("MOTIONDB_CLI is not set (run the tests through ctest)")
    return cli


@pytest.fixture(scope="session")
def captures(tmp_path_factory):
    """A folder of synthetic BVH captures (4-10 s each) and its labels.tsv."""
    folder = tmp_path_factory.mktemp("captures")
    subprocess.run([_cli(), "synth", str(folder), "--count", str(CAPTURES), "--seed", "5"],
                   check=True, capture_output=True)
    return folder


@pytest.fixture(scope="session")
def indexed(captures, tmp_path_factory):
    """A database of the captures, indexed; tests only read it."""
    path = tmp_path_factory.mktemp("indexed") / "db"
    with motiondb.open(path, create=True) as db:
        db.ingest([captures], labels=captures / "labels.tsv", tags={"studio": "synth"})
        db.build_index()
    db = motiondb.open(path, read_only=True)
    yield db
    db.close()


@pytest.fixture
def empty(tmp_path):
    with motiondb.open(tmp_path / "db", create=True) as db:
        yield db
