"""Bad input ends with exit code 2, one line ``pcgau: error: <what>: <problem>`` and no output.

Every bad file is generated in ``tmp_path`` from a 500-vertex grid torus (see ``test_cli``).
Most cases run :func:`pcgau.cli.main` in-process; ``test_subprocess_...`` runs a few through
``python -m pcgau.cli`` to prove that the real process prints no traceback.
"""

import os

import h5py
import numpy as np
import pytest

from meshes import torus, write_ints, write_off
from test_cli import FAST_BASIS, cli, pair, run_subprocess  # noqa: F401 (fixtures)

N_VERTS = 500


def check_error(result, what, problem):
    """Exit code 2, nothing on stdout, and stderr ending with the one error line naming
    ``what`` and containing ``problem``."""
    code, out, err = result
    assert code == 2, err
    assert out == ""
    lines = err.strip().splitlines()
    assert lines[-1].startswith(f"pcgau: error: {what}: "), lines[-1]
    assert problem in lines[-1], lines[-1]
    assert sum(line.startswith("pcgau: error:") for line in lines) == 1 and "Traceback" not in err


def basis_args(mesh, out, *extra):
    return ["basis", mesh, *FAST_BASIS, *extra, "-o", out]


def write_ply(path, V, F):
    with open(path, "w") as fh:
        fh.write(f"ply\nformat ascii 1.0\nelement vertex {len(V)}\nproperty float x\nproperty float y\n"
                 f"property float z\nelement face {len(F)}\nproperty list uchar int vertex_indices\nend_header\n")
        np.savetxt(fh, V)
        np.savetxt(fh, np.column_stack([np.full(len(F), 3), F]), fmt="%d")
    return path


def write_obj(path, V, F):
    with open(path, "w") as fh:
        np.savetxt(fh, V, fmt="v %.17g %.17g %.17g")
        np.savetxt(fh, F + 1, fmt="f %d %d %d")
    return path


@pytest.fixture
def out(tmp_path):
    """An output path that must not exist after a failed run."""
    path = tmp_path / "out" / "result.h5"
    yield path
    assert not path.exists()
    assert not path.parent.exists() or os.listdir(path.parent) == []


# --- mesh files -----------------------------------------------------------------------------

def test_missing_mesh(cli, tmp_path, out):
    mesh = tmp_path / "nope.off"
    check_error(cli(*basis_args(mesh, out)), mesh, "no such file")


def test_directory_instead_of_mesh(cli, tmp_path, out):
    check_error(cli(*basis_args(tmp_path, out)), tmp_path, "is a directory, not a mesh file")


def test_unreadable_mesh(cli, tmp_path, out, monkeypatch):
    mesh = write_off(tmp_path / "locked.off", *torus())
    mesh.chmod(0)
    if os.geteuid() == 0:  # root reads any file: give the answer a normal user would get
        access = os.access
        monkeypatch.setattr(os, "access", lambda p, mode: os.fspath(p) != os.fspath(mesh) and access(p, mode))
    check_error(cli(*basis_args(mesh, out)), mesh, "cannot read (permission denied)")


def test_empty_mesh(cli, tmp_path, out):
    mesh = tmp_path / "empty.off"
    mesh.touch()
    check_error(cli(*basis_args(mesh, out)), mesh, "empty file")


@pytest.mark.parametrize("ext, problem", [(".off", "cannot read mesh"), (".ply", "cannot read mesh"),
                                          (".mat", "cannot read MATLAB file")])
def test_binary_garbage(cli, tmp_path, out, ext, problem):
    mesh = tmp_path / f"garbage{ext}"
    mesh.write_bytes(np.random.default_rng(0).bytes(4096))
    check_error(cli(*basis_args(mesh, out)), mesh, problem)


@pytest.mark.parametrize("writer", [write_off, write_ply, write_obj])
@pytest.mark.parametrize("value", [np.nan, np.inf])
def test_nan_or_infinite_coordinates(cli, tmp_path, out, writer, value):
    V, F = torus()
    V[7, 1] = value
    mesh = writer(tmp_path / f"bad.{writer.__name__[-3:]}", V, F)
    check_error(cli(*basis_args(mesh, out)), mesh, f"1 of {N_VERTS} vertices have NaN or infinite coordinates")


def test_faces_indexing_missing_vertices(cli, tmp_path, out):
    V, F = torus()
    F[3, 2] = N_VERTS + 7
    mesh = write_off(tmp_path / "holes.off", V, F)
    check_error(cli(*basis_args(mesh, out)), mesh, f"faces index vertices outside 0..{N_VERTS - 1}")


def test_zero_area_triangles(cli, tmp_path, out):
    V, F = torus()
    V[1] = V[0]  # collapse an edge: the two triangles on it have zero area
    mesh = write_off(tmp_path / "flat.off", V, F)
    check_error(cli(*basis_args(mesh, out)), mesh, "2 degenerate (zero-area) triangles")


def test_non_manifold_edge(cli, tmp_path, out):
    V, F = torus()
    fin = V[F[0, :2]].mean(0) + [0, 0, 1.0]  # a third triangle on the edge of face 0
    mesh = write_off(tmp_path / "fin.off", np.vstack([V, fin]), np.vstack([F, [F[0, 0], F[0, 1], N_VERTS]]))
    check_error(cli(*basis_args(mesh, out)), mesh, "1 non-manifold edges (shared by more than two triangles)")


def test_disconnected_mesh_fails_unless_largest_component(cli, tmp_path, out):
    V, F = torus()
    V2, F2 = torus(10, 8)
    mesh = write_off(tmp_path / "two.off", np.vstack([V, V2 + [5.0, 0, 0]]), np.vstack([F, F2 + N_VERTS]))
    check_error(cli(*basis_args(mesh, out)), mesh, "mesh is disconnected (2 components of 500, 80 vertices)")

    good = out.with_name("largest.h5")
    code, stdout, _ = cli(*basis_args(mesh, good, "--largest-component"))
    assert code == 0 and f"n={N_VERTS}" in stdout
    with h5py.File(good) as f:
        assert f["phi"].shape == (N_VERTS, 20)
        assert np.array_equal(f["kept"][()], np.arange(N_VERTS))
    good.unlink()


def test_valid_quad_mesh_is_not_mistaken_for_dropped_faces(cli, tmp_path):
    """OFF declares 500 quads; pymeshlab triangulates them into 1000 triangles."""
    V, _ = torus()
    nu, nv = 25, 20
    i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    Q = np.stack([i * nv + j, (i + 1) % nu * nv + j, (i + 1) % nu * nv + (j + 1) % nv, i * nv + (j + 1) % nv], -1)
    mesh = tmp_path / "quads.off"
    with open(mesh, "w") as fh:
        fh.write(f"OFF\n{len(V)} {nu * nv} 0\n")
        np.savetxt(fh, V)
        np.savetxt(fh, np.column_stack([np.full(nu * nv, 4), Q.reshape(-1, 4)]), fmt="%d")
    code, stdout, _ = cli(*basis_args(mesh, tmp_path / "quads.h5"))
    assert code == 0 and f"n={N_VERTS}" in stdout


# --- basis parameters -----------------------------------------------------------------------

def test_q_larger_than_n(cli, pair, out):
    check_error(cli("basis", pair[0], "--q", "600", "--k", "20", "-o", out), "q",
                f"q=600 exceeds the number of vertices of {pair[0]} ({N_VERTS})")


def test_k_larger_than_q(cli, pair, out):
    check_error(cli("basis", pair[0], "--q", "50", "--k", "60", "-o", out), "k",
                "k=60 exceeds q, the number of Gaussians (50)")


def test_lb_k_larger_than_n(cli, pair, out):
    check_error(cli("basis", pair[0], "--kind", "lb", "--k", "500", "-o", out), "k",
                f"k=500 exceeds the number of vertices of {pair[0]} minus one ({N_VERTS - 1})")


@pytest.mark.parametrize("sigma", ["0", "-0.05", "nan"])
def test_sigma_not_positive(cli, pair, out, sigma):
    check_error(cli(*basis_args(pair[0], out, "--sigma", sigma)), "sigma", "must be positive and finite")


def test_q_not_positive(cli, pair, out):
    check_error(cli("basis", pair[0], "--q", "0", "--k", "20", "-o", out), "q", "must be a positive integer, got 0")


# --- match: correspondences and landmarks ---------------------------------------------------

def match_args(pair, *extra, method="gt"):
    return ["match", *pair, "--method", method, *FAST_BASIS, *extra]


@pytest.fixture
def map_out(tmp_path):
    """A map path that must not exist after a failed run."""
    path = tmp_path / "map.txt"
    yield path
    assert not path.exists()


def test_gt_without_correspondence(cli, pair, map_out):
    check_error(cli(*match_args(pair, "-o", map_out)), "method", "gt needs a ground-truth correspondence")


@pytest.mark.parametrize("landmarks, problem", [("0,600", "[600]"), ("-1,3", "[-1]")])
def test_identity_landmarks_out_of_range(cli, pair, map_out, landmarks, problem):
    check_error(cli(*match_args(pair, "--correspondence", "identity", "identity", f"--landmarks={landmarks}",
                                "-o", map_out)),
                "landmarks", f"vertex ids out of range or without correspondence: {problem}")


def test_vts_landmarks_out_of_range(cli, pair, tmp_path, map_out):
    vts = [write_ints(tmp_path / f"{n}.vts", np.arange(1, 101)) for n in ("src", "tgt")]
    check_error(cli(*match_args(pair, "--correspondence", *vts, "--landmarks", "5,100", "-o", map_out)),
                "landmarks", "vts rows must be in 0..99, got 5..100")


def test_landmarks_without_correspondence(cli, pair, map_out):
    check_error(cli(*match_args(pair, "--landmarks", "1,2", "-o", map_out, method="no17")),
                "landmarks", "landmarks index the correspondence")


def test_vts_files_of_different_lengths(cli, pair, tmp_path, map_out):
    a = write_ints(tmp_path / "src.vts", np.arange(1, 101))
    b = write_ints(tmp_path / "tgt.vts", np.arange(1, 100))
    check_error(cli(*match_args(pair, "--correspondence", a, b, "-o", map_out)), b,
                f"has 99 rows but {a} has 100")


@pytest.mark.parametrize("bad", [0, N_VERTS + 1])
def test_vts_index_out_of_range(cli, pair, tmp_path, map_out, bad):
    a = write_ints(tmp_path / "src.vts", np.arange(1, 101))
    b = write_ints(tmp_path / "tgt.vts", np.r_[np.arange(1, 100), bad])
    check_error(cli(*match_args(pair, "--correspondence", a, b, "-o", map_out)), b,
                f"vts indices must be 1-based vertex ids in 1..{N_VERTS}")


def test_map_file_of_wrong_length(cli, pair, tmp_path, map_out):
    m = write_ints(tmp_path / "gt.map", np.arange(N_VERTS - 1))
    check_error(cli(*match_args(pair, "--correspondence", "map", m, "-o", map_out)), m,
                f"map has {N_VERTS - 1} entries but the target mesh has {N_VERTS} vertices")


@pytest.mark.parametrize("bad", [-1, N_VERTS])
def test_map_index_out_of_range(cli, pair, tmp_path, map_out, bad):
    m = write_ints(tmp_path / "gt.map", np.r_[np.arange(N_VERTS - 1), bad])
    check_error(cli(*match_args(pair, "--correspondence", "map", m, "-o", map_out)), m,
                f"map indices must be 0-based source vertex ids in 0..{N_VERTS - 1}")


@pytest.mark.parametrize("content, problem", [(b"1\n2\nthree\n", "expected integers only"),
                                              (b"1\n2.5\n", "expected integers only"),
                                              (b"\x80\xff\x00garbage", "not a text file of integers")])
def test_map_file_not_integers(cli, pair, tmp_path, map_out, content, problem):
    m = tmp_path / "gt.map"
    m.write_bytes(content)
    check_error(cli(*match_args(pair, "--correspondence", "map", m, "-o", map_out)), m, problem)


def test_missing_correspondence_file(cli, pair, tmp_path, map_out):
    m = tmp_path / "none.map"
    check_error(cli(*match_args(pair, "--correspondence", "map", m, "-o", map_out)), m, "cannot read")


def test_unsupported_correspondence_specs(cli, pair, tmp_path, map_out):
    check_error(cli(*match_args(pair, "--correspondence", "identity", tmp_path / "t.vts", "-o", map_out)),
                "correspondence", "unsupported pair of specs")


def test_identity_between_different_vertex_counts(cli, pair, tmp_path, map_out):
    small = write_off(tmp_path / "small.off", *torus(20, 15))
    check_error(cli("match", pair[0], small, "--method", "gt", *FAST_BASIS, "--correspondence", "identity",
                    "identity", "-o", map_out),
                "identity", "identity correspondence needs equal vertex counts (source 500, target 300)")


def test_q_larger_than_the_smaller_mesh(cli, pair, tmp_path, map_out):
    small = write_off(tmp_path / "small.off", *torus(20, 15))
    check_error(cli("match", pair[0], small, "--method", "no17", "--q", "400", "--k", "20", "-o", map_out), "q",
                f"q=400 exceeds the number of vertices of {small} (300)")


def test_k0_larger_than_k(cli, pair, map_out):
    check_error(cli(*match_args(pair, "--k0", "30", "-o", map_out, method="zoomout")), "k0", "k0=30 exceeds k (20)")


def test_too_many_lb_descriptors(cli, pair, map_out):
    check_error(cli(*match_args(pair, "--lb-descriptors", "600", "-o", map_out, method="no17")), "lb-descriptors",
                f"lb-descriptors=600 exceeds the number of vertices of {pair[0]} minus one ({N_VERTS - 1})")


def test_unwritable_map_leaves_nothing_behind(cli, pair, tmp_path):
    target = tmp_path / "taken"
    target.mkdir()
    check_error(cli(*match_args(pair, "--correspondence", "identity", "identity", "-o", target)), target,
                "cannot write")
    assert not list(tmp_path.glob(".*tmp")) and os.listdir(target) == []


# --- inspect and usage ----------------------------------------------------------------------

def test_inspect_missing_or_not_hdf5(cli, pair, tmp_path):
    check_error(cli("inspect", tmp_path / "none.h5"), tmp_path / "none.h5", "no such file")
    check_error(cli("inspect", pair[0]), pair[0], "unreadable or corrupted HDF5 artifact")


@pytest.mark.parametrize("argv, what, problem", [
    (["basis", "m.off", "--q", "many", "-o", "x.h5"], "--q", "invalid int value: 'many'"),
    (["basis", "m.off", "--kind", "fourier", "-o", "x.h5"], "--kind", "invalid choice: 'fourier'"),
    (["match", "a.off", "b.off", "--method", "gt", "--landmarks", "1;2"], "--landmarks",
     "expected comma-separated integers"),
])
def test_usage_errors(cli, argv, what, problem):
    check_error(cli(*argv), what, problem)


def test_missing_required_arguments(cli):
    code, out, err = cli("basis", "m.off")
    assert code == 2 and out == ""
    assert err.strip() == "pcgau: error: the following arguments are required: -o/--output (see pcgau basis --help)"


@pytest.mark.parametrize("case", ["missing", "nan", "usage"])
def test_subprocess_prints_one_line_and_no_traceback(tmp_path, case):
    V, F = torus()
    V[0, 0] = np.nan
    mesh = {"missing": tmp_path / "none.off", "nan": write_off(tmp_path / "nan.off", V, F),
            "usage": tmp_path / "none.off"}[case]
    extra = ["--sigma", "wide"] if case == "usage" else []
    proc = run_subprocess("basis", mesh, *extra, "-o", tmp_path / "out.h5")
    expected = {"missing": f"pcgau: error: {mesh}: no such file",
                "nan": f"pcgau: error: {mesh}: 1 of {N_VERTS} vertices have NaN or infinite coordinates",
                "usage": "pcgau: error: --sigma: invalid float value: 'wide' (see pcgau basis --help)"}[case]
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert proc.stderr.strip().splitlines()[-1] == expected
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "out.h5").exists()
