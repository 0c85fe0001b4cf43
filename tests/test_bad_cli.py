"""Bad input to the ``pcgau`` command line ends with exit code 2, one line
``pcgau: error: <what>: <problem>`` and no output.

Every bad file is generated in ``tmp_path`` from a 500-vertex grid torus (:mod:`meshes`). Most
cases run :func:`pcgau.cli.main` in-process (the ``cli`` fixture); ``test_subprocess_...`` runs a
few through ``python -m pcgau.cli`` to prove that the real process prints no traceback. The same
bad meshes through the library are in ``test_bad_library.py``; the workflow's checks of
correspondences and configs (by ``pcgau.workflow.make_plan`` and through Snakemake) in
``test_bad_workflow.py``.
"""

import os

import h5py
import numpy as np
import pytest

from harness import FAST_BASIS, run_pcgau, warning_lines
from meshes import (
    BAD_MESHES,
    N_VERTS,
    ODD_MESHES,
    PROBLEMS,
    WARNINGS,
    torus,
    torus_renumbered,
    torus_with_hole,
    write_bad_mesh,
    write_ints,
    write_obj,
    write_odd_mesh,
    write_off,
    write_ply,
)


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


def check_one_warning(stderr, mesh, text):
    """``stderr`` holds exactly one warning, the line ``pcgau: warning: <mesh>: <text>``, and no
    Python warning (``...py:NN: MeshWarning: ...`` and its source line)."""
    assert warning_lines(stderr) == [f"pcgau: warning: {mesh}: {text}"], stderr
    assert "MeshWarning" not in stderr and "Traceback" not in stderr


def basis_args(mesh, out, *extra):
    return ["basis", mesh, *FAST_BASIS, *extra, "-o", out]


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


def test_a_directory_as_output_is_refused_before_any_work(cli, pair, tmp_path, monkeypatch):
    """``-o`` naming a directory: one line, before any basis is computed (a long run would
    otherwise fail at its very end)."""
    from pcgau import cli as cli_module

    folder = tmp_path / "maps"
    folder.mkdir()
    monkeypatch.setattr(cli_module, "compute_basis", lambda *a, **k: pytest.fail("computed a basis"))
    check_error(cli(*basis_args(pair[0], folder)), folder, "is a directory; -o takes a file name")
    check_error(cli(*match_args(pair, "--correspondence", "identity", "identity", "-o", folder)), folder,
                "is a directory; -o takes a file name")  # fmt: skip
    assert list(folder.iterdir()) == []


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


@pytest.mark.parametrize(
    "ext, problem", [(".off", "cannot read mesh"), (".ply", "cannot read mesh"), (".mat", "cannot read MATLAB file")]
)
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
    check_error(cli(*basis_args(mesh, out)), mesh, f"NaN or infinite coordinates at 1 of {N_VERTS} vertices")


def test_faces_indexing_missing_vertices(cli, tmp_path, out):
    V, F = torus()
    F[3, 2] = N_VERTS + 7
    mesh = write_off(tmp_path / "holes.off", V, F)
    check_error(
        cli(*basis_args(mesh, out)), mesh, f"a face refers to vertex {N_VERTS + 7}, but the file has {N_VERTS} vertices"
    )


def test_zero_area_triangles(cli, tmp_path, out):
    V, F = torus()
    V[1] = V[0]  # collapse an edge: the two triangles on it have zero area
    mesh = write_off(tmp_path / "flat.off", V, F)
    check_error(cli(*basis_args(mesh, out)), mesh, "2 degenerate (zero-area) triangles")


def test_non_manifold_edges_are_accepted_with_one_warning(cli, tmp_path):
    mesh = write_odd_mesh(tmp_path, "fins")
    out = tmp_path / "fins.h5"
    code, stdout, stderr = cli(*basis_args(mesh, out))
    assert code == 0 and f"n={N_VERTS}" in stdout, stderr
    check_one_warning(stderr, mesh, WARNINGS["fins"])
    with h5py.File(out) as f:
        phi, mass = f["Phi"][()], f["mass"][()]
    assert np.abs(phi.T @ (mass[:, None] * phi) - np.eye(phi.shape[1])).max() < 1e-10


def test_disconnected_mesh_fails_unless_largest_component(cli, tmp_path, out):
    V, F = torus()
    V2, F2 = torus(10, 8)
    mesh = write_off(tmp_path / "two.off", np.vstack([V, V2 + [5.0, 0, 0]]), np.vstack([F, F2 + N_VERTS]))
    check_error(cli(*basis_args(mesh, out)), mesh, "mesh is disconnected (2 components of 500, 80 vertices)")

    good = out.with_name("largest.h5")
    code, stdout, _ = cli(*basis_args(mesh, good, "--largest-component"))
    assert code == 0 and f"n={N_VERTS}" in stdout
    with h5py.File(good) as f:
        assert f["Phi"].shape == (N_VERTS, 20)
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
    check_error(
        cli("basis", pair[0], "--q", "600", "--k", "20", "-o", out),
        "q",
        f"q=600 exceeds the number of vertices of {pair[0]} ({N_VERTS})",
    )


def test_k_larger_than_q(cli, pair, out):
    check_error(
        cli("basis", pair[0], "--q", "50", "--k", "60", "-o", out), "k", "k=60 exceeds q, the number of Gaussians (50)"
    )


def test_lb_k_larger_than_n(cli, pair, out):
    check_error(
        cli("basis", pair[0], "--basis", "lb", "--k", "500", "-o", out),
        "k",
        f"k=500 exceeds the number of vertices of {pair[0]} minus one ({N_VERTS - 1})",
    )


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
    check_error(
        cli(*match_args(pair, "--correspondence", "identity", "identity", f"--landmarks={landmarks}", "-o", map_out)),
        "landmarks",
        f"vertex ids out of range or without correspondence: {problem}",
    )


def test_vts_landmarks_out_of_range(cli, pair, tmp_path, map_out):
    vts = [write_ints(tmp_path / f"{n}.vts", np.arange(1, 101)) for n in ("src", "tgt")]
    check_error(
        cli(*match_args(pair, "--correspondence", *vts, "--landmarks", "5,100", "-o", map_out)),
        "landmarks",
        "vts rows must be in 0..99, got 5..100",
    )


def test_landmarks_without_correspondence(cli, pair, map_out):
    check_error(
        cli(*match_args(pair, "--landmarks", "1,2", "-o", map_out, method="no17")),
        "landmarks",
        "landmarks index the correspondence",
    )


def test_vts_files_of_different_lengths(cli, pair, tmp_path, map_out):
    a = write_ints(tmp_path / "src.vts", np.arange(1, 101))
    b = write_ints(tmp_path / "tgt.vts", np.arange(1, 100))
    check_error(cli(*match_args(pair, "--correspondence", a, b, "-o", map_out)), b, f"has 99 rows but {a} has 100")


@pytest.mark.parametrize("bad", [-1, N_VERTS + 1])  # 0: a template point not on the shape
def test_vts_index_out_of_range(cli, pair, tmp_path, map_out, bad):
    a = write_ints(tmp_path / "src.vts", np.arange(1, 101))
    b = write_ints(tmp_path / "tgt.vts", np.r_[np.arange(1, 100), bad])
    check_error(
        cli(*match_args(pair, "--correspondence", a, b, "-o", map_out)),
        b,
        f"vts indices must be 1-based vertex ids in 1..{N_VERTS}",
    )


def test_map_file_of_wrong_length(cli, pair, tmp_path, map_out):
    m = write_ints(tmp_path / "gt.map", np.arange(N_VERTS - 1))
    check_error(
        cli(*match_args(pair, "--correspondence", "map", m, "-o", map_out)),
        m,
        f"map has {N_VERTS - 1} entries but the target mesh has {N_VERTS} vertices",
    )


@pytest.mark.parametrize("bad", [-2, N_VERTS])  # -1: no counterpart
def test_map_index_out_of_range(cli, pair, tmp_path, map_out, bad):
    m = write_ints(tmp_path / "gt.map", np.r_[np.arange(N_VERTS - 1), bad])
    check_error(
        cli(*match_args(pair, "--correspondence", "map", m, "-o", map_out)),
        m,
        f"map indices must be 0-based source vertex ids in 0..{N_VERTS - 1}",
    )


@pytest.mark.parametrize(
    "content, problem",
    [
        (b"1\n2\nthree\n", "line 3: expected integers only"),
        (b"1\n2.5\n", "line 2: expected integers only"),
        (b"\x80\xff\x00garbage", "not a text file of integers"),
        (b"0 0\n1 1\n2 2\n", "line 1 holds 2 values; one vertex id per line expected"),  # pairs, not a map
    ],
)
def test_map_file_not_integers(cli, pair, tmp_path, map_out, content, problem):
    m = tmp_path / "gt.map"
    m.write_bytes(content)
    check_error(cli(*match_args(pair, "--correspondence", "map", m, "-o", map_out)), m, problem)


def test_missing_correspondence_file(cli, pair, tmp_path, map_out):
    m = tmp_path / "none.map"
    check_error(cli(*match_args(pair, "--correspondence", "map", m, "-o", map_out)), m, "cannot read")


def test_unsupported_correspondence_specs(cli, pair, tmp_path, map_out):
    check_error(
        cli(*match_args(pair, "--correspondence", "identity", tmp_path / "t.vts", "-o", map_out)),
        "correspondence",
        "unsupported pair of specs",
    )


def test_identity_between_different_vertex_counts(cli, pair, tmp_path, map_out):
    small = write_off(tmp_path / "small.off", *torus(20, 15))
    check_error(
        cli(
            "match",
            pair[0],
            small,
            "--method",
            "gt",
            *FAST_BASIS,
            "--correspondence",
            "identity",
            "identity",
            "-o",
            map_out,
        ),
        "correspondence",
        f"identity needs the same vertices on every shape: {pair[0]} has 500, {small} has 300",
    )


def test_identity_between_meshes_of_another_connectivity(cli, pair, tmp_path, map_out):
    """Equal vertex counts, other triangles: identity is no ground truth (it gave an AGE of
    about 0.26 with no warning); the faces' order and the corners' order may differ."""
    other = write_off(tmp_path / "flipped.off", *torus_renumbered())
    check_error(
        cli(
            "match",
            pair[0],
            other,
            "--method",
            "gt",
            *FAST_BASIS,
            "--correspondence",
            "identity",
            "identity",
            "-o",
            map_out,
        ),
        "correspondence",
        f"identity needs one connectivity: {pair[0]} and {other} have 500 vertices each "
        "but share 0% of their triangles",
    )
    assert not os.path.exists(map_out)
    V, F = torus(bend=0.15)
    shuffled = write_off(tmp_path / "shuffled.off", V, np.roll(F[::-1], 1, axis=1))  # faces and corners reordered
    code, _, err = cli(
        "match",
        pair[0],
        shuffled,
        "--method",
        "gt",
        *FAST_BASIS,
        "--correspondence",
        "identity",
        "identity",
        "-o",
        tmp_path / "accepted.txt",
    )
    assert code == 0, err


def test_q_larger_than_the_smaller_mesh(cli, pair, tmp_path, map_out):
    small = write_off(tmp_path / "small.off", *torus(20, 15))
    check_error(
        cli("match", pair[0], small, "--method", "no17", "--q", "400", "--k", "20", "-o", map_out),
        "q",
        f"q=400 exceeds the number of vertices of {small} (300)",
    )


def test_k0_larger_than_k(cli, pair, map_out):
    check_error(cli(*match_args(pair, "--k0", "30", "-o", map_out, method="zoomout")), "k0", "k0=30 exceeds k (20)")


def test_too_many_lb_descriptors(cli, pair, map_out):
    check_error(
        cli(*match_args(pair, "--n-lb", "600", "-o", map_out, method="no17")),
        "n_lb",
        f"n_lb=600 exceeds the number of vertices of {pair[0]} minus one ({N_VERTS - 1})",
    )


def test_unwritable_map_leaves_nothing_behind(cli, pair, tmp_path):
    """A map that cannot be written (its folder is a file): one line after the work, no file left."""
    taken = tmp_path / "taken"
    taken.write_text("a file, not a folder\n")
    target, before = taken / "map.txt", sorted(os.listdir(tmp_path))
    check_error(
        cli(*match_args(pair, "--correspondence", "identity", "identity", "-o", target)), target, "cannot write"
    )
    assert sorted(os.listdir(tmp_path)) == before and taken.read_text() == "a file, not a folder\n"


# --- inspect and usage ----------------------------------------------------------------------


def test_inspect_missing_or_not_hdf5(cli, pair, tmp_path):
    check_error(cli("inspect", tmp_path / "none.h5"), tmp_path / "none.h5", "no such file")
    check_error(cli("inspect", pair[0]), pair[0], "not an HDF5 file: pcgau inspect reads the .h5 artifacts")
    text_map = tmp_path / "map.txt"  # what pcgau match -o writes: the advice to rerun snakemake made no sense
    text_map.write_text("0\n1\n2\n")
    check_error(cli("inspect", text_map), text_map, "a map written by pcgau match -o is text")
    assert "forcerun" not in cli("inspect", text_map)[2]
    broken = tmp_path / "broken.h5"  # an HDF5 file cut short: corrupted, and the workflow can rebuild it
    broken.write_bytes(b"\x89HDF\r\n\x1a\n" + bytes(100))
    check_error(cli("inspect", broken), broken, "unreadable or corrupted HDF5 artifact")


@pytest.mark.parametrize(
    "argv, what, problem",
    [
        (["basis", "m.off", "--q", "many", "-o", "x.h5"], "--q", "invalid int value: 'many'"),
        (["basis", "m.off", "--basis", "fourier", "-o", "x.h5"], "--basis", "invalid choice: 'fourier'"),
        (
            ["match", "a.off", "b.off", "--method", "gt", "--landmarks", "1;2"],
            "--landmarks",
            "expected comma-separated integers",
        ),
    ],
)
def test_usage_errors(cli, argv, what, problem):
    check_error(cli(*argv), what, problem)


def test_missing_required_arguments(cli):
    code, out, err = cli("basis", "m.off")
    assert code == 2 and out == ""
    assert err.strip() == "pcgau: error: the following arguments are required: -o/--output (see pcgau basis --help)"


@pytest.mark.slow
@pytest.mark.parametrize("case", ["missing", "nan", "usage"])
def test_subprocess_prints_one_line_and_no_traceback(tmp_path, case):
    V, F = torus()
    V[0, 0] = np.nan
    mesh = {
        "missing": tmp_path / "none.off",
        "nan": write_off(tmp_path / "nan.off", V, F),
        "usage": tmp_path / "none.off",
    }[case]
    extra = ["--sigma", "wide"] if case == "usage" else []
    proc = run_pcgau("basis", mesh, *extra, "-o", tmp_path / "out.h5")
    expected = {
        "missing": f"pcgau: error: {mesh}: no such file",
        "nan": f"pcgau: error: {mesh}: NaN or infinite coordinates at 1 of {N_VERTS} vertices",
        "usage": "pcgau: error: --sigma: invalid float value: 'wide' (see pcgau basis --help)",
    }[case]
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert proc.stderr.strip().splitlines()[-1] == expected
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "out.h5").exists()


# --- every bad mesh of issue 5, through the CLI (the library: test_bad_library.py) -----------


@pytest.mark.parametrize("case", sorted(BAD_MESHES))
def test_cli_refuses_bad_mesh(cli, tmp_path, out, case):
    mesh = write_bad_mesh(tmp_path, case)
    check_error(cli(*basis_args(mesh, out)), mesh, PROBLEMS[case])


@pytest.mark.parametrize("case", sorted(ODD_MESHES))
def test_cli_accepts_odd_mesh_with_at_most_one_warning_line(cli, tmp_path, case):
    mesh = write_odd_mesh(tmp_path, case)
    code, stdout, stderr = cli(*basis_args(mesh, tmp_path / "out.h5"))
    assert code == 0 and "orthonormality error" in stdout, stderr
    if WARNINGS[case]:
        check_one_warning(stderr, mesh, WARNINGS[case])
    else:
        assert warning_lines(stderr) == [], stderr


@pytest.mark.slow
def test_subprocess_warning_is_one_line(tmp_path):
    """The real process: exit 0, one ``pcgau: warning:`` line, no Python warning lines; also
    for ``match``, which loads two meshes (one warning each) and computes both bases."""
    mesh = write_odd_mesh(tmp_path, "selfcontact")
    proc = run_pcgau("basis", mesh, *FAST_BASIS, "--basis", "lb", "-o", tmp_path / "out.h5")
    assert proc.returncode == 0, proc.stderr
    check_one_warning(proc.stderr, mesh, WARNINGS["selfcontact"])
    fins = write_odd_mesh(tmp_path, "fins")
    proc = run_pcgau("match", mesh, fins, *FAST_BASIS, "--method", "gt", "--correspondence", "identity", "identity")
    assert proc.returncode == 0, proc.stderr
    assert warning_lines(proc.stderr)[:2] == [
        f"pcgau: warning: {mesh}: {WARNINGS['selfcontact']}",
        f"pcgau: warning: {fins}: {WARNINGS['fins']}",
    ]
    # the fins are triangles the other mesh lacks: identity still holds by vertex order, with a warning
    assert warning_lines(proc.stderr)[2:] == [
        f"pcgau: warning: correspondence: identity: {fins} shares 99.7% of its triangles with {mesh}; "
        "the vertex order is taken as the correspondence"
    ]


@pytest.mark.parametrize("case", ["seam", "objnamedoff"])
def test_subprocess_bad_mesh_is_one_line(tmp_path, case):
    mesh = write_bad_mesh(tmp_path, case)
    proc = run_pcgau("basis", mesh, *FAST_BASIS, "-o", tmp_path / "out.h5")
    assert proc.returncode == 2 and proc.stdout == "" and "Traceback" not in proc.stderr
    assert proc.stderr.strip().splitlines()[-1].startswith(f"pcgau: error: {mesh}: {PROBLEMS[case]}")
    assert not (tmp_path / "out.h5").exists()


@pytest.mark.parametrize(
    "name, content, problem",
    [
        (
            "mesh.dat",
            "off",
            "unsupported extension '.dat' (pcgau reads .off .ply .obj .stl .mat .xyz .txt); "
            "its content looks like OFF: rename it to .off",
        ),
        ("mesh.txt", "off", "named .txt but its content is OFF: rename it to .off"),
        (
            "mesh",
            "off",
            "no file extension (pcgau reads .off .ply .obj .stl .mat .xyz .txt); its content looks like OFF",
        ),
        ("mesh.dat", "garbage", "unsupported extension '.dat' (pcgau reads .off .ply .obj .stl .mat .xyz .txt)"),
        ("mesh.xyz", "garbage", "line 1: not a point (x y z numbers expected)"),
        ("mesh.obj", "off", "named .obj but its content is OFF: rename it to .off"),
        ("mesh.off", "ply", "named .off but its content is PLY: rename it to .ply"),
        ("mesh.ply", "obj", "named .ply but its content is OBJ: rename it to .obj"),
    ],
)
def test_wrong_extension(cli, tmp_path, out, name, content, problem):
    mesh = tmp_path / name
    if content == "garbage":
        mesh.write_bytes(b"\x00\x01garbage" * 100)
    else:
        {"off": write_off, "ply": write_ply, "obj": write_obj}[content](mesh, *torus())
    check_error(cli(*basis_args(mesh, out)), mesh, problem)


def _stl(path, binary, V, F):
    import pymeshlab

    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(V, F))
    ms.save_current_mesh(str(path), binary=binary)
    return path


@pytest.mark.parametrize("binary", [True, False])
def test_stl_facet_with_nan_corner(cli, tmp_path, out, binary):
    """``pymeshlab`` drops STL facets with a NaN corner; the file declares how many there were."""
    import struct

    mesh = _stl(tmp_path / "nan.stl", binary, *torus())
    code, stdout, _ = cli(*basis_args(mesh, tmp_path / "ok.h5"))
    assert code == 0 and f"n={N_VERTS}" in stdout  # the clean STL is fine (corners merged)
    data = bytearray(mesh.read_bytes())
    if binary:
        data[84 + 12 : 84 + 16] = struct.pack("<f", float("nan"))  # first corner of the first facet
    else:
        text = data.decode()
        line = next(ln for ln in text.splitlines() if ln.strip().startswith("vertex"))
        data = text.replace(line, "vertex nan 0 0", 1).encode()
    mesh.write_bytes(bytes(data))
    check_error(
        cli(*basis_args(mesh, out)), mesh, "1 of 1000 facets have NaN or infinite coordinates or repeat a corner"
    )


@pytest.mark.parametrize(
    "arrays, problem",
    [
        ({"VERT": np.zeros((3, 500)), "TRIV": np.ones((10, 3))}, "VERT must be an (n, 3) array, got shape (3, 500)"),
        ({"VERT": np.zeros((500, 3)), "TRIV": np.full((10, 3), 1.5)}, "TRIV must hold 1-based integer vertex indices"),
        ({"VERT": np.zeros((500, 3)), "TRIV": np.zeros((10, 3))}, "TRIV must hold 1-based integer vertex indices"),
        ({"X": np.zeros(5)}, "no struct with VERT/TRIV or X,Y,Z/TRIV found"),
    ],
)
def test_bad_mat_arrays(cli, tmp_path, out, arrays, problem):
    import scipy.io

    mesh = tmp_path / "shape.mat"
    scipy.io.savemat(mesh, {"surface": arrays})
    check_error(cli(*basis_args(mesh, out)), mesh, problem)


# --- a mesh with holes works ------------------------------------------------------------------


@pytest.mark.parametrize("kind", ["pcgau", "lb"])
def test_mesh_with_holes_gives_an_orthonormal_basis(cli, tmp_path, kind):
    from pcgau.geometry.mesh import boundary_edges

    V, F = torus_with_hole()
    assert len(boundary_edges(F)) == 14  # one slit hole, no vertex lost
    mesh = write_off(tmp_path / "holed.off", V, F)
    out = tmp_path / "holed.h5"
    code, stdout, _ = cli("basis", mesh, "--basis", kind, *FAST_BASIS, "-o", out)
    assert code == 0 and f"n={N_VERTS}, k=20" in stdout
    with h5py.File(out) as f:
        phi, mass = f["Phi"][()], f["mass"][()]
    assert np.abs(phi.T @ (mass[:, None] * phi) - np.eye(20)).max() < 1e-8
    assert np.isfinite(phi).all()
