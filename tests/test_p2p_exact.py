"""Exact nearest neighbours (``pcgau.matching.p2p``): both search paths return what a float64
brute-force search returns, on generated point sets and on real spectral embeddings."""

import numpy as np
import pytest
from scipy.spatial import cKDTree

from pcgau import synthetic
from pcgau.geometry import laplacian, mesh
from pcgau.matching import p2p


def reference(X, Y):
    """The float64 brute force: ``argmin_j |x_j|^2 - 2 x_j.y`` over every point."""
    xx = (X * X).sum(1)
    return np.concatenate([np.argmin(xx - 2.0 * Y[s : s + 512] @ X.T, axis=1) for s in range(0, len(Y), 512)])


def sheet(n, d, seed, noise=0.0):
    """``n`` points of a smooth two-dimensional sheet in ``d`` dimensions (like a spectral
    embedding of a surface: cosines of a 2-D parameter), optionally with noise."""
    rng = np.random.default_rng(seed)
    uv = rng.random((n, 2)) * 2 * np.pi
    freq = rng.integers(-4, 5, size=(d, 2))
    X = np.cos(uv @ freq.T + rng.random(d) * 2 * np.pi)
    return X + noise * rng.standard_normal(X.shape)


@pytest.mark.parametrize("search", [p2p._brute, p2p._pruned])
def test_both_paths_equal_brute_force_on_a_noisy_sheet(search):
    X, Y = sheet(3000, 30, 0), sheet(2500, 30, 1, noise=0.05)
    assert np.array_equal(search(X, Y), cKDTree(X).query(Y)[1])


@pytest.mark.parametrize("search", [p2p._brute, p2p._pruned])
def test_near_ties_beyond_float32_are_decided_in_float64(search):
    """Points closer together than float32 can tell: the float32 product alone would pick
    the first copy; the re-check must find the truly nearest one."""
    rng = np.random.default_rng(2)
    base = sheet(1500, 20, 3) * 50.0  # large norms: float32 resolution ~1e-5 on |x|^2 ~ 1e4
    shift = 1e-5 * rng.standard_normal(base.shape)
    X = np.vstack([base, base + shift])
    Y = base + 0.9 * shift  # each query is nearer its second, shifted copy
    got = search(X, Y)
    assert np.array_equal(got, reference(X, Y))
    assert np.array_equal(got, np.arange(1500) + 1500)


@pytest.mark.parametrize("search", [p2p._brute, p2p._pruned])
def test_exact_duplicates_go_to_the_lowest_index(search):
    X = sheet(800, 12, 4)
    X = np.vstack([X, X[::-1]])  # every point twice
    Y = X[:800] + 1e-3
    got = search(X, Y)
    assert np.array_equal(got, np.arange(800))


def test_settle_decides_near_ties_the_same_way_for_every_copy():
    """The product form rounds by a point's place in a BLAS block (two copies of a point can
    differ by an ulp there, as on AMD Zen 3); near-ties are settled by sum((x - y)^2), equal for
    copies, so the lowest index wins whatever order the candidates come in."""
    rng = np.random.default_rng(8)
    X = rng.standard_normal((6, 5))
    X[4] = X[1]
    Y = X[[1, 3]] + 1e-9
    q, j = p2p._settle(X, Y, np.array([0, 0, 0, 1, 1]), np.array([4, 1, 2, 3, 5]))
    assert q.tolist() == [0, 1] and j.tolist() == [1, 3]


def test_pruned_falls_back_when_nothing_can_be_pruned():
    """Isotropic Gaussian clouds in 40-d (no sheet): the pruned search gives up on
    clusters and still returns the exact answer."""
    rng = np.random.default_rng(5)
    X, Y = rng.standard_normal((3000, 40)), rng.standard_normal((2000, 40))
    assert np.array_equal(p2p._pruned(X, Y), cKDTree(X).query(Y)[1])


def test_nearest_neighbors_takes_the_pruned_path_above_the_threshold(monkeypatch):
    X, Y = sheet(2000, 16, 6), sheet(2000, 16, 7, noise=0.02)
    calls = []
    monkeypatch.setattr(p2p, "_pruned", lambda *a: calls.append(1) or p2p._brute(*a))
    monkeypatch.setattr(p2p, "BRUTE_PAIRS", 1_000_000)
    p2p.nearest_neighbors(X, Y)
    assert calls == [1]


def test_far_points_do_not_make_every_point_tie(monkeypatch):
    """A few points far out (a partial fit's C sends a whole's missing region there: squared
    norms of 1e19 on TOSCA_r michael12 -> michael11-holes) would set every query's rounding
    bound, every point would tie and the re-check would hold n x m pairs (1.7 GB there): they are
    searched apart, the answer is the brute force's, and only a few near-ties are re-checked."""
    X, Y = sheet(3000, 30, 9), sheet(2000, 30, 10, noise=0.05)
    X[::300] *= 1e9  # 10 points far out
    settled = []
    real = p2p._settle
    monkeypatch.setattr(p2p, "_settle", lambda X_, Y_, q, j: settled.append(len(q)) or real(X_, Y_, q, j))
    got = p2p.nearest_neighbors(X, Y)
    assert np.array_equal(got, cKDTree(X).query(Y)[1])
    assert sum(settled) < 0.01 * len(X) * len(Y)
    # queries beside a far point find it: they are searched again among all points
    Y[:5] = X[300] * (1 + 1e-6)
    got = p2p.nearest_neighbors(X, Y)
    assert got[:5].tolist() == [300] * 5 and np.array_equal(got, reference(X, Y))


def check_both_paths(X, Y, where):
    ref = reference(X, Y)
    assert np.array_equal(p2p._brute(X, Y), ref), where
    assert np.array_equal(p2p._pruned(X, Y), ref), where


@pytest.mark.slow
def test_real_embeddings_faust_and_centaur(real):
    """GT functional maps at k=60, PC-GAU and LB, on FAUST 000->020 and TOSCA centaur
    0->1 (15768 vertices, above the pruning threshold), and on FAUST a noisy k=20 map like
    ZoomOut's first steps: both paths equal the float64 brute force."""
    for a, b in (("faust/tr_reg_000.off", "faust/tr_reg_020.off"), ("tosca/centaur0.off", "tosca/centaur1.off")):
        N = real.shape(b)
        idx = np.arange(N.n)
        for PM, PN in ((real.pcgau_basis(a), real.pcgau_basis(b)), (real.lb_basis(a), real.lb_basis(b))):
            C = p2p.fmap_from_p2p(idx, PM, PN, N.mass)
            check_both_paths(PM @ C.T, PN, (a, 60))
            if a.startswith("faust"):
                C20 = C[:20, :20] + 0.02 * np.random.default_rng(0).standard_normal((20, 20))
                check_both_paths(PM[:, :20] @ C20.T, PN[:, :20], (a, 20))


@pytest.mark.slow
def test_a_63k_vertex_pair_equals_brute_force(real):
    """TOSCA centaur 0 and 1 subdivided once (63066 vertices, same connectivity), LB k=20
    and the GT functional map: ``nearest_neighbors`` (the pruned path) equals the float64
    brute force on 4000 random queries."""
    M, N = real.shape("tosca/centaur0.off"), real.shape("tosca/centaur1.off")
    V, F = synthetic.subdivide(M.V, M.F, 1)
    P, _ = synthetic.subdivide(N.V, N.F, 1)
    V, P = mesh.normalize_area(V, F), mesh.normalize_area(P, F)
    assert len(V) > 60_000
    _, PM = laplacian.lb_basis(V, F, 20)
    _, PN = laplacian.lb_basis(P, F, 20)
    C = p2p.fmap_from_p2p(np.arange(len(V)), PM, PN, laplacian.massmatrix(P, F))
    Y = PN[np.random.default_rng(1).choice(len(P), 4000, replace=False)]
    X = PM @ C.T
    assert len(X) * len(Y) > p2p.BRUTE_PAIRS
    assert np.array_equal(p2p.nearest_neighbors(X, Y), reference(X, Y))
