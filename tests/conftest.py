"""Shared fixtures: where the real meshes are, and small generated meshes.

Tests that need the real meshes read ``PCGAU_DATA`` (default ``../shared/data`` beside the
repository). They skip when it is missing, except when ``PCGAU_REQUIRE_DATA=1`` (CI), where
a missing folder fails them.
"""

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent


def find_data_dir():
    """The real-data folder, or None."""
    path = Path(os.environ.get("PCGAU_DATA", REPO.parent / "shared" / "data"))
    if not path.is_absolute():
        path = (REPO / path).resolve()
    return path if (path / "faust").is_dir() else None


@pytest.fixture(scope="session")
def data_dir():
    path = find_data_dir()
    if path is None:
        msg = f"real meshes not found (PCGAU_DATA={os.environ.get('PCGAU_DATA', '../shared/data')})"
        if os.environ.get("PCGAU_REQUIRE_DATA") == "1":
            pytest.fail(msg + " and PCGAU_REQUIRE_DATA=1")
        pytest.skip(msg)
    return path


@pytest.fixture(scope="session")
def real(data_dir):
    """The :mod:`realdata` cache, pointed at the data folder."""
    import realdata

    realdata.set_root(data_dir)
    return realdata
