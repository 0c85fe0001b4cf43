"""The artifact store without Snakemake: atomic writes (also under SIGKILL), provenance
attributes, one-line errors for corrupted or incomplete files, and the determinism of the
computations the artifacts hold (fixed ARPACK start, worker processes).
"""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import h5py
import numpy as np
import pytest

import pcgau
from meshes import torus
from pcgau.errors import InputError
from pcgau.io import atomic, store
from pcgau.io.artifacts import read_basis, read_shape, write_shape

HINT = "; delete it or rerun snakemake with --forcerun "


def write_example(path, inputs=()):
    data = {
        "Phi": np.arange(600, dtype=np.float64).reshape(100, 6) / 7,
        "centers": np.arange(6, dtype=np.int64),
        "flags": np.array([True, False]),
        "n": np.int64(100),
        "D": np.linspace(0, 1, 50, dtype=np.float32),
    }
    store.write_artifact(path, data, {"q": 6, "sigma": 0.05, "normalize": True, "stage": "example"}, inputs)
    return data


def leftovers(folder):
    return sorted(p.name for p in folder.iterdir() if ".tmp-" in p.name)


def test_a_job_hashes_each_input_once_and_a_rewritten_one_again(tmp_path, monkeypatch):
    """Inside store.remember_digests (every workflow job), a file recorded as an input of several
    artifacts is read once; a file written again (in place or replaced) is read again; outside,
    every call reads the file."""
    import hashlib

    src = tmp_path / "geo.bin"
    src.write_bytes(b"a" * 5000)
    reads = []
    real_open = open
    monkeypatch.setattr(
        store, "open", lambda p, *a, **k: reads.append(os.fspath(p)) or real_open(p, *a, **k), raising=False
    )
    with store.remember_digests():
        first = [store.file_digest(src) for _ in range(3)]
        assert first == [hashlib.sha256(b"a" * 5000).hexdigest()] * 3 and len(reads) == 1
        time.sleep(0.05)  # a later clock tick: the file times are as coarse as the kernel's tick
        with real_open(src, "r+b") as fh:  # the same size, in place
            fh.write(b"b")
        assert store.file_digest(src) == hashlib.sha256(b"b" + b"a" * 4999).hexdigest()
        (tmp_path / "new.bin").write_bytes(b"c" * 5000)
        os.replace(tmp_path / "new.bin", src)  # replaced, as write_artifact does
        assert store.file_digest(src) == hashlib.sha256(b"c" * 5000).hexdigest() and len(reads) == 3
    store.file_digest(src), store.file_digest(src)
    assert len(reads) == 5


def test_round_trip_with_provenance(tmp_path):
    (tmp_path / "mesh.off").write_text("OFF\n")
    path = tmp_path / "out" / "a.h5"
    data = write_example(path, inputs=[tmp_path / "mesh.off"])
    got, params = store.read_artifact(path, required=("Phi", "centers"))
    assert sorted(got) == sorted(data)
    for name, value in data.items():
        assert got[name].dtype == np.asarray(value).dtype and np.array_equal(got[name], value)
    assert params == {"q": 6, "sigma": 0.05, "normalize": True, "stage": "example"}
    with h5py.File(path) as f:
        attrs = dict(f.attrs)
    assert attrs["pcgau_version"] == pcgau.__version__
    assert attrs["param.q"] == 6 and attrs["param.sigma"] == 0.05
    assert json.loads(attrs["inputs"]) == {str(tmp_path / "mesh.off"): store.file_digest(tmp_path / "mesh.off")}
    env = json.loads(attrs["environment"])
    assert env["numpy"] == np.__version__ and env["h5py"] == h5py.__version__ and "scipy" in env and "python" in env
    assert json.loads(attrs["datasets_sha256"]) == {n: store.array_digest(v) for n, v in data.items()}
    assert leftovers(path.parent) == []
    # the same content written twice gives the same bytes: no time, no host, no random name inside
    write_example(tmp_path / "b.h5", inputs=[tmp_path / "mesh.off"])
    assert (tmp_path / "b.h5").read_bytes() == path.read_bytes()


def test_compressed_artifacts_read_back_bit_for_bit_smaller_and_the_same_each_time(tmp_path):
    """The workflow's geodesics and bases are written with gzip and the byte
    shuffle: lossless (the same arrays and digests), smaller, and the same bytes on every write."""
    from pcgau.geometry.geodesics import geodesics_from

    V, F = torus(40, 30)
    data = {"D": geodesics_from(V, F, np.arange(0, len(V), 7), dtype=np.float32), "centers": np.arange(0, len(V), 7)}
    for name, compression in (("plain", None), ("gzip", "gzip"), ("again", "gzip")):
        store.write_artifact(tmp_path / f"{name}.h5", data, {"q": 172}, compression=compression)
        got, _ = store.read_artifact(tmp_path / f"{name}.h5", required=("D", "centers"))  # digests checked
        assert all(got[k].dtype == v.dtype and np.array_equal(got[k], v) for k, v in data.items())
    with h5py.File(tmp_path / "gzip.h5") as f:
        assert f["D"].compression == "gzip" and f["D"].shuffle and f["centers"].compression is None  # 172 values
    sizes = {name: (tmp_path / f"{name}.h5").stat().st_size for name in ("plain", "gzip")}
    assert sizes["gzip"] < 0.8 * sizes["plain"], sizes
    assert (tmp_path / "gzip.h5").read_bytes() == (tmp_path / "again.h5").read_bytes()


def test_the_version_is_read_without_importing_the_package(tmp_path, monkeypatch):
    """store.VERSION: the pyproject.toml of a source tree (this checkout's is pcgau.__version__),
    else the installed metadata, else "unknown"; the same without tomllib (Python 3.10)."""
    from importlib import metadata

    assert store.VERSION == pcgau.__version__ == store.package_version()
    (tmp_path / "pyproject.toml").write_text(
        '[build-system]\nrequires = ["x"]\n\n[project]\nname = "pcgau"\nversion = "9.8.7"\n'
        'dependencies = ["numpy"]\n\n[tool.x]\nversion = "0"\n'
    )
    assert store.package_version(tmp_path) == "9.8.7"
    monkeypatch.setattr(store, "tomllib", None)
    assert store.package_version(tmp_path) == "9.8.7"
    other = tmp_path / "other"
    other.mkdir()
    (other / "pyproject.toml").write_text('[project]\nname = "notpcgau"\nversion = "1.0"\n')
    monkeypatch.setattr(metadata, "version", lambda name: {"pcgau": "1.2.3"}[name])
    assert store.package_version(other) == "1.2.3" and store.package_version(tmp_path / "none") == "1.2.3"

    def missing(name):
        raise metadata.PackageNotFoundError(name)

    monkeypatch.setattr(metadata, "version", missing)
    assert store.package_version(other) == "unknown"


def test_inspect_prints_parameters_version_inputs_and_integrity(tmp_path, capsys):
    from pcgau.cli import main

    (tmp_path / "mesh.off").write_text("OFF\n")
    path = tmp_path / "a.h5"
    write_example(path, inputs=[tmp_path / "mesh.off"])
    assert main(["inspect", str(path)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == str(path) and "  Phi  (100, 6)  float64" in lines
    assert f"  pcgau_version = {pcgau.__version__}" in lines and "  param.sigma = 0.05" in lines
    assert any(ln.startswith("  params = ") and '"q": 6' in ln for ln in lines)
    assert any(ln.startswith("  inputs = ") and store.file_digest(tmp_path / "mesh.off") in ln for ln in lines)
    assert any(ln.startswith("  environment = ") and np.__version__ in ln for ln in lines)
    assert lines[-1] == "integrity: every dataset matches its stored SHA-256"


def test_a_failed_write_keeps_the_previous_file_and_leaves_no_temporary(tmp_path):
    path = tmp_path / "a.h5"
    write_example(path)
    before = path.read_bytes()
    with pytest.raises(TypeError):
        store.write_artifact(path, {"ok": np.zeros(3), "bad": np.array([{"a": 1}], dtype=object)})
    assert path.read_bytes() == before and leftovers(tmp_path) == []


def test_a_full_disk_is_one_line_and_keeps_the_previous_file(tmp_path, monkeypatch):
    import errno

    path = tmp_path / "a.h5"
    write_example(path)
    before = path.read_bytes()

    class FullDisk(h5py.File):
        def create_dataset(self, *args, **kwargs):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(store.h5py, "File", FullDisk)
    with pytest.raises(InputError) as exc:
        write_example(path)
    assert (
        str(exc.value)
        == f"{path}: cannot write (No space left on device); the file previously there, if any, is unchanged"
    )
    assert path.read_bytes() == before and leftovers(tmp_path) == []
    with pytest.raises(InputError, match="cannot write"):
        store.write_artifact(tmp_path, {"x": np.zeros(2)})  # a folder is in the way


@pytest.mark.slow
def test_sigkill_while_writing_leaves_the_previous_file_whole(tmp_path):
    """A writer killed in the middle of an artifact: the final name still holds the previous,
    complete version; the temporary file it left is removed by the next write of that path."""
    path = tmp_path / "a.h5"
    write_example(path)
    before = path.read_bytes()
    writer = textwrap.dedent(f"""
        import numpy as np
        from pcgau.io.store import write_artifact
        write_artifact({str(path)!r}, {{f"d{{i}}": np.full(2000, i) for i in range(100000)}})
    """)
    proc = subprocess.Popen([sys.executable, "-c", writer])
    try:
        deadline = time.monotonic() + 120
        while not leftovers(tmp_path) and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.01)
        time.sleep(0.3)  # well inside the write (100000 datasets take seconds)
        assert proc.poll() is None and leftovers(tmp_path), "the writer finished before it could be killed"
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.kill()
        proc.wait()
    stale = leftovers(tmp_path)
    assert len(stale) == 1 and stale[0].startswith(".a.tmp-") and stale[0].endswith(".h5")
    assert path.read_bytes() == before
    store.read_artifact(path, required=("Phi",))
    (tmp_path / ".other.tmp-0123abcd.h5").write_bytes(b"")  # another target's file, maybe being written
    write_example(path)
    assert leftovers(tmp_path) == [".other.tmp-0123abcd.h5"]


def _truncate(path):
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


def _garbage(path):
    path.write_bytes(np.random.default_rng(0).bytes(path.stat().st_size))


def _empty(path):
    path.write_bytes(b"")


def _text(path):
    path.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")


def _flip(path):
    with h5py.File(path, "r") as f:
        offset = f["Phi"].id.get_offset()
    raw = bytearray(path.read_bytes())
    raw[offset + 8 * 100 + 3] ^= 0x01
    path.write_bytes(bytes(raw))


def _delete_dataset(path):
    with h5py.File(path, "a") as f:
        del f["centers"]


@pytest.mark.parametrize(
    "damage, problem",
    [
        (_truncate, "unreadable or corrupted HDF5 artifact (cannot open as HDF5: truncated file"),
        (_garbage, "unreadable or corrupted HDF5 artifact (cannot open as HDF5: file signature not found)"),
        (_empty, "unreadable or corrupted HDF5 artifact (cannot open as HDF5: file signature not found)"),
        (_text, "unreadable or corrupted HDF5 artifact (cannot open as HDF5: file signature not found)"),
        (_flip, "corrupted artifact: data of dataset(s) Phi differ from the digests stored when it was written"),
        (_delete_dataset, "corrupted artifact: dataset(s) centers written with it are missing"),
    ],
)
def test_a_corrupted_artifact_is_one_line_naming_it_and_how_to_rebuild_it(tmp_path, damage, problem):
    path = tmp_path / "results" / "a.h5"
    write_example(path)
    damage(path)
    for read in (lambda: store.read_artifact(path), lambda: store.read_artifact(path, required=("Phi",))):
        with pytest.raises(InputError) as exc:
            read()
        msg = str(exc.value)
        assert "\n" not in msg and msg.startswith(f"{path}: {problem}"), msg
        assert msg.endswith(HINT + str(path)), msg


def test_a_missing_dataset_is_reported_as_incomplete(tmp_path):
    path = tmp_path / "a.h5"
    write_example(path)
    with pytest.raises(InputError) as exc:
        store.read_artifact(path, required=("Phi", "evals"))
    assert str(exc.value) == f"{path}: incomplete artifact: lacks dataset(s) evals{HINT}{path}"
    with pytest.raises(InputError) as exc:
        read_shape(path)  # the typed views check their datasets too
    assert "incomplete artifact: lacks dataset(s) V, F, mass" in str(exc.value)
    with pytest.raises(InputError, match="no such artifact"):
        store.read_artifact(tmp_path / "none.h5")


def test_typed_views_and_inspect_report_corruption(tmp_path, capsys):
    from pcgau.cli import main
    from pcgau.geometry.shape import Shape

    V, F = torus()
    shape = Shape("x", V, F, pcgau.massmatrix(V, F), pcgau.cotmatrix(V, F))
    write_shape(tmp_path / "shape.h5", shape)
    assert read_shape(tmp_path / "shape.h5").n == shape.n
    store.write_artifact(tmp_path / "basis.h5", {"Phi": np.ones((shape.n, 3))})
    _truncate(tmp_path / "shape.h5")
    _flip(tmp_path / "basis.h5")
    with pytest.raises(InputError, match="truncated file"):
        read_shape(tmp_path / "shape.h5")
    with pytest.raises(InputError, match="data of dataset.s. Phi differ"):
        read_basis(tmp_path / "basis.h5")
    assert main(["inspect", str(tmp_path / "shape.h5")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(
        f"pcgau: error: {tmp_path / 'shape.h5'}: unreadable or corrupted HDF5 artifact"
    )
    assert main(["inspect", str(tmp_path / "basis.h5")]) == 0  # opens: shown, with the problem
    assert (
        capsys.readouterr()
        .out.splitlines()[-1]
        .startswith("integrity: corrupted artifact: data of dataset(s) Phi differ")
    )


def test_atomic_path_and_atomic_dir(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    target = tmp_path / "fig.png"
    with atomic.atomic_path(target) as tmp:
        assert tmp.endswith(".png") and os.path.dirname(tmp) == str(tmp_path)
        fig = plt.figure()
        fig.savefig(tmp)  # matplotlib picks the format from the extension
        plt.close(fig)
        assert not target.exists()
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and leftovers(tmp_path) == []
    with pytest.raises(RuntimeError):
        with atomic.atomic_path(tmp_path / "t.csv") as tmp:
            open(tmp, "w").write("a,b\n1,")
            raise RuntimeError("killed half-way")
    assert not (tmp_path / "t.csv").exists() and leftovers(tmp_path) == []

    out = tmp_path / "tables"
    out.mkdir()
    with atomic.atomic_dir(out, "tables") as tmp:
        for name in ("a.csv", "a.md"):
            open(os.path.join(tmp, name), "w").write(name)
        assert os.listdir(out) == [os.path.basename(tmp)]
    assert sorted(os.listdir(out)) == ["a.csv", "a.md"]
    with pytest.raises(RuntimeError):
        with atomic.atomic_dir(out, "tables") as tmp:
            open(os.path.join(tmp, "b.csv"), "w").write("x")
            raise RuntimeError
    assert sorted(os.listdir(out)) == ["a.csv", "a.md"]
    os.mkdir(out / ".tables.tmp-deadbeef")  # left by a killed writer: removed by the next one
    with atomic.atomic_dir(out, "tables"):
        pass
    assert sorted(os.listdir(out)) == ["a.csv", "a.md"]


# ----- determinism of what the artifacts hold --------------------------------------------------


def test_lb_basis_by_lanczos_is_bitwise_repeatable():
    """Meshes above 1500 vertices use ARPACK (eigsh), whose random start vector is fixed."""
    V, F = torus(60, 30)
    assert V.shape[0] > 1500
    A, S = pcgau.massmatrix(V, F), pcgau.cotmatrix(V, F)
    e1, P1 = pcgau.lb_basis(V, F, 12, A, S)
    e2, P2 = pcgau.lb_basis(V, F, 12, A, S)
    assert e1.tobytes() == e2.tobytes() and P1.tobytes() == P2.tobytes()


def test_geodesics_do_not_depend_on_the_number_of_worker_processes():
    V, F = torus()
    sources = np.arange(0, V.shape[0], 3)
    one = pcgau.geodesics_from(V, F, sources, dtype=np.float32, workers=1)
    two = pcgau.geodesics_from(V, F, sources, dtype=np.float32, workers=2)
    assert one.tobytes() == two.tobytes()


def test_pcgau_with_another_blas_thread_count_agrees_to_rounding():
    """The one documented exception to bitwise determinism: OpenBLAS splits the Gram product
    differently for another thread count (a job's threads are capped by ``--cores``), which
    moves the last bits of the atoms. Runs with the same ``--cores`` are bitwise identical."""
    threadpoolctl = pytest.importorskip("threadpoolctl")
    V, F = torus(60, 30)
    A = pcgau.massmatrix(V, F)
    atoms = []
    for threads in (1, 2):
        with threadpoolctl.threadpool_limits(threads, "blas"):
            atoms.append(pcgau.pc_gau_basis(V, F, A, q=300, k=30, workers=1))
    assert np.allclose(atoms[0], atoms[1], rtol=0, atol=1e-12)
