"""The geodesics backends (edges, heat, exact) against known answers, and the settings that pick
them: PC-GAU's ``geodesics`` and the evaluation's ``geodesics`` (library, command line, config)."""

import json

import numpy as np
import pytest

from meshes import grid, torus, write_off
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
    assert np.array_equal(atoms["edges"], basis(S, "pcgau", k=12, q=60, sigma=0.05))  # the default: unchanged
    assert np.abs(atoms["heat"] - atoms["edges"]).max() > 1e-3
    spec = registry.basis("pcgau")
    assert spec.file_slug() == "pcgau_q1000_s0.05_n1"  # the default's files keep their names
    assert spec.file_slug({"geodesics": "exact"}) == "pcgau_q1000_s0.05_n1_gexact"
    assert spec.from_slug("pcgau_q1000_s0.05_n1_gheat")["geodesics"] == "heat"
    assert spec.from_slug("pcgau_q1000_s0.05_n1")["geodesics"] == "edges"
    assert spec.from_slug("pcgau_q1000_s0.05_n1_gedges") is None  # one name per setting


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
        D = geodesic_matrix(M.V, M.F, dtype=np.float64, method=g)
        assert np.allclose(err, D[p2p, np.arange(M.n)], rtol=1e-12), g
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
    with pytest.raises(InputError, match="^geodesics: must be one of edges, heat, exact"):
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
        ConfigError, match="^config bases.pcgau.geodesics: must be one of edges, heat, exact, got 'fmm'$"
    ):
        wfc.make_plan({"bases": {"pcgau": {"geodesics": "fmm"}}, "datasets": {}}, check_meshes=False)
