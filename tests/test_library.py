"""The library's building blocks on small generated meshes, against brute force or theory."""

import numpy as np
import pytest
import scipy.io
import scipy.sparse.csgraph as csgraph
from scipy.spatial import cKDTree

import pcgau
from meshes import lumpy_torus, torus, write_off
from pcgau.bases import pcgau as bases
from pcgau.evaluation import metrics
from pcgau.geometry import geodesics
from pcgau.matching import descriptors, fmaps


@pytest.fixture(scope="module")
def mesh():
    V, F = torus(30, 18)
    return pcgau.normalize_area(V, F), F


def test_normalization_mass_and_stiffness(mesh):
    V, F = mesh
    A, S = pcgau.massmatrix(V, F), pcgau.cotmatrix(V, F)
    assert np.isclose(A.diagonal().sum(), 1.0)
    assert np.allclose(np.asarray(S.sum(axis=1)).ravel(), 0, atol=1e-10)
    assert abs(S - S.T).max() < 1e-12
    f = np.random.default_rng(0).standard_normal(len(V))
    assert f @ S @ f > 0
    # the Dirichlet energy of a linear function x on a closed surface is the area-weighted
    # squared norm of its tangential gradient: positive and bounded by the area (=1)
    x = V[:, 0]
    assert 0 < x @ S @ x <= 1.0 + 1e-9


def test_loaders_preserve_vertex_order(tmp_path, mesh):
    V, F = mesh
    off = write_off(tmp_path / "m.off", V, F)
    V1, F1 = pcgau.load_mesh(off)
    assert np.allclose(V1, V) and np.array_equal(F1, F)
    for name, data in [
        ("vert.mat", {"S": {"VERT": V, "TRIV": F + 1}}),
        ("xyz.mat", {"surface": {"X": V[:, 0], "Y": V[:, 1], "Z": V[:, 2], "TRIV": F + 1}}),
    ]:
        scipy.io.savemat(tmp_path / name, data)
        V2, F2 = pcgau.load_mesh(tmp_path / name)
        assert np.allclose(V2, V) and np.array_equal(F2, F)
    import pymeshlab

    for ext in ("ply", "obj"):
        ms = pymeshlab.MeshSet()
        ms.add_mesh(pymeshlab.Mesh(V, F.astype(np.int32)))
        ms.save_current_mesh(str(tmp_path / f"m.{ext}"))
        V3, F3 = pcgau.load_mesh(tmp_path / f"m.{ext}")
        assert np.allclose(V3, V, atol=1e-6) and np.array_equal(F3, F)


def test_plain_off_is_read_without_pymeshlab_to_the_same_arrays(tmp_path, mesh):
    """A plain OFF file is parsed here; anything else (comments, colours, quads, counts on the
    OFF line, a face pymeshlab would drop) goes to pymeshlab as before."""
    from pcgau.geometry import meshfile
    from pcgau.geometry.load import _load_pymeshlab

    V, F = mesh
    plain = write_off(tmp_path / "plain.off", V, F)
    V1, F1 = meshfile.read_plain_off(plain)
    V2, F2 = _load_pymeshlab(str(plain), ".off")
    assert np.array_equal(V1, V2) and np.array_equal(F1, F2) and F1.dtype == F2.dtype == np.int64
    text = plain.read_text().splitlines()
    others = {
        "comment": ["OFF", "# made by hand"] + text[1:],
        "counts_on_off_line": [f"OFF {text[1]}"] + text[2:],
        "colour": text[:-1] + [text[-1] + " 255 0 0"],
        "quad": text[:-1] + ["4 0 1 2 3"],
        "repeated_vertex": text[:-1] + ["3 0 0 1"],
        "coff": ["COFF"] + text[1:],
    }
    for name, lines in others.items():
        path = tmp_path / f"{name}.off"
        path.write_text("\n".join(lines) + "\n")
        assert meshfile.read_plain_off(path) is None, name
    V3, F3 = pcgau.load_mesh(tmp_path / "counts_on_off_line.off")  # pymeshlab reads it: the same mesh
    assert np.array_equal(V3, V1) and np.array_equal(F3, F1)


def test_load_normalizes_to_unit_area_by_scaling_only(tmp_path, mesh):
    V, F = mesh
    path = write_off(tmp_path / "big.off", 3.0 * V + 1.0, F)
    V1, _ = pcgau.load_mesh(path, normalize=True)
    assert np.isclose(pcgau.face_areas(V1, F).sum(), 1.0)
    assert np.allclose(V1, (3.0 * V + 1.0) / 3.0)


def test_fps_is_deterministic_and_spread(mesh):
    V, F = mesh
    a, b = pcgau.fps_euclidean(V, 40), pcgau.fps_euclidean(V, 40)
    assert np.array_equal(a, b) and len(np.unique(a)) == 40
    # each new point is the farthest from the previous ones
    d = np.linalg.norm(V[:, None] - V[a[:10]][None], axis=2)
    assert np.isclose(d.min(axis=1).max(), np.linalg.norm(V[a[10]] - V[a[:10]], axis=1).min())
    g = pcgau.fps_geodesic(V, F, 40)
    assert len(np.unique(g)) == 40 and np.array_equal(g, pcgau.fps_geodesic(V, F, 40))
    r = pcgau.random_sample(len(V), 40, seed=3)
    assert np.array_equal(r, pcgau.random_sample(len(V), 40, seed=3)) and len(np.unique(r)) == 40


def test_geodesics_parallel_equals_scipy(mesh):
    V, F = mesh
    G = geodesics.edge_graph(V, F)
    src = np.arange(0, len(V), 7)
    ref = csgraph.dijkstra(G, directed=False, indices=src).T
    assert np.allclose(geodesics.geodesics_from(V, F, src, workers=2), ref)
    assert np.allclose(geodesics.geodesics_from(V, F, src, workers=1), ref)
    full = geodesics.geodesic_matrix(V, F)
    assert full.dtype == np.float32 and np.allclose(full, csgraph.dijkstra(G, directed=False), atol=1e-6)
    rng = np.random.default_rng(0)
    a, b = rng.integers(0, len(V), 300), rng.integers(0, len(V), 300)
    assert np.allclose(geodesics.geodesic_pairs(V, F, a, b), full[a, b], atol=1e-6)


def test_grid_finds_every_vertex_of_the_box_and_the_subgraph_is_scipys():
    """The local searches' vertex grid: the ids inside a box grown by a radius (smaller and
    larger than a cube, at the mesh's corners and far outside), as a pass over every vertex
    finds them; and the subgraph equals scipy's ``G[sub][:, sub]``, array for array."""
    V, F = lumpy_torus()
    G = geodesics.edge_graph(V, F)
    grid = geodesics._Grid(V, side=0.3)
    rng = np.random.default_rng(3)
    local = np.full(len(V), -1)
    for radius in (0.0, 0.05, 0.3, 0.7, 5.0):
        for _ in range(20):
            points = V[rng.choice(len(V), rng.integers(1, 6))]
            lo, hi = points.min(axis=0) - radius, points.max(axis=0) + radius
            sub = grid.within(points, radius)
            assert np.array_equal(sub, np.flatnonzero(np.all((V >= lo) & (V <= hi), axis=1)))
            local[sub] = np.arange(len(sub))
            mine, ref = geodesics._subgraph(G, sub, local), G[sub][:, sub]
            assert all(np.array_equal(getattr(mine, k), getattr(ref, k)) for k in ("indptr", "indices", "data"))
            local[sub] = -1
    assert len(grid.within(V[:1] + 100.0, 1.0)) == 0


@pytest.mark.slow
def test_geodesic_pairs_exact_for_near_and_far_pairs():
    """The bounded local searches and the unbounded fallback together give exact distances,
    for a map that is mostly a few edges off with some pairs across the shape, and ``inf``
    between two components."""
    from pcgau import synthetic

    V, F = synthetic.make_template(resolution=3000)
    V = pcgau.normalize_area(V, F)
    G = geodesics.edge_graph(V, F)
    rng = np.random.default_rng(1)
    b = np.arange(len(V))
    a = b.copy()
    for _ in range(4):  # a random walk of 4 steps along edges
        step = G.indices[G.indptr[a] + rng.integers(0, np.diff(G.indptr)[a])]
        a = np.where(rng.random(len(a)) < 0.7, step, a)
    far = rng.random(len(a)) < 0.05
    a[far] = rng.integers(0, len(V), far.sum())
    ref = csgraph.dijkstra(G, directed=False)[a, b]
    got = geodesics.geodesic_pairs(V, F, a, b, graph=G)
    assert np.abs(got - ref).max() < 1e-12
    # two copies side by side: pairs across them are unreachable
    V2, F2 = np.vstack([V, V + [10.0, 0, 0]]), np.vstack([F, F + len(V)])
    d = geodesics.geodesic_pairs(V2, F2, np.array([0, 0]), np.array([1, len(V) + 1]))
    assert np.isfinite(d[0]) and np.isinf(d[1])


def test_pcgau_basis_is_orthonormal_deterministic_and_matches_svd(mesh):
    V, F = mesh
    A = pcgau.massmatrix(V, F)
    Phi, centers = pcgau.pc_gau_basis(V, F, A, q=100, sigma=0.05, k=30, return_centers=True, geodesics="edges")
    assert Phi.shape == (len(V), 30)
    assert metrics.orthonormality_error(Phi, A) <= 1e-10
    assert np.array_equal(Phi, pcgau.pc_gau_basis(V, F, A, q=100, sigma=0.05, k=30, geodesics="edges"))
    # the same subspace as the area-weighted SVD of the (normalized) Gaussians
    a = A.diagonal()
    D = geodesics.geodesics_from(V, F, centers)
    G = np.exp(-(D**2) / 0.05)
    G /= np.sqrt(a @ G**2)
    U = np.linalg.svd(np.sqrt(a)[:, None] * G, full_matrices=False)[0][:, :30] / np.sqrt(a)[:, None]
    overlap = np.abs(Phi.T @ (a[:, None] * U))
    assert np.allclose(np.diag(overlap)[:20], 1, atol=1e-6)
    # k = q uses the whole span and stays orthonormal
    full = bases.pc_gau_from_geodesics(D, A, 0.05, k=100)
    assert metrics.orthonormality_error(full, A) <= 1e-8


def test_per_vertex_sigma_and_validation(mesh):
    V, F = mesh
    A = pcgau.massmatrix(V, F)
    c = pcgau.fps_euclidean(V, 50)
    D = geodesics.geodesics_from(V, F, c)
    same = bases.pc_gau_from_geodesics(D, A, np.full(len(V), 0.05), 20, centers=c)
    assert np.allclose(same, bases.pc_gau_from_geodesics(D, A, 0.05, 20))
    for bad, what in [(dict(sigma=0.0), "sigma"), (dict(sigma=-1), "sigma"), (dict(k=51), "k")]:
        kw = dict(sigma=0.05, k=20) | bad
        with pytest.raises(pcgau.InputError, match=what):
            bases.pc_gau_from_geodesics(D, A, kw["sigma"], kw["k"])
    with pytest.raises(pcgau.InputError, match="q"):
        pcgau.pc_gau_basis(V, F, A, q=len(V) + 1, k=10)


def test_lb_basis_solves_the_generalized_problem(mesh):
    V, F = mesh
    A, S = pcgau.massmatrix(V, F), pcgau.cotmatrix(V, F)
    evals, Phi = pcgau.lb_basis(V, F, 20)
    assert metrics.orthonormality_error(Phi, A) <= 1e-10
    assert np.allclose(S @ Phi, (A @ Phi) * evals, atol=1e-8 * evals[-1])
    assert abs(evals[0]) < 1e-9 and np.all(np.diff(evals) >= -1e-10)


def test_sign_convention_is_intrinsic(mesh):
    V, F = mesh
    A = pcgau.massmatrix(V, F)
    Phi = pcgau.pc_gau_basis(V, F, A, q=80, k=15)
    flipped = pcgau.sign_convention(-Phi, A)
    assert np.array_equal(flipped, Phi)


def test_nearest_neighbors_is_exact():
    rng = np.random.default_rng(0)
    X, Y = rng.standard_normal((2000, 40)), rng.standard_normal((1500, 40))
    assert np.array_equal(pcgau.nearest_neighbors(X, Y), cKDTree(X).query(Y)[1])


def test_identity_map_gives_identity_fmap_and_zoomout_keeps_it(mesh):
    V, F = mesh
    A = pcgau.massmatrix(V, F)
    Phi = pcgau.pc_gau_basis(V, F, A, q=120, k=40)
    idx = np.arange(len(V))
    C = pcgau.fmap_from_p2p(idx, Phi, Phi, A)
    assert np.allclose(C, np.eye(40), atol=1e-10)
    assert np.array_equal(pcgau.p2p_from_fmap(C, Phi, Phi), idx)
    C2, p2p = pcgau.zoomout(np.eye(10), Phi, Phi, A, k=40)
    assert C2.shape == (40, 40) and np.array_equal(p2p, idx)
    # sparse pairs by least squares recover the same C
    Cs = pcgau.fmap_from_pairs(idx[::2], idx[::2], Phi, Phi)
    assert np.allclose(Cs, np.eye(40), atol=1e-8)


def test_zoomout_sizes_are_the_runs_to_each_size(mesh):
    """One ZoomOut run gives the (C, p2p) of the runs to every smaller size on its way, bit for
    bit, and a size a larger step jumps over gets its own run (the workflow's batched maps)."""
    V, F = mesh
    A = pcgau.massmatrix(V, F)
    Phi = pcgau.pc_gau_basis(V, F, A, q=120, k=40)
    C0 = np.linalg.qr(np.random.default_rng(1).standard_normal((8, 8)))[0]  # a wrong start: maps change on the way
    ks = [40, 8, 25, 13]
    for step in (1, 4):
        runs = fmaps.zoomout_sizes(C0, Phi, Phi, A, ks, step=step)
        for k, (C, p2p) in zip(ks, runs):
            C1, p1 = pcgau.zoomout(C0, Phi, Phi, A, k=k, step=step)
            assert C.shape == (k, k) and np.array_equal(C, C1) and np.array_equal(p2p, p1), (step, k)
    assert not np.array_equal(runs[1][1], runs[0][1])  # the map at 8 is not the one at 40: the run went somewhere


@pytest.mark.slow
def test_no17_and_zoomout_on_a_deformed_pair():
    """NO17 with landmarks finds a good map between an asymmetric torus and a stretched copy
    (non-isometric, same connectivity, ground truth = identity), for both bases."""
    from pcgau.geometry.shape import Shape
    from pcgau.pipeline import match

    def shape(stretch):
        V, F = lumpy_torus(stretch=stretch)
        V = pcgau.normalize_area(V, F)
        return Shape("t", V, F, pcgau.massmatrix(V, F), pcgau.cotmatrix(V, F))

    M, N = shape((1.0, 1.0, 1.0)), shape((1.2, 0.85, 1.3))
    D = geodesics.geodesic_matrix(M.V, M.F)
    idx = np.arange(M.n)
    lm = pcgau.fps_euclidean(M.V, 6)
    from pcgau.geometry.correspondence import Correspondence

    corr = Correspondence.identity(M.n, N.n)
    scale = D.max()
    for kind in ("pcgau", "lb"):
        PM = pcgau.pc_gau_basis(M.V, M.F, M.mass, q=150, k=30) if kind == "pcgau" else M.lb(30)[1]
        PN = pcgau.pc_gau_basis(N.V, N.F, N.mass, q=150, k=30) if kind == "pcgau" else N.lb(30)[1]
        ages = {}
        for method in ("gt", "no17", "zoomout"):
            _, p2p = match(M, N, PM, PN, method, corr, (lm, lm), k=30, k0=10, n_lb=60)
            ages[method] = metrics.age(D[p2p, idx])
        # measured: gt 6e-4 / 5e-5, no17 8e-3 / 1e-2, zoomout 8e-4 / 2.7e-2 (PC-GAU / LB)
        assert ages["gt"] < 0.005 * scale, (kind, ages)
        assert ages["no17"] < 0.03 * scale, (kind, ages)
        assert ages["zoomout"] < 0.05 * scale, (kind, ages)


def brute_force_locality(Phi, D, s, t):
    """The reference code's loops, verbatim in numpy: one vertex at a time, full sorts."""
    n = len(Phi)
    dis, egdc, mgd = np.empty(n), np.empty(n), np.empty(n)
    for x in range(n):
        emb = np.linalg.norm(Phi - Phi[x], axis=1)
        order = np.argsort(emb, kind="stable")
        order = np.concatenate([[x], order[order != x]])
        y = order[1]
        dis[x] = emb[y] / D[x, y]
        egdc[x] = np.corrcoef(emb[order[:s]], D[x, order[:s]])[0, 1]
        mgd[x] = D[x, order[:t]].mean() / np.sort(D[x])[:t].mean()
    return dis, egdc, mgd


def test_embedding_metrics_match_brute_force(mesh):
    V, F = mesh
    A = pcgau.massmatrix(V, F)
    Phi = pcgau.pc_gau_basis(V, F, A, q=100, k=20)
    D = geodesics.geodesic_matrix(V, F).astype(np.float64)
    got = metrics.embedding_metrics(Phi, D, s=30, t=5, chunk=97)
    ref = brute_force_locality(Phi, D, 30, 5)
    for name, r in zip(("dis", "egdc", "mgd"), ref):
        assert np.allclose(got[name], r, rtol=1e-8), name
    rows = metrics.embedding_metrics(Phi, lambda idx: D[idx], s=30, t=5)
    assert np.allclose(rows["egdc"], got["egdc"])
    # bounded searches instead of float64 rows: the same values (to rounding: other paths of equal length)
    exact = metrics.embedding_metrics(Phi, geodesics.geodesic_matrix(V, F, dtype=np.float64), s=30, t=5)
    local = metrics.embedding_metrics(Phi, mesh=(V, F), s=30, t=5, chunk=97)
    for name in got:
        assert np.allclose(local[name], exact[name], rtol=1e-12, atol=0), name


def test_embedding_metrics_sizes_are_the_metrics_at_each_k(mesh):
    """One call for several k (the workflow's shape_metrics job) gives each k's values bit for bit:
    with a float32 matrix (as stored), float64 rows by a callable, and bounded searches."""
    V, F = mesh
    Phi = pcgau.pc_gau_basis(V, F, pcgau.massmatrix(V, F), q=100, k=24)
    D32 = geodesics.geodesic_matrix(V, F)
    ks = [24, 8, 16]
    for geo, kw in ((D32, {}), (lambda idx: D32[idx].astype(np.float64), {}), (None, {"mesh": (V, F)})):
        together = metrics.embedding_metrics_sizes(Phi, ks, geo, s=30, t=5, chunk=97, **kw)
        for k, got in zip(ks, together):
            alone = metrics.embedding_metrics(Phi[:, :k], geo, s=30, t=5, chunk=97, **kw)
            assert all(np.array_equal(got[name], alone[name]) for name in alone), k
    assert not np.array_equal(together[0]["egdc"], together[1]["egdc"])  # the sizes do differ


def test_nearest_distances_are_the_smallest_of_each_row(mesh):
    V, F = mesh
    D = geodesics.geodesic_matrix(V, F, dtype=np.float64)
    src = np.array([0, 7, 100, len(V) - 1])
    for t in (1, 10, 60):
        got = geodesics.nearest_distances(V, F, src, t)
        assert got.shape == (4, t) and np.allclose(got, np.sort(D[src], axis=1)[:, :t], rtol=1e-12, atol=0)
    # a component smaller than t: its missing distances are inf
    V2, F2 = np.vstack([V, V[F[0]] + 10.0]), np.vstack([F, [[len(V), len(V) + 1, len(V) + 2]]])
    d = geodesics.nearest_distances(V2, F2, np.array([0, len(V)]), 5)
    assert np.isfinite(d[0]).all() and np.isfinite(d[1, :3]).all() and np.isinf(d[1, 3:]).all()


def test_dirichlet_energy_orthonormality_and_approximation(mesh):
    V, F = mesh
    A, S = pcgau.massmatrix(V, F), pcgau.cotmatrix(V, F)
    evals, Phi = pcgau.lb_basis(V, F, 30)
    assert np.allclose(metrics.dirichlet_energy(Phi, S, A), evals, atol=1e-8 * evals[-1])
    assert metrics.orthonormality_error(2 * Phi, A) == pytest.approx(3.0)
    funcs = metrics.test_functions(V, F, count=3)
    assert funcs.shape == (len(V), 9)
    err_small, err_big = metrics.approximation_error(Phi[:, :10], A, funcs), metrics.approximation_error(Phi, A, funcs)
    assert np.all(err_big <= err_small + 1e-12) and np.all(err_big >= 0)
    assert np.allclose(metrics.approximation_error(Phi, A, Phi[:, 3]), 0, atol=1e-10)
    assert metrics.relative_error(0.8, 1.0) == pytest.approx(-0.2)


def test_descriptors(mesh):
    V, F = mesh
    A = pcgau.massmatrix(V, F)
    evals, Phi = pcgau.lb_basis(V, F, 50)
    w = pcgau.wks(evals, Phi, 20)
    assert w.shape == (len(V), 20) and (w > 0).all()
    h = pcgau.heat_kernel_maps(evals, Phi, [0, 10], 7)
    assert h.shape == (len(V), 14)
    # for the shortest time a heat kernel map peaks at its landmark or a neighbour of it
    # (50 eigenpairs cannot resolve a single vertex)
    G = geodesics.edge_graph(V, F)
    for col, lm in ((0, 0), (7, 10)):
        peak = np.argmax(h[:, col])
        assert peak == lm or G[lm, peak] > 0
    coef = pcgau.project(w, Phi, A)
    assert np.allclose(Phi @ coef, w, atol=0.05 * np.abs(w).max())


def test_multiplication_operators_match_the_definition(mesh):
    V, F = mesh
    A = pcgau.massmatrix(V, F)
    Phi = pcgau.pc_gau_basis(V, F, A, q=60, k=12)
    funcs = np.random.default_rng(1).standard_normal((len(V), 5))
    a = A.diagonal()
    ref = np.stack([Phi.T @ ((a * f)[:, None] * Phi) for f in funcs.T])
    assert np.allclose(descriptors.multiplication_operators(Phi, A, funcs, block_bytes=8 * 144 * 37), ref, atol=1e-12)
