"""The geodesics backends (edges, heat, exact) against known answers, and the settings that pick
them: PC-GAU's ``geodesics`` and the evaluation's ``geodesics`` (library, command line, config)."""

import json

import numpy as np
import pytest

from meshes import grid, lumpy_torus, torus, write_off
from pcgau.errors import InputError
from pcgau.geometry.geodesics import METHODS, geodesic_matrix, geodesic_pairs, geodesics_from


def plane(n=41):
    """A flat (n, n) grid of the unit square, its spacing, sources and their Euclidean distances."""
    V, F = grid(n, n)
    src = np.array([0, (n * n) // 2, n * n - 1, 7 * n + 3])
    return V, F, 1.0 / (n - 1), src, np.linalg.norm(V[:, None, :] - V[None, src, :], axis=2)


def test_exact_geodesics_on_a_plane_are_the_euclidean_distances():
    V, F, _, src, E = plane()
    assert np.abs(geodesics_from(V, F, src, method="exact") - E).max() < 1e-12


def test_edge_geodesics_on_a_plane_are_the_grid_path_lengths():
    """Along the grid's edges (each cell cut by its (1, 1) diagonal) the shortest path from one
    vertex to another d = (dx, dy) steps away is max + (sqrt 2 - 1) min of |dx|, |dy| when they have
    the same sign, |dx| + |dy| otherwise: the distances of today's backend, unchanged."""
    V, F, h, src, E = plane()
    D = geodesics_from(V, F, src, method="edges")
    d = np.rint((V[:, None, :2] - V[None, src, :2]) / h)
    dx, dy = np.abs(d[..., 0]), np.abs(d[..., 1])
    same = np.sign(d[..., 0]) * np.sign(d[..., 1]) >= 0
    steps = np.where(same, np.maximum(dx, dy) + (np.sqrt(2) - 1) * np.minimum(dx, dy), dx + dy)
    assert np.abs(D - h * steps).max() < 1e-12
    assert (D >= E - 1e-12).all() and (D / np.maximum(E, h) - 1).max() > 0.4  # up to sqrt(2) too long


def test_heat_geodesics_on_a_plane_are_close_to_the_euclidean_distances():
    """The heat method's error on the 41 x 41 grid, measured: 1.7% on average beyond 5 spacings,
    0.039 at most (1.5 spacings); the edges' 4x larger on average."""
    V, F, h, src, E = plane()
    D = geodesics_from(V, F, src, method="heat")
    far = E > 5 * h
    rel = np.abs(D[far] - E[far]) / E[far]
    edges = geodesics_from(V, F, src)
    assert rel.mean() < 0.025 and np.abs(D - E).max() < 0.05 and D[src, np.arange(len(src))].max() == 0
    assert np.mean(np.abs(edges[far] - E[far]) / E[far]) > 3 * rel.mean()


@pytest.mark.parametrize("method", METHODS)
def test_every_backend_gives_the_same_rows_in_workers_pairs_and_the_matrix(method):
    V, F = torus(16, 12)
    src = np.arange(0, len(V), 3)
    one = geodesics_from(V, F, src, method=method, workers=1)
    assert np.array_equal(geodesics_from(V, F, src, method=method, workers=2), one)  # forked workers
    full = geodesic_matrix(V, F, dtype=np.float64, method=method)
    assert np.array_equal(full[:, src], one)
    rng = np.random.default_rng(0)
    a, b = rng.choice(src, 40), rng.integers(0, len(V), 40)
    col = {s: j for j, s in enumerate(src)}
    assert np.allclose(geodesic_pairs(V, F, a, b, method=method), one[b, [col[s] for s in a]], rtol=1e-12)


@pytest.mark.parametrize("method", METHODS)
def test_searched_evaluation_distances_are_the_float32_matrix_bit_for_bit(tmp_path, method):
    """Without a matrix (the workflow stores none), a map's errors and the locality metrics
    search or compute the distances they need: the same float32 values as a stored float32
    matrix, bit for bit, with every backend. The searches start where the matrix's columns do
    (at the ground-truth point; at the vertex evaluated): from the other end, the heat method's
    distances differ, and a path's sum may differ in its last bit."""
    from pcgau.evaluation.metrics import embedding_metrics, error_distances, geodesic_errors
    from pcgau.geometry.laplacian import lb_basis
    from pcgau.geometry.shape import load_shape

    S = load_shape(write_off(tmp_path / "t.off", *lumpy_torus(24, 16, (1.0, 1.3, 0.7))))
    rng = np.random.default_rng(1)
    gt = rng.choice(S.n, 24 if method == "exact" else 200, replace=False)  # M's points at N's 0..R-1
    p2p = rng.integers(0, S.n, S.n)  # far from the truth,
    p2p[: len(gt) // 2] = (gt[: len(gt) // 2] + 1) % S.n  # or next to it (the next vertex of a ring)
    p2p[: len(gt) // 8] = gt[: len(gt) // 8]  # or right
    if method == "exact":  # the columns the errors read (gdist: ~10 ms a search)
        D = np.full((S.n, S.n), np.nan, dtype=np.float32)
        D[:, gt] = geodesics_from(S.V, S.F, gt, method=method)
    else:
        D = geodesic_matrix(S.V, S.F, method=method)  # float32, D[i, j] from j to i
    searched = geodesic_errors(p2p, gt, np.arange(len(gt)), None, S.V, S.F, method)
    assert np.array_equal(searched, geodesic_errors(p2p, gt, np.arange(len(gt)), D))
    assert np.array_equal(searched, D[p2p[: len(gt)], gt]) and searched.min() == 0 and searched.max() > 0.3
    # a pair job's maps of every k, searched at once; a map not among them is searched when asked
    other, third = np.roll(p2p, 5), rng.integers(0, S.n, S.n)
    together = error_distances(S.V, S.F, gt, np.arange(len(gt)), [p2p, other], method)
    for m in (p2p, other, third):
        assert np.array_equal(geodesic_errors(m, gt, np.arange(len(gt)), together), D[m[: len(gt)], gt])
    if method == "exact":
        return  # its rows for the locality metrics are the matrix's columns: one function, geodesics_from
    Phi = lb_basis(S.V, S.F, 20, S.mass, S.stiffness)[1]
    rows = None if method == "edges" else (lambda idx: geodesics_from(S.V, S.F, idx, method=method).T)
    stored, computed = embedding_metrics(Phi, D), embedding_metrics(Phi, rows, mesh=(S.V, S.F))
    assert all(np.array_equal(stored[m], computed[m]) for m in ("dis", "egdc", "mgd"))


def test_limit_cuts_every_backend_at_the_same_radius():
    V, F, _, src, E = plane(21)
    for method in METHODS:
        D = geodesics_from(V, F, src, method=method, limit=0.3)
        assert np.isinf(D[E > 0.5]).all() and np.isfinite(D[E < 0.2]).all(), method


def test_pcgau_from_heat_or_exact_geodesics_is_an_orthonormal_basis_of_its_own(tmp_path):
    from pcgau import registry
    from pcgau.geometry.shape import load_shape
    from pcgau.pipeline import basis

    S = load_shape(write_off(tmp_path / "t.off", *torus(24, 18)))
    A = S.mass
    atoms = {g: basis(S, "pcgau", k=12, q=60, sigma=0.05, geodesics=g) for g in METHODS}
    for g, Phi in atoms.items():
        assert np.abs(Phi.T @ A @ Phi - np.eye(12)).max() < 1e-10, g
    assert np.array_equal(atoms["heat"], basis(S, "pcgau", k=12, q=60, sigma=0.05))  # the default on a mesh: heat
    assert np.array_equal(atoms["heat"], basis(S, "pcgau", k=12, q=60, sigma=0.05, geodesics="auto"))
    assert np.abs(atoms["heat"] - atoms["edges"]).max() > 1e-3
    spec = registry.basis("pcgau")
    assert spec.file_slug() == "pcgau_q1000_s0.03_n1"  # the default's files: no backend in the name
    assert spec.file_slug({"geodesics": "exact"}) == "pcgau_q1000_s0.03_n1_gexact"
    assert spec.from_slug("pcgau_q1000_s0.05_n1_gheat")["geodesics"] == "heat"
    assert spec.from_slug("pcgau_q1000_s0.05_n1")["geodesics"] == "auto"
    assert spec.from_slug("pcgau_q1000_s0.05_n1_gedges")["geodesics"] == "edges"
    assert spec.from_slug("pcgau_q1000_s0.05_n1_gauto") is None  # one name per setting


def test_evaluate_with_each_backend_matches_the_matrix_and_the_cli(tmp_path, cli):
    """pcgau.pipeline.evaluate(geodesics=...) gives the errors of that backend's matrix, and
    ``pcgau match --evaluation-geodesics`` prints the same AGE."""
    from pcgau import pipeline
    from pcgau.geometry.correspondence import Correspondence
    from pcgau.geometry.shape import load_shape

    V, F = torus(20, 15)
    a = write_off(tmp_path / "a.off", V, F)
    M = load_shape(a)
    corr = Correspondence.identity(M.n, M.n)
    p2p = np.roll(np.arange(M.n), 7)  # a map 7 vertices off along the torus
    ages = {}
    for g in METHODS:
        err, ages[g] = pipeline.evaluate(M, p2p, corr, geodesics=g)
        D = geodesic_matrix(M.V, M.F, method=g)  # float32: the evaluation's distances
        assert np.array_equal(err, D[p2p, np.arange(M.n)]), g
        code, stdout, stderr = cli("match", a, a, "--method", "gt", "--k", "10", "--q", "40",
                                   "--evaluation-geodesics", g, "--correspondence", "identity", "identity")  # fmt: skip
        out = json.loads(stdout.strip().splitlines()[-1])
        assert (
            code == 0
            and out["evaluation_geodesics"] == g
            and out["age"] == pytest.approx(pipeline.evaluate(M, np.arange(M.n), corr, geodesics=g)[1], abs=1e-12)
        )
    assert ages["edges"] > ages["exact"] and ages["heat"] != ages["exact"]


def test_a_bad_backend_is_refused_with_one_line(tmp_path, cli):
    from pcgau import pipeline
    from pcgau.geometry.correspondence import Correspondence
    from pcgau.geometry.shape import load_shape

    V, F = torus(12, 10)
    with pytest.raises(InputError, match="^method: must be one of edges, heat, exact, got 'fmm'$"):
        geodesics_from(V, F, [0], method="fmm")
    S = load_shape(write_off(tmp_path / "t.off", V, F))
    with pytest.raises(InputError, match="^geodesics: must be one of edges, heat, exact, got 'fast'$"):
        pipeline.evaluate(S, np.arange(S.n), Correspondence.identity(S.n, S.n), geodesics="fast")
    with pytest.raises(InputError, match="^geodesics: must be one of auto, edges, heat, exact"):
        pipeline.basis(S, "pcgau", k=5, q=20, geodesics="dijkstra")
    a = write_off(tmp_path / "a.off", V, F)
    code, _, stderr = cli("match", a, a, "--method", "gt", "--evaluation-geodesics", "fmm")
    assert (
        code == 2
        and len(stderr.strip().splitlines()) == 1
        and "--evaluation-geodesics: invalid choice: 'fmm'" in stderr
    )


def test_the_config_refuses_a_bad_evaluation_geodesics_with_one_line():
    from pcgau import workflow as wfc
    from pcgau.workflow.config import ConfigError

    with pytest.raises(
        ConfigError, match="^config evaluation.geodesics: must be one of edges, heat, exact, got 'fmm'$"
    ):
        wfc.make_plan({"evaluation": {"geodesics": "fmm"}, "datasets": {}}, check_meshes=False)
    with pytest.raises(
        ConfigError, match="^config bases.pcgau.geodesics: must be one of auto, edges, heat, exact, got 'fmm'$"
    ):
        wfc.make_plan({"bases": {"pcgau": {"geodesics": "fmm"}}, "datasets": {}}, check_meshes=False)
