"""Point clouds (``pcgau.geometry.cloud``): reading, operators, geodesics, bases, maps and bad
input, on small synthetic clouds made from the tori of :mod:`meshes` (the fast subset)."""

import warnings

import numpy as np
import pytest
from scipy.sparse.csgraph import connected_components, dijkstra

import pcgau
from harness import warning_lines
from meshes import torus, write_off
from pcgau.errors import InputError, MeshNote
from pcgau.geometry.cloud import NO_FACES, knn_graph
from pcgau.geometry.correspondence import Correspondence
from pcgau.geometry.geodesics import edge_graph, geodesic_pairs
from pcgau.geometry.mesh import normalize_area, validate_mesh
from pcgau.geometry.shape import load_shape
from pcgau.pipeline import basis, evaluate, match
from pcgau.synthetic.clouds import cloud_vts, mesh_to_cloud, write_cloud, write_clouds


@pytest.fixture(scope="module")
def tori(tmp_path_factory):
    """A torus and a bent copy (one vertex order), as meshes and as clouds (``.xyz``)."""
    folder = tmp_path_factory.mktemp("clouds")
    out = {}
    for name, bend in (("a", 0.0), ("b", 0.4)):
        V, F = torus(40, 24, bend=bend)
        out[f"{name}_mesh"] = write_off(folder / f"{name}.off", V, F)
        write_cloud(str(folder / f"{name}.xyz"), V)
        out[f"{name}_cloud"] = folder / f"{name}.xyz"
    return out


@pytest.mark.parametrize("ext", ["xyz", "off", "ply", "txt"])
def test_clouds_read_exactly_from_every_format(tmp_path, ext):
    V, _ = torus()
    path = str(tmp_path / f"c.{ext}")
    write_cloud(path, V) if ext != "txt" else np.savetxt(path, np.column_stack([V, -V]), header="x y z nx ny nz")
    W, F = pcgau.load_mesh(path, warn=False)  # the note of a faceless .off/.ply: below
    assert F.shape == (0, 3)
    assert np.array_equal(W, V)  # the same points in the same order: ground truth indexes them


def test_a_cloud_is_a_shape_at_unit_area_with_a_laplacian(tori):
    S = load_shape(tori["a_cloud"])
    a = S.mass.diagonal()
    assert S.F.shape == (0, 3) and (a > 0).all()
    assert np.isclose(a.sum(), 1.0, rtol=1e-6)
    L = S.stiffness
    assert abs(L - L.T).max() < 1e-12
    assert np.allclose(np.asarray(L.sum(axis=1)).ravel(), 0, atol=1e-10)
    evals, Phi = S.lb(20)
    assert np.allclose(Phi.T @ (a[:, None] * Phi), np.eye(20), atol=1e-8)
    assert abs(evals[0]) < 1e-6 and (np.diff(evals) > -1e-9).all()
    # the cloud's mass and LB spectrum approximate those of the mesh of the same vertices
    M = load_shape(tori["a_mesh"])
    assert np.corrcoef(a, M.mass.diagonal())[0, 1] > 0.9
    assert np.allclose(evals[1:10], M.lb(20)[0][1:10], rtol=0.15)


def test_cloud_geodesics_are_the_neighbour_graphs_and_close_to_the_meshes(tori):
    V, F = pcgau.load_mesh(tori["a_mesh"])
    G = knn_graph(V, 10)
    assert abs(G - G.T).max() == 0 and connected_components(G)[0] == 1
    assert (np.diff(G.indptr) >= 10).all()  # every point keeps its 10 nearest (and is kept by others)
    assert (edge_graph(V, NO_FACES) != G).nnz == 0  # the one place a cloud's geodesics branch
    D_cloud, D_mesh = dijkstra(G, indices=[0, 100, 400]), dijkstra(edge_graph(V, F), indices=[0, 100, 400])
    far = D_mesh > 0.3 * D_mesh.max()
    ratio = D_cloud[far] / D_mesh[far]
    assert 0.85 < ratio.mean() < 1.05  # the graph's zigzag is no worse than the mesh edges'
    assert (D_cloud >= np.linalg.norm(V[[0, 100, 400]][:, None] - V[None], axis=2) - 1e-12).all()
    a, b = np.arange(0, 900, 7), np.arange(900, 0, -7)
    assert np.allclose(geodesic_pairs(V, NO_FACES, a, b), D_cloud_of(G, a, b))


def test_heat_geodesics_of_a_cloud_are_close_to_its_meshs():
    """The heat method on a cloud of 70% of a unit-area torus's vertices: within 2% on average
    of the heat method on the torus (measured 1.2%; its neighbour graph's 3.6%), its far distances
    within 5% each (measured 0.96-1.04 x); the pairs are the same distances, from one solver."""
    V, F = torus(40, 24)
    V = normalize_area(V, F)
    P, kept, _ = mesh_to_cloud(V, F, keep=0.7, seed=3)
    src = np.array([0, 100, 300])
    D_heat = pcgau.geodesics_from(P, NO_FACES, src, method="heat", workers=1)
    D_mesh = pcgau.geodesics_from(V, F, kept[src], method="heat", workers=1)[kept]
    D_knn = pcgau.geodesics_from(P, NO_FACES, src, workers=1)
    off = lambda D: np.abs(D - D_mesh).mean() / D_mesh.mean()  # noqa: E731
    assert off(D_heat) < 0.02 and off(D_heat) < 0.5 * off(D_knn)
    far = D_mesh > 0.3 * D_mesh.max()
    assert 0.95 < (D_heat[far] / D_mesh[far]).min() and (D_heat[far] / D_mesh[far]).max() < 1.05
    assert (D_heat[src, np.arange(3)] == 0).all() and (D_heat >= 0).all()
    b = np.arange(0, len(P), 11)
    pairs = geodesic_pairs(P, NO_FACES, np.full(len(b), src[1]), b, method="heat")
    assert np.allclose(pairs, D_heat[b, 1])


def test_a_pcgau_basis_from_heat_on_a_cloud_is_mass_orthonormal(tori, cli, tmp_path):
    S = load_shape(tori["a_cloud"])
    Phi = basis(S, q=200, k=20, geodesics="heat")
    a = S.mass.diagonal()
    assert np.allclose(Phi.T @ (a[:, None] * Phi), np.eye(20), atol=1e-8)
    assert not np.allclose(np.abs(Phi), np.abs(basis(S, q=200, k=20)), atol=1e-3)  # not the kNN graph's
    code, out, err = cli(
        "basis", tori["a_cloud"], "--q", 200, "--k", 20, "--geodesics", "heat", "-o", tmp_path / "h.h5"
    )
    assert code == 0 and "orthonormality error" in out and (tmp_path / "h.h5").exists()


def test_the_cloud_neighbour_count_is_a_setting(tori, cli, tmp_path):
    """``cloud_neighbours``: a different k gives other neighbour-graph geodesics and another
    PC-GAU basis; below 1 it is refused in one line (the library, the command line)."""
    S = load_shape(tori["a_cloud"])
    D10, D4 = (pcgau.geodesics_from(S.V, S.F, [0, 200], neighbours=k) for k in (10, 4))
    assert np.array_equal(D10, pcgau.geodesics_from(S.V, S.F, [0, 200]))  # 10: the default
    far = D10 > 0.3 * D10.max()
    assert (D4[far] / D10[far]).mean() > 1.05  # fewer neighbours: a longer zigzag
    B6, B10 = basis(S, q=200, k=20, cloud_neighbours=6), basis(S, q=200, k=20)
    assert not np.allclose(np.abs(B6), np.abs(B10), atol=1e-3)
    for bad in (0, -3):
        with pytest.raises(InputError, match=f"^cloud_neighbours: must be a positive integer, got {bad}$"):
            basis(S, q=200, k=20, cloud_neighbours=bad)
    with pytest.raises(InputError, match="cloud_neighbours"):
        knn_graph(S.V, 0)
    code, _, err = cli("basis", tori["a_cloud"], "--cloud-neighbours", 0, "-o", tmp_path / "x.h5")
    lines = [ln for ln in err.splitlines() if ln.startswith("pcgau")]
    assert code == 2 and lines[-1] == "pcgau: error: cloud_neighbours: must be a positive integer, got 0"
    assert not (tmp_path / "x.h5").exists()


def test_the_laplacians_neighbour_count_is_a_setting(tori, cli, tmp_path):
    """``laplacian_neighbours``: robust-laplacian's local triangulations of a cloud (default 30,
    its own); another count gives another mass and Laplacian, the cloud still at unit area; a
    mesh ignores it; below 1 it is refused in one line (the library, the command line, the config)."""
    from pcgau import workflow as wfc
    from pcgau.geometry.cloud import cloud_operators

    S30, S12 = load_shape(tori["a_cloud"]), load_shape(tori["a_cloud"], laplacian_neighbours=12)
    A, L = cloud_operators(S30.V)
    assert (S30.mass != A).nnz == 0 and (S30.stiffness != L).nnz == 0  # 30: the default
    assert (S30.mass != load_shape(tori["a_cloud"], laplacian_neighbours=30).mass).nnz == 0
    # unit area up to the torus grid's ties among 12 neighbours, which scaling can break otherwise (1.0016)
    assert np.isclose(S12.mass.sum(), 1.0, rtol=1e-2) and abs(S12.stiffness - S30.stiffness).max() > 1e-3
    assert not np.allclose(S12.lb(10)[0], S30.lb(10)[0], rtol=1e-3)
    M = load_shape(tori["a_mesh"])
    assert (M.stiffness != load_shape(tori["a_mesh"], laplacian_neighbours=5).stiffness).nnz == 0
    with pytest.raises(InputError, match="^laplacian_neighbours: must be a positive integer, got 0$"):
        load_shape(tori["a_mesh"], laplacian_neighbours=0)
    out = {}
    for k in (30, 12):
        args = f"--basis lb --k 10 --laplacian-neighbours {k}".split()
        code, _, _ = cli("basis", tori["a_cloud"], *args, "-o", tmp_path / f"l{k}.h5")
        assert code == 0
        out[k] = pcgau.io.store.read_artifact(tmp_path / f"l{k}.h5")[0]["Phi"]
    assert np.allclose(np.abs(out[30]), np.abs(S30.lb(10)[1]), atol=1e-6)
    assert np.allclose(np.abs(out[12]), np.abs(S12.lb(10)[1]), atol=1e-6)
    code, _, err = cli("basis", tori["a_cloud"], "--laplacian-neighbours", 0, "-o", tmp_path / "x.h5")
    lines = [ln for ln in err.splitlines() if ln.startswith("pcgau")]
    assert code == 2 and lines[-1] == "pcgau: error: laplacian_neighbours: must be a positive integer, got 0"
    # the workflow: dataset keys, given to the shape and geodesics jobs of that dataset's clouds
    mine = {"meshes": str(tori["a_cloud"]).replace("a.xyz", "*.xyz"), "correspondence": "identity"}
    base = {"synthetic": {"enabled": False}}
    ds = wfc.make_plan({"datasets": dict(base, mine=mine), "k": 20}, check_meshes=False).datasets["mine"]
    assert (ds.cloud_neighbours, ds.laplacian_neighbours) == (10, 30)
    mine = dict(mine, cloud_neighbours=6, laplacian_neighbours=12)
    ds = wfc.make_plan({"datasets": dict(base, mine=mine), "k": 20}, check_meshes=False).datasets["mine"]
    assert (ds.cloud_neighbours, ds.laplacian_neighbours) == (6, 12)


@pytest.mark.parametrize("ext", ["off", "ply", "obj", "xyz"])
def test_a_mesh_file_without_faces_gets_one_note(tmp_path, cli, ext):
    """A ``.off``/``.ply``/``.obj`` file without faces is matched as a point cloud with one line
    saying so; a ``.xyz`` file is a cloud by its format and stays silent."""
    V, _ = torus()
    path = tmp_path / f"c.{ext}"
    if ext == "obj":
        path.write_text("".join(f"v {x:.17g} {y:.17g} {z:.17g}\n" for x, y, z in V))
    else:
        write_cloud(str(path), V)
    code, _, err = cli("basis", path, "--q", 100, "--k", 10, "-o", tmp_path / "b.h5")
    expected = [] if ext == "xyz" else [f"pcgau note: {path}: no faces; read as a point cloud"]
    assert code == 0 and [ln for ln in err.splitlines() if ln.startswith("pcgau note")] == expected, err
    assert warning_lines(err) == [], err  # a note, not a warning
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert pcgau.load_mesh(path)[1].shape == (0, 3)
        pcgau.load_mesh(path, warn=False)
    assert [str(w.message) for w in caught] == [ln.removeprefix("pcgau note: ") for ln in expected]
    assert all(issubclass(w.category, MeshNote) for w in caught)


def test_the_workflow_notes_each_mesh_file_without_faces(tmp_path, capsys):
    """The plan prints the note of each faceless ``.ply`` once, from the files and then from the
    cache, and no warning."""
    from pcgau import workflow as wfc

    V, _ = torus()
    for name, W in (("a", V), ("b", 1.01 * V)):
        write_cloud(str(tmp_path / f"{name}.ply"), W)
    mine = {"meshes": str(tmp_path / "*.ply"), "correspondence": "identity", "landmarks": [0, 99]}
    config = {"datasets": {"synthetic": {"enabled": False}, "mine": mine}, "bases": {"pcgau": {"q": 100}}, "k": 20}
    lines = [f"{tmp_path / n}.ply: no faces; read as a point cloud" for n in "ab"]
    for _ in range(2):
        plan = wfc.make_plan(config, cache_file=str(tmp_path / "cache.json"))
        assert sorted(plan.mesh_notes) == lines and plan.mesh_warnings == []
        err = capsys.readouterr().err.splitlines()
        assert sorted(ln for ln in err if ln.startswith("pcgau")) == [f"pcgau note: {ln}" for ln in lines]


def test_a_clouds_neighbour_graph_is_bridged_into_one_piece():
    """Two tori apart (each its own neighbour graph) are joined by their shortest edge: a cloud
    is one piece, nothing is dropped as stray."""
    V, _ = torus()
    W = np.vstack([V, V + [5.0, 0.0, 0.0]])
    G = knn_graph(W, 10)
    assert connected_components(G)[0] == 1
    cross = G[: len(V)][:, len(V) :]
    gap = np.linalg.norm(V[:, None] + [5.0, 0, 0] - V[None], axis=2).min()
    assert cross.nnz == 1 and np.isclose(cross.data[0], gap)
    assert load_shape_of(W).n == len(W)


def load_shape_of(V):
    from pcgau.geometry.mesh import keep_body

    return pcgau.Shape("w", *keep_body(V, NO_FACES)[:2])


def D_cloud_of(G, a, b):
    return dijkstra(G, indices=a)[np.arange(len(a)), b]


def test_clouds_match_as_well_as_their_meshes(tori):
    """GT, NO17 and ZoomOut run on a pair of clouds with PC-GAU and LB; the GT maps' AGE is within
    1.3 x of the same pair as meshes."""
    ages = {}
    for form in ("mesh", "cloud"):
        M, N = load_shape(tori[f"a_{form}"]), load_shape(tori[f"b_{form}"])
        corr = Correspondence.identity(M.n, N.n)
        lm = corr.landmarks([0, 200, 400, 600])
        P = {"pcgau": (basis(M, q=300, k=30), basis(N, q=300, k=30)), "lb": (M.lb(30)[1], N.lb(30)[1])}
        for kind, (PM, PN) in P.items():
            for method in ("gt", "no17", "zoomout"):
                kw = {"k0": 10} if method == "zoomout" else {}
                C, p2p = match(M, N, PM, PN, method, corr=corr, landmarks=lm, k=30, n_lb=40, **kw)
                assert C.shape == (30, 30) and p2p.shape == (N.n,)
                ages[form, kind, method] = evaluate(M, p2p, corr)[1]
    for kind in ("pcgau", "lb"):
        assert ages["cloud", kind, "gt"] < 1.3 * ages["mesh", kind, "gt"]
        assert ages["cloud", kind, "gt"] < 0.05  # on a unit-area torus: a good map
    assert ages["cloud", "pcgau", "zoomout"] < 0.1


def test_mesh_to_cloud_keeps_the_ground_truth():
    V, F = torus(40, 24)
    P, kept, nearest = mesh_to_cloud(V, F, keep=0.7, noise=0.0, seed=3)
    assert len(P) == round(0.7 * len(V)) and np.array_equal(P, V[kept])
    assert np.array_equal(nearest[kept], np.arange(len(kept)))
    dropped = np.setdiff1d(np.arange(len(V)), kept)
    step = np.linalg.norm(V[dropped] - P[nearest[dropped]], axis=1)
    h = edge_graph(V, F).data.max()
    assert (step <= 2 * h).all()  # a dropped vertex goes to a kept point a step or two away
    assert np.array_equal(cloud_vts([kept[5], dropped[0]], nearest), [5, nearest[dropped[0]]])
    Q, kept2, _ = mesh_to_cloud(V, F, keep=0.7, noise=0.1, seed=3)
    shift = np.linalg.norm(Q - V[kept2], axis=1)
    assert np.array_equal(kept, kept2) and 0.05 < shift.mean() / edge_graph(V, F).data.mean() < 0.3


def test_write_clouds_writes_points_and_vts(tmp_path):
    V, F = torus(30, 18)
    src = tmp_path / "src"
    src.mkdir()
    write_off(src / "t.off", V, F)
    rows = np.arange(0, len(V), 3)
    np.savetxt(src / "t.vts", rows + 1, fmt="%d")
    assert write_clouds(str(src), str(tmp_path / "out"), keep=0.5, fmt="off") == ["t"]
    P, G = pcgau.load_mesh(tmp_path / "out" / "t.off", warn=False)
    vts = np.loadtxt(tmp_path / "out" / "t.vts", dtype=int) - 1
    assert G.shape == (0, 3) and len(vts) == len(rows) and vts.max() < len(P)
    assert np.linalg.norm(P[vts] - V[rows], axis=1).max() <= 2 * edge_graph(V, F).data.max()


@pytest.mark.parametrize("tool", ["clouds", "partial"])
def test_the_data_makers_say_bad_input_and_odd_meshes_in_one_line(tmp_path, capsys, tool):
    """``python -m pcgau.synthetic.clouds`` and ``.partial``: a folder without meshes and ``.vts``
    is one error line (exit 2, nothing written); a self-touching mesh one warning line where it is
    cut (partial; the clouds keep only its points, silently)."""
    import importlib

    from meshes import WARNINGS, write_odd_mesh

    main = importlib.import_module(f"pcgau.synthetic.{tool}").main
    src, out = tmp_path / "src", tmp_path / "out"
    src.mkdir()
    order = (lambda a, b: [a, b]) if tool == "partial" else (lambda a, b: [b, a])  # partial: OUT SRC
    assert main(order(str(out), str(src))) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and f"python -m pcgau.synthetic.{tool}: error: {src}:" in err
    assert not out.exists()
    mesh = write_odd_mesh(src, "selfcontact")
    np.savetxt(src / "selfcontact.vts", np.arange(1, 501, 5), fmt="%d")
    assert main(order(str(out), str(src))) == 0
    err = capsys.readouterr().err
    assert err == (f"pcgau: warning: {mesh}: {WARNINGS['selfcontact']}\n" if tool == "partial" else "")


def test_bad_clouds_get_one_line(tmp_path, cli):
    V, _ = torus()
    V[7] = V[5]
    dup = str(tmp_path / "dup.xyz")
    write_cloud(dup, V)
    with pytest.raises(InputError, match=r"dup\.xyz: point cloud with duplicate points: 2 points .* 5 and 7"):
        pcgau.load_mesh(dup)
    few = str(tmp_path / "few.xyz")
    write_cloud(few, torus()[0])
    for path, problem in ((dup, "duplicate points"), (few, "q=1000 exceeds the number of vertices")):
        code, out, err = cli("basis", path, "-o", tmp_path / "x.h5")
        lines = [ln for ln in err.splitlines() if ln.startswith("pcgau")]
        assert code == 2 and len(lines) == 1 and path in lines[0] and problem in lines[0]
        assert "Traceback" not in err and not (tmp_path / "x.h5").exists()
    bad = tmp_path / "bad.xyz"
    bad.write_text("0 0 0\n1 0 0\n0 1\n")
    with pytest.raises(InputError, match=r"bad\.xyz: line 3: not a point"):
        pcgau.load_mesh(bad)


def test_points_at_one_position_are_refused_by_the_operators_too():
    """The neighbour graph and the Laplacian of points that did not come through a loader refuse
    copies in the loader's line: scipy takes a zero-length edge for no edge, so the two copies of
    a point were 0.21 apart along the graph of a torus (and its Laplacian row is singular)."""
    from pcgau.geometry.cloud import cloud_operators

    V, _ = torus()
    W = np.vstack([V, V[:3]])
    message = r"^point cloud: point cloud with duplicate points: 6 points share a position with another \(e.g. 0 and"
    for call in (lambda: knn_graph(W), lambda: cloud_operators(W), lambda: pcgau.geodesics_from(W, NO_FACES, [0])):
        with pytest.raises(InputError, match=message):
            call()


def test_a_cloud_of_fewer_points_than_the_laplacians_neighbours_is_a_shape(tmp_path, cli):
    """robust-laplacian needs more points than its neighbours (30): a cloud of 12 points was a
    RuntimeError traceback; its triangulations now take the 11 others, and q above 12 is one line."""
    rng = np.random.default_rng(0)
    V = rng.normal(size=(12, 3))
    np.savetxt(tmp_path / "small.xyz", V / np.linalg.norm(V, axis=1)[:, None])
    S = load_shape(tmp_path / "small.xyz")
    assert np.isclose(S.mass.sum(), 1) and np.abs(S.stiffness.sum(axis=1)).max() < 1e-12
    code, out, _ = cli("basis", tmp_path / "small.xyz", "--q", 10, "--k", 5, "-o", tmp_path / "b.h5")
    assert code == 0 and "orthonormality error" in out
    code, _, err = cli("basis", tmp_path / "small.xyz", "--q", 20, "--k", 5, "-o", tmp_path / "c.h5")
    assert code == 2 and err.strip().splitlines()[-1].endswith(
        f"q=20 exceeds the number of vertices of {tmp_path / 'small.xyz'} (12)"
    )


def test_a_cloud_and_a_mesh_refuse_non_finite_coordinates_in_one_wording(tori):
    V, F = pcgau.load_mesh(tori["a_mesh"])
    V[[7, 9]] = [np.nan, 0.0, np.inf]
    for faces in (F, NO_FACES):
        with pytest.raises(InputError, match=r"^x\.off: NaN or infinite coordinates at 2 vertices \(first: 7\)$"):
            validate_mesh(V, faces, "x.off")


def test_faces_only_methods_refuse_a_cloud(tori):
    S = load_shape(tori["a_cloud"])
    with pytest.raises(InputError, match=r"^geodesics: 'exact' needs triangles; .* 'edges' .* or 'heat'$"):
        pcgau.geodesics_from(S.V, S.F, [0], method="exact")
    with pytest.raises(InputError, match="'exact' needs triangles"):
        geodesic_pairs(S.V, S.F, [0, 1], [5, 6], method="exact")
    with pytest.raises(InputError, match="orientation term needs triangles"):
        match(S, S, S.lb(20)[1], S.lb(20)[1], "no17", k=20, n_lb=30)


@pytest.mark.slow  # a Snakemake run of two small clouds, about 10 s
def test_the_workflow_runs_heat_geodesics_on_clouds_as_the_library(tmp_path):
    """``bases.pcgau.geodesics: heat`` and ``evaluation.geodesics: heat`` on a dataset of clouds:
    the stored basis and the GT map's AGE are the library's."""
    from harness import check_ok, run_snakemake
    from pcgau.io.artifacts import read_basis, read_shape
    from pcgau.io.store import read_artifact

    for name, bend in (("a", 0.0), ("b", 0.4)):
        write_cloud(str(tmp_path / f"{name}.xyz"), torus(bend=bend)[0])
    mine = {"meshes": str(tmp_path / "[ab].xyz"), "correspondence": "identity", "landmarks": [0, 99]}
    config = {
        "datasets": {"synthetic": {"enabled": False}, "mine": mine},
        "bases": {"pcgau": {"q": 100, "geodesics": "heat"}, "lb": {}},
        "k": 20,
        "methods": ["gt"],
        "evaluation": {"geodesics": "heat"},
    }
    work = tmp_path / "run"
    slug = "pcgau_q100_s0.03_n1_gheat"
    target = f"results/mine/metrics/pairs/a__b/{slug}_gt_k20.h5"
    check_ok(run_snakemake(work, config, "-c1", target))
    M, N = (read_shape(work / f"results/mine/shapes/{s}.h5") for s in "ab")
    Phi = {s: basis(S, k=20, q=100, geodesics="heat") for s, S in (("a", M), ("b", N))}
    assert np.allclose(read_basis(work / f"results/mine/bases/a/{slug}_k20.h5")[0], Phi["a"], atol=1e-8)
    corr = Correspondence.identity(M.n, N.n)
    p2p = read_artifact(work / f"results/mine/maps/a__b/{slug}_gt_k20.h5")[0]["p2p"]
    assert np.array_equal(p2p, match(M, N, Phi["a"], Phi["b"], "gt", corr=corr, k=20)[1])
    age = read_artifact(work / target)[1]["age"]
    assert age > 0  # a bent torus: the map has errors to measure
    assert age == pytest.approx(evaluate(M, p2p, corr, geodesics="heat")[1], rel=1e-5)  # of float32 distances
    assert age != pytest.approx(evaluate(M, p2p, corr)[1], rel=1e-3)  # not the neighbour graph's


def test_a_cloud_is_drawn_as_points(tori, tmp_path):
    import matplotlib.image as mpimg

    from pcgau.plots.meshes import plot_atoms

    S = load_shape(tori["a_cloud"])
    out = tmp_path / "atoms.png"
    plot_atoms(S.V, S.F, {"LB": S.lb(6)[1]}, [1, 2], str(out), up="z", dpi=60)
    img = mpimg.imread(out)
    coloured = (np.ptp(img[..., :3], axis=2) > 0.1).mean()  # pixels of a colour map, not grey or white
    assert coloured > 0.02


def test_the_workflow_plans_clouds_and_refuses_bad_ones_in_one_line(tmp_path):
    """A dataset of clouds makes a plan; a cloud with duplicate points, or with fewer points than
    q, stops it with one line naming the file."""
    from pcgau import workflow as wfc

    V, _ = torus()
    for name, W in (("a", V), ("b", 1.01 * V), ("d", np.vstack([V[:-1], V[:1]]))):
        write_cloud(str(tmp_path / f"{name}.xyz"), W)

    def config(glob, q):
        mine = {"meshes": str(tmp_path / glob), "correspondence": "identity", "landmarks": [0, 99]}
        return {"datasets": {"synthetic": {"enabled": False}, "mine": mine}, "bases": {"pcgau": {"q": q}}, "k": 20}

    assert wfc.make_plan(config("[ab].xyz", 100)).datasets["mine"].n == {"a": 500, "b": 500}
    for glob, q, problem in (
        ("[ad].xyz", 100, "d.xyz: point cloud with duplicate points"),
        ("[ab].xyz", 1000, "q=1000 is not below the 500 vertices"),
    ):
        with pytest.raises((wfc.ConfigError, InputError)) as exc:  # the Snakefile prints either in one line
            wfc.make_plan(config(glob, q), cache_file=str(tmp_path / "cache.json"))
        assert problem in str(exc.value) and "\n" not in str(exc.value)


def test_a_cloud_in_the_3d_view_is_drawn_as_markers(tmp_path, chromium):
    """The 3D view of two clouds: one ``scatter3d`` trace per panel, drawn (pixels that are not
    the background in every scene)."""
    from test_view3d import READY, SCENE_BOXES, drawn, panels, two_tori

    from pcgau.plots.view3d import write_view3d

    shapes, pairs = two_tori()
    clouds = {name: (V, NO_FACES) for name, (V, _) in shapes.items()}
    page = chromium.open(write_view3d(tmp_path / "v.html", clouds, pairs, up="z").as_uri(), ready=READY)
    try:
        assert page.errors == []
        types = page.evaluate("document.getElementById('view').data.map(t => t.type)")
        assert types and set(types) == {"scatter3d"}
        cut = panels(page.screenshot(full_page=True), page.evaluate(SCENE_BOXES))
        assert all(drawn(panel).mean() > 0.005 for panel in cut.values())
    finally:
        page.close()


def test_real_clouds_gt_error_is_within_1_2_of_the_meshes(data_dir, tmp_path):
    """Clouds of every vertex of two FAUST_r scans and two TOSCA_r centaurs: PC-GAU's and LB's GT
    errors within 1.2 x of the same pair's as meshes, PC-GAU still better than LB."""
    for ds, a, b in (("faust_r", "tr_reg_080", "tr_reg_085"), ("tosca_r", "centaur0", "centaur1")):
        src = tmp_path / ds
        src.mkdir()
        for name in (a, b):
            for suffix in (".off", ".vts"):
                (src / f"{name}{suffix}").symlink_to(data_dir / ds / f"{name}{suffix}")
        write_clouds(str(src), str(tmp_path / f"{ds}_clouds"), keep=1.0)
        ages = {}
        for form, folder, ext in (("mesh", src, "off"), ("cloud", tmp_path / f"{ds}_clouds", "xyz")):
            M, N = (load_shape(folder / f"{s}.{ext}", warn=False) for s in (a, b))
            corr = Correspondence.from_vts(folder / f"{a}.vts", folder / f"{b}.vts", M.n, N.n)
            for kind, (PM, PN) in (("pcgau", (basis(M), basis(N))), ("lb", (M.lb(60)[1], N.lb(60)[1]))):
                ages[form, kind] = evaluate(M, match(M, N, PM, PN, "gt", corr=corr)[1], corr)[1]
        for kind in ("pcgau", "lb"):
            assert ages["cloud", kind] < 1.2 * ages["mesh", kind], (ds, kind, ages)
        assert ages["cloud", "pcgau"] < ages["cloud", "lb"]
