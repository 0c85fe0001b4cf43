"""Bad and odd meshes and parameters through the library. Each bad mesh of ``meshes.BAD_MESHES``
is refused by ``pcgau.load_shape`` with a one-line InputError, each odd mesh of
``meshes.ODD_MESHES`` accepted with at most one MeshWarning; and why some meshes are refused
(what they would do to the Laplacian, the mass matrix and the geodesics). The command line's
answers to the same files are in ``test_bad_cli.py``.
"""

import os

import numpy as np
import pytest

from meshes import (
    BAD_MESHES,
    N_VERTS,
    ODD_MESHES,
    PROBLEMS,
    WARNINGS,
    grid,
    torus,
    write_bad_mesh,
    write_odd_mesh,
    write_off,
)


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


# --- every bad mesh of issue 5, through the library (the CLI: test_bad_cli.py) ----------------


@pytest.mark.parametrize("case", sorted(BAD_MESHES))
def test_library_refuses_bad_mesh(tmp_path, case):
    from pcgau import InputError
    from pcgau.geometry.shape import load_shape

    mesh = write_bad_mesh(tmp_path, case)
    with pytest.raises(InputError) as exc:
        load_shape(mesh)
    assert exc.value.what == str(mesh) and PROBLEMS[case] in exc.value.problem
    assert "\n" not in str(exc.value)


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(ODD_MESHES))
def test_library_accepts_odd_mesh_with_at_most_one_warning(tmp_path, case):
    """Self-contact and non-manifold edges: one MeshWarning naming the file (not repeated by the
    bases, which validate their arrays again); bow-tie vertices and slivers: none. Both bases
    are A-orthonormal, LB eigenvalues start at 0 and grow, geodesics are finite."""
    import warnings

    from pcgau import geodesic_matrix
    from pcgau.errors import MeshWarning
    from pcgau.geometry.shape import load_shape
    from pcgau.pipeline import basis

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


def test_failed_load_keeps_the_working_directory(tmp_path, monkeypatch):
    """``pymeshlab`` moves into the file's folder and stays there when reading fails."""
    from pcgau import InputError, load_mesh

    (tmp_path / "data").mkdir()
    mesh = write_bad_mesh(tmp_path / "data", "garbage")
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InputError):
        load_mesh(mesh)
    assert os.getcwd() == str(tmp_path)


def test_fewer_vertices_than_q_in_the_library(tmp_path):
    from pcgau import InputError, pc_gau_basis
    from pcgau.geometry.shape import load_shape

    shape = load_shape(write_off(tmp_path / "small.off", *torus(6, 5)))
    with pytest.raises(InputError, match=r"^q: q=50 exceeds the number of vertices \(30\)$"):
        pc_gau_basis(shape.V, shape.F, shape.mass, q=50, sigma=0.05, k=10)


def test_faces_as_whole_floats_give_the_same_basis_and_fractions_are_refused():
    """A MATLAB ``TRIV`` array comes as floats: whole ones are vertex ids, anything else is one line."""
    from pcgau import InputError, lb_basis, pc_gau_basis

    V, F = torus(12, 9)
    kw = dict(q=60, sigma=0.1, k=10)
    assert np.array_equal(pc_gau_basis(V, F.astype(float), **kw), pc_gau_basis(V, F, **kw))
    assert np.array_equal(lb_basis(V, F.astype(float), k=10)[1], lb_basis(V, F, k=10)[1])
    with pytest.raises(InputError, match=r"^mesh: faces must be vertex ids \(whole numbers\), got float64"):
        pc_gau_basis(V, F + 0.5, **kw)


def test_repeated_landmarks_run_with_one_warning():
    """A landmark pair given twice (a typo, most likely) is one warning; the pairs are kept as given."""
    from pcgau.errors import MeshWarning
    from pcgau.geometry.correspondence import Correspondence, landmark_pairs

    corr = Correspondence.identity(N_VERTS, N_VERTS)
    with pytest.warns(MeshWarning, match=r"^landmarks: 2 landmarks repeat another \(e.g. source vertex 7 with "
                      r"target vertex 7, 3 times\)"):  # fmt: skip
        lm_M, lm_N = landmark_pairs({"indices": [7, 3, 7, 7]}, corr)
    assert lm_M.tolist() == lm_N.tolist() == [7, 3, 7, 7]


# --- a mesh with holes works ------------------------------------------------------------------


def test_open_square_has_the_neumann_spectrum():
    """The unit square is an open surface: the cotangent Laplacian has natural (Neumann)
    boundary conditions, whose eigenvalues are pi^2 (a^2 + b^2): 0, 1, 1, 2, 4, 4 times pi^2
    (Dirichlet would start at 2 pi^2), with a constant first eigenfunction."""
    from pcgau import lb_basis, massmatrix, normalize_area, validate_mesh
    from pcgau.geometry.mesh import boundary_edges

    V, F = grid(21, 21)
    validate_mesh(V, F)
    assert len(boundary_edges(F)) == 80
    V = normalize_area(V, F)
    evals, Phi = lb_basis(V, F, 6)
    assert np.allclose(evals / np.pi**2, [0, 1, 1, 2, 4, 4], atol=0.05)
    assert np.ptp(Phi[:, 0]) < 1e-8
    A = massmatrix(V, F)
    assert np.abs(Phi.T @ A @ Phi - np.eye(6)).max() < 1e-8
