"""Bad input ends with exit code 2, one line ``pcgau: error: <what>: <problem>`` and no output.

Every bad file is generated in ``tmp_path`` from a 500-vertex grid torus (:mod:`meshes`).
Most cases run :func:`pcgau.cli.main` in-process; ``test_subprocess_...`` runs a few through
``python -m pcgau.cli`` to prove that the real process prints no traceback. Each bad mesh of
``meshes.BAD_MESHES`` is also checked through the library (``pcgau.load_shape``), and the
workflow's checks of correspondences and configs through ``pcgau.workflow.make_plan``;
``test_bad_workflow.py`` runs the same cases through Snakemake.
"""

import os

import h5py
import numpy as np
import pytest
from harness import FAST_BASIS, run_pcgau, warning_lines
from meshes import (
    BAD_MESHES,
    ODD_MESHES,
    PROBLEMS,
    WARNINGS,
    grid,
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
    check_error(cli(*basis_args(mesh, out)), mesh, f"1 of {N_VERTS} vertices have NaN or infinite coordinates")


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


def test_zero_area_triangles_would_break_the_laplacian():
    """Why they are refused: without the check, their cotangent weights are NaN or infinite and
    no LB eigenpair can be computed; near-degenerate ones (area 1e-9 of the median) are fine."""
    import scipy.linalg as la

    from pcgau import cotmatrix, massmatrix

    V, F = torus()
    V[1] = V[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        S, A = cotmatrix(V, F), massmatrix(V, F)
    assert not np.isfinite(S.data).all()
    with pytest.raises(ValueError, match="infs or NaNs"):
        la.eigh(S.toarray(), A.toarray(), subset_by_index=[0, 9])

    V, F = torus()
    clean = la.eigh(cotmatrix(V, F).toarray(), massmatrix(V, F).toarray(), eigvals_only=True, subset_by_index=[0, 9])
    V[1] = V[0] + 1e-9 * (V[1] - V[0])  # almost collapsed: needles of area ~1e-9 of the median, accepted
    from pcgau import validate_mesh

    assert validate_mesh(V, F, "needles", warn=False) is None
    S = cotmatrix(V, F)
    assert np.isfinite(S.data).all() and np.abs(S.data).max() > 1e8  # huge, finite weights on the short edge
    evals = la.eigh(S.toarray(), massmatrix(V, F).toarray(), eigvals_only=True, subset_by_index=[0, 9])
    assert abs(evals[0]) < 1e-4 and np.allclose(evals[1:], clean[1:], rtol=0.05)  # 0 to rounding of 1e9 weights


def test_isolated_vertex_would_make_the_mass_singular():
    """Why isolated vertices are refused: zero lumped mass, so the generalized eigenproblem of
    the LB basis (and the A-inner product of both bases) is not defined."""
    import scipy.linalg as la

    from pcgau import cotmatrix, massmatrix

    V, F = torus()
    V = np.vstack([V, [5.0, 5.0, 5.0]])
    A = massmatrix(V, F)
    assert A.diagonal()[N_VERTS] == 0
    with pytest.raises(la.LinAlgError):
        la.eigh(cotmatrix(V, F).toarray(), A.toarray(), subset_by_index=[0, 9])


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
        cli("basis", pair[0], "--kind", "lb", "--k", "500", "-o", out),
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


@pytest.mark.parametrize("bad", [0, N_VERTS + 1])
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


@pytest.mark.parametrize("bad", [-1, N_VERTS])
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
        (b"1\n2\nthree\n", "expected integers only"),
        (b"1\n2.5\n", "expected integers only"),
        (b"\x80\xff\x00garbage", "not a text file of integers"),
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
        f"{pair[0]}, {small}",
        "identity needs the same vertices: 500 and 300",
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
        f"{pair[0]}, {other}",
        "identity needs one connectivity: 500 vertices each but 0% of the triangles in common",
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
        cli(*match_args(pair, "--lb-descriptors", "600", "-o", map_out, method="no17")),
        "lb-descriptors",
        f"lb-descriptors=600 exceeds the number of vertices of {pair[0]} minus one ({N_VERTS - 1})",
    )


def test_unwritable_map_leaves_nothing_behind(cli, pair, tmp_path):
    target = tmp_path / "taken"
    target.mkdir()
    check_error(
        cli(*match_args(pair, "--correspondence", "identity", "identity", "-o", target)), target, "cannot write"
    )
    assert not list(tmp_path.glob(".*tmp")) and os.listdir(target) == []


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
        (["basis", "m.off", "--kind", "fourier", "-o", "x.h5"], "--kind", "invalid choice: 'fourier'"),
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
        "nan": f"pcgau: error: {mesh}: 1 of {N_VERTS} vertices have NaN or infinite coordinates",
        "usage": "pcgau: error: --sigma: invalid float value: 'wide' (see pcgau basis --help)",
    }[case]
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert proc.stderr.strip().splitlines()[-1] == expected
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "out.h5").exists()


# --- every bad mesh of issue 5, through the library and the CLI -------------------------------


@pytest.mark.parametrize("case", sorted(BAD_MESHES))
def test_library_refuses_bad_mesh(tmp_path, case):
    from pcgau import InputError
    from pcgau.shape import load_shape

    mesh = write_bad_mesh(tmp_path, case)
    with pytest.raises(InputError) as exc:
        load_shape(mesh)
    assert exc.value.what == str(mesh) and PROBLEMS[case] in exc.value.problem
    assert "\n" not in str(exc.value)


@pytest.mark.parametrize("case", sorted(BAD_MESHES))
def test_cli_refuses_bad_mesh(cli, tmp_path, out, case):
    mesh = write_bad_mesh(tmp_path, case)
    check_error(cli(*basis_args(mesh, out)), mesh, PROBLEMS[case])


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(ODD_MESHES))
def test_library_accepts_odd_mesh_with_at_most_one_warning(tmp_path, case):
    """Self-contact and non-manifold edges: one MeshWarning naming the file (not repeated by the
    bases, which validate their arrays again); bow-tie vertices and slivers: none. Both bases
    are A-orthonormal, LB eigenvalues start at 0 and grow, geodesics are finite."""
    import warnings

    from pcgau import geodesic_matrix
    from pcgau.errors import MeshWarning
    from pcgau.pipeline import basis
    from pcgau.shape import load_shape

    mesh = write_odd_mesh(tmp_path, case)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        shape = load_shape(mesh)
        atoms = {kind: basis(shape, kind, k=20, q=50) for kind in ("pcgau", "lb")}
    texts = [(w.category, str(w.message)) for w in caught]
    assert texts == ([(MeshWarning, f"{mesh}: {WARNINGS[case]}")] if WARNINGS[case] else [])
    if WARNINGS[case]:
        assert caught[0].message.what == str(mesh) and caught[0].filename == __file__  # points at the caller
    a = shape.mass.diagonal()
    for kind, Phi in atoms.items():
        assert np.isfinite(Phi).all() and np.abs(Phi.T @ (a[:, None] * Phi) - np.eye(20)).max() < 1e-10, kind
    evals = shape.lb(20)[0]
    assert abs(evals[0]) < 1e-4 * evals[1] and (np.diff(evals) > -1e-8).all() and evals[1] > 1  # slivers: rounding
    D = geodesic_matrix(shape.V, shape.F)
    assert np.isfinite(D).all() and (D[~np.eye(shape.n, dtype=bool)] > 0).all()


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
    proc = run_pcgau("basis", mesh, *FAST_BASIS, "--kind", "lb", "-o", tmp_path / "out.h5")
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
        f"pcgau: warning: {mesh}, {fins}: identity: 99.7% of the triangles in common; "
        "the vertex order is taken as the correspondence"
    ]


@pytest.mark.slow
def test_seam_is_refused_because_it_cuts_the_surface():
    """A seam (both copies of each vertex on the boundary) is not a self-contact: geodesics go
    around it, so two points at the same position are far apart. On the 6-edge seam of the
    torus, a copy is 0.4 away from its original (its true distance is 0) and the LB spectrum
    moves; nothing in the message advises merging (ground truth indexes the vertices)."""
    import scipy.linalg as la
    from meshes import _seam

    from pcgau import InputError, cotmatrix, geodesics_from, massmatrix, validate_mesh

    V, F = torus()
    Vc, Fc = _seam(V, F)
    with pytest.raises(InputError) as exc:
        validate_mesh(Vc, Fc, "seam")
    assert PROBLEMS["seam"] in str(exc.value) and "merge" not in exc.value.problem.lower().replace("merges nothing", "")
    d = geodesics_from(Vc, Fc, np.array([N_VERTS + 2]))[:, 0]  # from the copy of vertex (3, 0), mid-seam
    assert d[60] > 0.4  # its original, at the same position
    evals = [
        la.eigh(cotmatrix(W, G).toarray(), massmatrix(W, G).toarray(), eigvals_only=True, subset_by_index=[1, 20])
        for W, G in ((V, F), (Vc, Fc))
    ]
    assert np.abs(evals[1] / evals[0] - 1).max() > 0.02


@pytest.mark.parametrize("case", ["seam", "objnamedoff"])
def test_subprocess_bad_mesh_is_one_line(tmp_path, case):
    mesh = write_bad_mesh(tmp_path, case)
    proc = run_pcgau("basis", mesh, *FAST_BASIS, "-o", tmp_path / "out.h5")
    assert proc.returncode == 2 and proc.stdout == "" and "Traceback" not in proc.stderr
    assert proc.stderr.strip().splitlines()[-1].startswith(f"pcgau: error: {mesh}: {PROBLEMS[case]}")
    assert not (tmp_path / "out.h5").exists()


def test_failed_load_keeps_the_working_directory(tmp_path, monkeypatch):
    """``pymeshlab`` moves into the file's folder and stays there when reading fails."""
    from pcgau import InputError, load_mesh

    (tmp_path / "data").mkdir()
    mesh = write_bad_mesh(tmp_path / "data", "garbage")
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InputError):
        load_mesh(mesh)
    assert os.getcwd() == str(tmp_path)


@pytest.mark.parametrize(
    "name, content, problem",
    [
        (
            "mesh.txt",
            "off",
            "unsupported extension '.txt' (pcgau reads .off .ply .obj .stl .mat); "
            "its content looks like OFF: rename it to .off",
        ),
        ("mesh", "off", "no file extension (pcgau reads .off .ply .obj .stl .mat); its content looks like OFF"),
        ("mesh.xyz", "garbage", "unsupported extension '.xyz' (pcgau reads .off .ply .obj .stl .mat)"),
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


def test_fewer_vertices_than_q_in_the_library(tmp_path):
    from pcgau import InputError, pc_gau_basis
    from pcgau.shape import load_shape

    shape = load_shape(write_off(tmp_path / "small.off", *torus(6, 5)))
    with pytest.raises(InputError, match=r"^q: q=50 exceeds the number of vertices \(30\)$"):
        pc_gau_basis(shape.V, shape.F, shape.mass, q=50, sigma=0.05, k=10)


# --- a mesh with holes works ------------------------------------------------------------------


def test_open_square_has_the_neumann_spectrum():
    """The unit square is an open surface: the cotangent Laplacian has natural (Neumann)
    boundary conditions, whose eigenvalues are pi^2 (a^2 + b^2): 0, 1, 1, 2, 4, 4 times pi^2
    (Dirichlet would start at 2 pi^2), with a constant first eigenfunction."""
    from pcgau import lb_basis, massmatrix, normalize_area, validate_mesh
    from pcgau.mesh import boundary_edges

    V, F = grid(21, 21)
    validate_mesh(V, F)
    assert len(boundary_edges(F)) == 80
    V = normalize_area(V, F)
    evals, Phi = lb_basis(V, F, 6)
    assert np.allclose(evals / np.pi**2, [0, 1, 1, 2, 4, 4], atol=0.05)
    assert np.ptp(Phi[:, 0]) < 1e-8
    A = massmatrix(V, F)
    assert np.abs(Phi.T @ A @ Phi - np.eye(6)).max() < 1e-8


@pytest.mark.parametrize("kind", ["pcgau", "lb"])
def test_mesh_with_holes_gives_an_orthonormal_basis(cli, tmp_path, kind):
    from pcgau.mesh import boundary_edges

    V, F = torus_with_hole()
    assert len(boundary_edges(F)) == 14  # one slit hole, no vertex lost
    mesh = write_off(tmp_path / "holed.off", V, F)
    out = tmp_path / "holed.h5"
    code, stdout, _ = cli("basis", mesh, "--kind", kind, *FAST_BASIS, "-o", out)
    assert code == 0 and f"n={N_VERTS}, k=20" in stdout
    with h5py.File(out) as f:
        phi, mass = f["Phi"][()], f["mass"][()]
    assert np.abs(phi.T @ (mass[:, None] * phi) - np.eye(20)).max() < 1e-8
    assert np.isfinite(phi).all()


# --- the workflow's correspondences and config, checked by the plan before any job -------------

PLAN_BASE = {"bases": {"pcgau": {"q": 50, "sigma": 0.05}}, "k": 10, "methods": ["gt"]}


def plan_config(**datasets):
    return dict(PLAN_BASE, datasets={"synthetic": {"enabled": False}, **datasets})


@pytest.fixture
def user_meshes(tmp_path):
    """Three 500-vertex tori (same connectivity) with .vts files of 100 rows, and 0-based maps."""
    folder = tmp_path / "user"
    folder.mkdir()
    for i, bend in enumerate((0.0, 0.1, 0.2)):
        write_off(folder / f"s{i}.off", torus(bend=bend)[0], torus()[1])
        write_ints(folder / f"s{i}.vts", np.arange(1, 101) * 5)
    for a in range(3):
        for b in range(3):
            if a != b:
                write_ints(folder / f"s{a}_s{b}.map", np.arange(N_VERTS))
    return folder


def plan_error(config, **kwargs):
    from pcgau import workflow as wfc

    with pytest.raises(wfc.ConfigError) as exc:
        wfc.make_plan(config, **kwargs)
    assert "\n" not in str(exc.value)
    return str(exc.value)


def test_good_user_config_makes_a_plan(user_meshes):
    from pcgau import workflow as wfc

    for corr, extra in (
        ("vts", {"landmarks": [0, 99]}),
        ("identity", {"landmarks": [0, 499]}),
        ("map", {"maps": str(user_meshes / "{source}_{target}.map"), "landmarks": [0, 499]}),
    ):
        plan = wfc.make_plan(plan_config(mine={"meshes": str(user_meshes / "*.off"), "correspondence": corr, **extra}))
        assert plan.datasets["mine"].n == {"s0": 500, "s1": 500, "s2": 500} and not plan.bad_meshes


@pytest.mark.parametrize(
    "corr, edit, message",
    [
        (
            "vts",
            ("s1.vts", np.arange(1, 100)),
            "config datasets.mine.correspondence: {d}/s1.vts has 99 rows but {d}/s0.vts has 100: "
            ".vts files must list the same template points",
        ),
        (
            "vts",
            ("s2.vts", np.r_[np.arange(1, 100), 501]),
            "config datasets.mine.correspondence: {d}/s2.vts: vts indices must be "
            "1-based vertex ids in 1..500 (found 1..501)",
        ),
        (
            "vts",
            ("s0.vts", np.r_[0, np.arange(1, 100)]),
            "{d}/s0.vts: vts indices must be 1-based vertex ids in 1..500 (found 0..99)",
        ),
        (
            "map",
            ("s0_s2.map", np.arange(N_VERTS - 1)),
            "config datasets.mine.maps: {d}/s0_s2.map: map has 499 entries but the target "
            "mesh has 500 vertices (source s0, target s2)",
        ),
        (
            "map",
            ("s2_s1.map", np.r_[np.arange(N_VERTS - 1), N_VERTS]),
            "config datasets.mine.maps: {d}/s2_s1.map: map indices must be "
            "0-based source vertex ids in 0..499 (found 0..500)",
        ),
        (
            "map",
            ("s1_s0.map", np.r_[-1, np.arange(N_VERTS - 1)]),
            "{d}/s1_s0.map: map indices must be 0-based source vertex ids",
        ),
    ],
)
def test_bad_correspondence_files_stop_the_plan(user_meshes, corr, edit, message):
    write_ints(user_meshes / edit[0], edit[1])
    extra = {"maps": str(user_meshes / "{source}_{target}.map")} if corr == "map" else {}
    cfg = plan_config(mine={"meshes": str(user_meshes / "*.off"), "correspondence": corr, **extra})
    assert message.format(d=user_meshes) in plan_error(cfg)
    assert message.format(d=user_meshes) in plan_error(cfg, bad_meshes="collect")  # not a mesh problem: always stops


def test_bad_correspondence_text_stops_the_plan(user_meshes):
    (user_meshes / "s1.vts").write_text("1\n2\nthree\n")
    cfg = plan_config(mine={"meshes": str(user_meshes / "*.off"), "correspondence": "vts"})
    assert plan_error(cfg) == f"config datasets.mine.correspondence: {user_meshes}/s1.vts: expected integers only"


@pytest.mark.parametrize(
    "corr, landmarks, message",
    [
        (
            "identity",
            [0, 500],
            "config datasets.mine.landmarks: vertex id 500 out of range for {d}/s0.off (500 vertices)",
        ),
        ("none", [3, 900], "config datasets.mine.landmarks: vertex id 900 out of range for {d}/s0.off (500 vertices)"),
        (
            "vts",
            [5, 100],
            "config datasets.mine.landmarks: vts row 100 out of range: "
            "the .vts files have 100 rows (0-based rows 0..99)",
        ),
        ("map", [0, 500], "config datasets.mine.landmarks: vertex id 500 out of range for {d}/s0.off (500 vertices)"),
        ("vts", {"fps": 101}, "config datasets.mine.landmarks: fps: 101 exceeds the 100 corresponded points"),
        ("identity", {"fps": 501}, "config datasets.mine.landmarks: fps: 501 exceeds the 500 corresponded points"),
    ],
)
def test_landmarks_out_of_range_stop_the_plan(user_meshes, corr, landmarks, message):
    extra = {"maps": str(user_meshes / "{source}_{target}.map")} if corr == "map" else {}
    cfg = plan_config(
        mine={"meshes": str(user_meshes / "*.off"), "correspondence": corr, "landmarks": landmarks, **extra}
    )
    assert plan_error(cfg) == message.format(d=user_meshes)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"bases": {"pcgau": {"q": 50, "sigma": 0}}}, "config bases.pcgau.sigma: must be > 0 and finite, got 0.0"),
        (
            {"bases": {"pcgau": {"q": 50, "sigma": -0.05}}},
            "config bases.pcgau.sigma: must be > 0 and finite, got -0.05",
        ),
        (
            {"bases": {"pcgau": {"q": 50, "sigma": float("inf")}}},
            "config bases.pcgau.sigma: must be > 0 and finite, got inf",
        ),
        ({"k": 60}, "config k: k=60 exceeds q=50: a PC-GAU basis has at most q atoms"),
        (
            {
                "datasets": {
                    "synthetic": {"enabled": False},
                    "mine": {"meshes": "nowhere/*.off", "correspondence": "none"},
                }
            },
            "config datasets.mine.meshes: glob 'nowhere/*.off' matches no file",
        ),
    ],
)
def test_bad_parameters_stop_the_plan(user_meshes, change, message):
    cfg = dict(plan_config(mine={"meshes": str(user_meshes / "*.off"), "correspondence": "none"}), **change)
    assert plan_error(cfg) == message
    assert plan_error(cfg, bad_meshes="collect") == message


@pytest.mark.parametrize(
    "change, message",
    [
        ({"sigmaa": 0.05}, "config (top level): Additional properties are not allowed ('sigmaa' was unexpected)"),
        (
            {"bases": {"pcgau": {"sgima": 0.05}}},
            "config bases.pcgau: Additional properties are not allowed ('sgima' was unexpected)",
        ),
        (
            {"datasets": {"mine": {"meshes": "x/*.off", "correspondance": "vts"}}},
            "config datasets.mine: Additional properties are not allowed ('correspondance' was unexpected)",
        ),
        ({"bases": {"pcgau": {"sigma": 0}}}, "config bases.pcgau.sigma: 0 is less than or equal to the minimum of 0"),
    ],
)
def test_unknown_keys_and_bad_values_fail_the_schema(change, message):
    """The Snakefile validates the config against config/schema.yaml first; this is the line it prints."""
    from pathlib import Path

    from snakemake.exceptions import WorkflowError
    from snakemake.utils import validate

    from pcgau import workflow as wfc

    schema = Path(__file__).resolve().parent.parent / "config" / "schema.yaml"
    with pytest.raises(WorkflowError) as exc:
        validate(change, str(schema))
    assert wfc.schema_error_line(str(exc.value)) == message


# --- bad meshes in the plan: stop (default) or leave out (bad_meshes="collect") ----------------


def test_plan_leaves_bad_meshes_out_when_collecting(user_meshes, tmp_path):
    from pcgau import InputError
    from pcgau import workflow as wfc

    for case in ("empty", "seam"):
        write_bad_mesh(user_meshes, case)
    write_off(user_meshes / "small.off", *torus(6, 5))
    broken = tmp_path / "broken"
    broken.mkdir()
    write_off(broken / "only.off", *torus())
    write_bad_mesh(broken, "nan")
    cfg = plan_config(
        mine={"meshes": str(user_meshes / "*.off"), "correspondence": "none", "pairs": [["s0", "s1"], ["s1", "empty"]]},
        broken={"meshes": str(broken / "*.off"), "correspondence": "none"},
    )
    with pytest.raises(InputError, match="empty.off: empty file"):  # the first, by name
        wfc.make_plan(cfg)

    cache = tmp_path / "meshes.json"
    plan = wfc.make_plan(cfg, cache_file=cache, bad_meshes="collect")
    assert set(plan.bad_meshes) == {("mine", "empty"), ("mine", "seam"), ("mine", "small"), ("broken", "nan")}
    assert plan.bad_meshes[("mine", "empty")] == (
        str(user_meshes / "empty.off"),
        f"{user_meshes}/empty.off: {PROBLEMS['empty']}",
    )
    assert (
        plan.bad_meshes[("mine", "small")][1]
        == f"config bases.pcgau.q: q=50 is not below the 30 vertices of {user_meshes}/small.off (dataset mine)"
    )
    ds = plan.datasets["mine"]
    assert ds.shapes == ["s0", "s1", "s2"] and ds.pairs == [("s0", "s1")]  # the pair with a bad mesh is gone
    assert "broken" not in plan.datasets  # one usable mesh left: nothing to match
    assert plan.mesh_file("broken", "nan") == str(broken / "nan.off")
    assert sorted(plan.unusable_files()) == sorted(f"results/{d}/unusable/{s}.txt" for d, s in plan.bad_meshes)
    assert plan.unusable_message("mine", "empty") == f"{user_meshes}/empty.off: empty file"
    notes = plan.notes()
    assert any(n.startswith("mine: shape seam left out (") for n in notes)
    assert any(n.startswith("broken: dataset left out: 1 unusable mesh(es) leave 1 shape(s)") for n in notes)
    assert not any("/empty.off" in f or "/nan.off" in f for f in plan.targets() if "unusable" not in f)
    constraints = plan.wildcard_constraints()
    assert "broken" in constraints["dataset"] and "nan" in constraints["shape"]

    stop, lines = plan.unusable_mesh_report(keep_going=False)
    assert stop and len(lines) == 4 and all(ln.startswith("pcgau config error: ") for ln in lines)
    assert lines[-1].endswith("(snakemake --keep-going runs the other meshes and leaves these out)")
    stop, lines = plan.unusable_mesh_report(keep_going=True)
    assert not stop and len(lines) == 4 and all(ln.startswith("pcgau warning: ") for ln in lines)

    # the verdicts are cached with the file's size and time: a second plan reads no mesh
    import pcgau.mesh

    def no_load(*args, **kwargs):
        raise AssertionError("mesh loaded again")

    original = pcgau.mesh.load_mesh
    pcgau.mesh.load_mesh = no_load
    try:
        again = wfc.make_plan(cfg, cache_file=cache, bad_meshes="collect")
    finally:
        pcgau.mesh.load_mesh = original
    assert again.bad_meshes == plan.bad_meshes


def test_plan_with_no_usable_dataset_stops_even_with_keep_going(tmp_path):
    from pcgau import workflow as wfc

    write_off(tmp_path / "a.off", *torus())
    write_bad_mesh(tmp_path, "garbage")
    plan = wfc.make_plan(
        plan_config(mine={"meshes": str(tmp_path / "*.off"), "correspondence": "none"}), bad_meshes="collect"
    )
    assert not plan.datasets
    stop, lines = plan.unusable_mesh_report(keep_going=True)
    assert stop and lines == [
        f"pcgau config error: {tmp_path}/garbage.off: {PROBLEMS['garbage']} (Invalid file) "
        "(no dataset has two usable meshes left)"
    ]


def test_plan_prints_each_mesh_warning_once_also_from_the_cache(user_meshes, tmp_path, capsys):
    """The plan loads every mesh once when the workflow starts and prints one line per mesh
    accepted with a warning; the verdict cached in meshes.json prints it again (next run)
    without loading the mesh, and a mesh in two datasets is named once."""
    import pcgau.mesh
    from pcgau import workflow as wfc

    fins, contact = write_odd_mesh(user_meshes, "fins"), write_odd_mesh(user_meshes, "selfcontact")
    cfg = plan_config(
        mine={"meshes": str(user_meshes / "*.off"), "correspondence": "identity"},
        again={"meshes": str(user_meshes / "*.off"), "correspondence": "identity"},
    )
    expected = [f"{fins}: {WARNINGS['fins']}", f"{contact}: {WARNINGS['selfcontact']}"]
    cache = tmp_path / "meshes.json"
    plan = wfc.make_plan(cfg, cache_file=cache, bad_meshes="collect")
    assert plan.mesh_warnings == expected and not plan.bad_meshes
    assert sorted(plan.datasets["mine"].shapes) == ["fins", "s0", "s1", "s2", "selfcontact"]
    assert capsys.readouterr().err.splitlines() == [f"pcgau warning: {line}" for line in expected]

    original = pcgau.mesh.load_mesh
    pcgau.mesh.load_mesh = lambda *args, **kwargs: pytest.fail("mesh loaded again")
    try:
        again = wfc.make_plan(cfg, cache_file=cache, bad_meshes="collect")
    finally:
        pcgau.mesh.load_mesh = original
    assert again.mesh_warnings == expected
    assert capsys.readouterr().err.splitlines() == [f"pcgau warning: {line}" for line in expected]
    wfc.make_plan(cfg, cache_file=cache, warn=False)
    assert capsys.readouterr().err == ""
