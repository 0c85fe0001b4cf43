"""Shared fixtures: where the real meshes are, small generated meshes, and the in-process
command line (``cli``). Shared helpers are modules beside this file: :mod:`harness` (running
Snakemake and the command line, checking their outputs), :mod:`meshes`, :mod:`realdata`,
:mod:`browser`.

Tests that need the real meshes read ``PCGAU_DATA`` (default ``../shared/data`` beside the
repository). They skip when it is missing, except when ``PCGAU_REQUIRE_DATA=1`` (CI), where
a missing folder fails them. The same holds for the tests in headless Chromium (the
``chromium`` fixture, :mod:`browser`) when the ``chromium`` executable is missing.

``python -m pytest -q -n auto --dist loadfile -m "not slow"`` is the everyday subset (in under two minutes on 2 cores).
A test is ``slow`` when it is marked so, or when it uses the real meshes or a fixture that runs the
whole workflow (``SLOW_FIXTURES``): CI runs them all.
"""

import os
import sys
from pathlib import Path

# Under pytest-xdist (``-n 2``) two workers share the cores: one BLAS thread each, or
# OpenBLAS's spinning threads fight over the cores and everything slows down many times.
# Set before numpy is imported; workflow jobs get their threads from Snakemake as always.
if os.environ.get("PYTEST_XDIST_WORKER"):
    if "numpy" in sys.modules:
        raise RuntimeError("numpy was imported before tests/conftest.py could limit the BLAS threads")
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = "1"

import pytest  # noqa: E402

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


@pytest.fixture(scope="session")
def chromium():
    """A headless Chromium (:class:`browser.Chromium`), one per test process; open pages with
    ``chromium.open(url)`` and close them."""
    import browser

    if browser.find_chromium() is None:
        msg = "chromium not found (apt-get install chromium, or set PCGAU_CHROMIUM)"
        if os.environ.get("PCGAU_REQUIRE_DATA") == "1":
            pytest.fail(msg + " and PCGAU_REQUIRE_DATA=1")
        pytest.skip(msg)
    with browser.Chromium() as b:
        yield b


@pytest.fixture
def pair(tmp_path):
    """Paths of a 500-vertex torus and a deformed copy with the same connectivity
    (:func:`harness.write_pair`)."""
    from harness import write_pair

    return write_pair(tmp_path)


@pytest.fixture
def cli(capsys):
    """Run ``pcgau.cli.main(argv)`` in-process: returns (exit code, stdout, stderr)."""
    from pcgau.cli import main

    def run(*argv):
        code = main([str(a) for a in argv])
        out, err = capsys.readouterr()
        return code, out, err

    return run


@pytest.fixture(scope="module")
def torus_centres(tmp_path_factory):
    """``(shape, D, centres)``: a small torus as a :class:`pcgau.geometry.shape.Shape`, 100 centres by
    farthest point sampling and the (n, 100) float32 geodesics from them (the inputs of the
    bases built on PC-GAU)."""
    import numpy as np

    from meshes import torus, write_off
    from pcgau.geometry.geodesics import geodesics_from
    from pcgau.geometry.sampling import sample_vertices
    from pcgau.geometry.shape import load_shape

    V, F = torus()
    S = load_shape(write_off(tmp_path_factory.mktemp("torus") / "t.off", V, F))
    centers = sample_vertices(S.V, S.F, 100, "euclidean", 0)
    return S, geodesics_from(S.V, S.F, centers, dtype=np.float32), centers


# fixtures that read the real meshes, run Snakemake end to end (tens of seconds to minutes) or
# start Chromium (a page with plotly's bundle takes 5 to 20 s to load on its CPU renderer)
SLOW_FIXTURES = {"data_dir", "real", "tiny_run", "clean", "resumed", "runs", "folder", "chromium"}


def pytest_collection_modifyitems(config, items):
    for item in items:
        if SLOW_FIXTURES & set(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.slow)
