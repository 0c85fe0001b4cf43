"""ZoomOut with its upsampling in LB and the final iterations in the compared basis
(``pipeline.match(..., upsample="lb")``, ``fmaps.refine_fixed``), both paths kept by their
spectral leak (``upsample="auto"``), on a generated mesh and on the
remeshed FAUST tree-pose pair where PC-GAU's own upsampling drifts (docs/remeshed.md)."""

import warnings

import numpy as np
import pytest

from meshes import lumpy_torus, unit_shape
from pcgau import pipeline
from pcgau.bases.pcgau import pc_gau_basis
from pcgau.errors import InputError
from pcgau.evaluation import metrics
from pcgau.geometry.correspondence import Correspondence
from pcgau.geometry.shape import load_shape
from pcgau.matching import fmaps
from pcgau.matching.descriptors import no17_descriptors
from pcgau.matching.methods import map_leak
from pcgau.matching.p2p import fmap_from_p2p, p2p_from_fmap


@pytest.fixture(scope="module")
def pair():
    M = unit_shape(*lumpy_torus(30, 18), "M")
    N = unit_shape(*lumpy_torus(30, 18, stretch=(1.1, 0.95, 1.0)), "N")  # same connectivity: identity
    return M, N, Correspondence.identity(M.n, N.n)


def test_refine_fixed_is_projection_then_conversion(pair):
    M, N, _ = pair
    PM, PN = M.lb(20)[1], N.lb(20)[1]
    p0 = np.random.default_rng(0).integers(0, M.n, N.n)
    C1, p1 = fmaps.refine_fixed(p0, PM, PN, N.mass, 1)
    C = fmap_from_p2p(p0, PM, PN, N.mass)
    assert np.allclose(C1, C)
    assert np.array_equal(p1, p2p_from_fmap(C, PM, PN))
    C2, p2 = fmaps.refine_fixed(p0, PM, PN, N.mass, 2)
    assert np.allclose(C2, fmap_from_p2p(p1, PM, PN, N.mass))


def test_upsample_lb_on_lb_is_zoomout_then_more_lb_iterations(pair):
    M, N, corr = pair
    lm = corr.landmarks([0, 100, 200, 300, 400, 500])
    PM, PN = M.lb(30)[1], N.lb(30)[1]
    C, p2p = pipeline.match(M, N, PM, PN, "zoomout", corr, lm, k=30, k0=10, n_lb=40, upsample="own")
    C3, p3 = pipeline.match(M, N, PM, PN, "zoomout", corr, lm, k=30, k0=10, n_lb=40, upsample="lb", final_iters=3)
    assert np.allclose(C3, fmaps.refine_fixed(p2p, PM, PN, N.mass, 3)[0])
    with pytest.raises(InputError, match="upsample: must be one of own, lb, auto, got 'pcgau'"):
        pipeline.match(M, N, PM, PN, "zoomout", corr, lm, k=30, k0=10, n_lb=40, upsample="pcgau")


def test_match_sizes_are_the_maps_of_match_at_each_k(pair):
    """The workflow computes every k of a pair in one job (pipeline.match_sizes): the maps are
    those of pipeline.match at each k, bit for bit, for every method and ZoomOut upsampling."""
    M, N, corr = pair
    lm = corr.landmarks([0, 100, 200, 300, 400, 500])
    PM, PN = pc_gau_basis(M.V, M.F, M.mass, q=150, k=24), pc_gau_basis(N.V, N.F, N.mass, q=150, k=24)
    ks = [24, 12, 17]
    runs = [("gt", {}), ("no17", {})] + [("zoomout", {"upsample": u}) for u in ("own", "lb", "auto")]
    for method, kw in runs:
        sizes = pipeline.match_sizes(M, N, PM, PN, method, ks, corr, lm, k0=10, n_lb=40, **kw)
        for k, (C, p2p) in zip(ks, sizes):
            C1, p1 = pipeline.match(M, N, PM, PN, method, corr, lm, k=k, k0=10, n_lb=40, **kw)
            assert C.shape == (k, k) and np.array_equal(C, C1) and np.array_equal(p2p, p1), (method, kw, k)
    with pytest.raises(InputError, match="k0"):
        pipeline.match_sizes(M, N, PM, PN, "zoomout", [24, 8], corr, lm, k0=10, n_lb=40)


def test_distance_distortion_is_zero_for_the_truth_and_grows_with_a_wrong_map(pair):
    M, N, _ = pair
    lm = np.array([0, 100, 200, 300, 400, 500])
    args = (lm, lm, M.V, M.F, N.V, N.F)
    truth = metrics.distance_distortion(np.arange(N.n), *args)
    shifted = metrics.distance_distortion((np.arange(N.n) + 18 * 7) % N.n, *args)  # the torus turned by 7 rings
    assert truth < 0.1 * shifted
    same = (M.V, M.F, M.V, M.F)
    assert metrics.distance_distortion(np.arange(M.n), lm, lm, *same) == 0.0


def test_spectral_leak_is_zero_for_the_truth_and_grows_with_a_torn_map(pair):
    M, _, _ = pair
    L = M.lb(40)[1]
    assert abs(metrics.spectral_leak(np.arange(M.n), L[:, :20], L, M.mass)) < 1e-12
    torn = np.arange(M.n)
    half = M.V[:, 0] > 0
    torn[half] = np.random.default_rng(0).permutation(np.flatnonzero(half))  # half the surface scrambled
    assert metrics.spectral_leak(torn, L[:, :20], L, M.mass) > 0.3


def test_upsample_auto_keeps_the_path_with_the_lower_spectral_leak(pair):
    M, N, corr = pair
    kw = dict(k=30, k0=10, n_lb=40, polish=0)  # the judge's candidates, before the polish
    PM, PN = (
        pc_gau_basis(M.V, M.F, M.mass, q=150, sigma=0.1, k=30),
        pc_gau_basis(N.V, N.F, N.mass, q=150, sigma=0.1, k=30),
    )
    for rows in ([0, 100, 200, 300, 400, 500], []):
        lm = corr.landmarks(rows) if rows else ()
        own = pipeline.match(M, N, PM, PN, "zoomout", corr, lm, upsample="own", **kw)
        via_lb = pipeline.match(M, N, PM, PN, "zoomout", corr, lm, upsample="lb", **kw)
        auto = pipeline.match(M, N, PM, PN, "zoomout", corr, lm, upsample="auto", **kw)
        cost = [map_leak(p, M, N, 30) for _, p in (own, via_lb)]
        assert cost[0] != cost[1]
        assert np.array_equal(auto[1], (own, via_lb)[int(np.argmin(cost))][1])
    # with alt, the second path runs in the given atoms (here: PC-GAU's path, refined in LB)
    LM, LN = M.lb(30)[1], N.lb(30)[1]
    lm = corr.landmarks([0, 100, 200, 300, 400, 500])
    alt = pipeline.match(M, N, LM, LN, "zoomout", corr, lm, upsample="lb", alt=(PM, PN), **kw)
    _, p_pc = pipeline.match(M, N, PM, PN, "zoomout", corr, lm, upsample="own", **kw)
    assert np.array_equal(alt[1], fmaps.refine_fixed(p_pc, LM, LN, N.mass, 10)[1])


@pytest.fixture(scope="module")
def tree_pair(data_dir):
    """Remeshed FAUST 007 -> 020 (the tree pose, docs/remeshed.md): shapes, .vts ground truth and
    both bases at k=60 (PC-GAU's the paper's, whose drift docs/remeshed.md measures), shared by
    the two tests below."""
    root = data_dir / "faust_remeshed"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # tr_reg_007's self-contact
        M, N = (load_shape(root / f"tr_reg_{i}.off") for i in ("007", "020"))
    corr = Correspondence.from_vts(root / "tr_reg_007.vts", root / "tr_reg_020.vts", M.n, N.n)
    paper = {"pcgau": pipeline.BASIS_PRESETS["paper"], "lb": {}}
    bases = {kind: tuple(pipeline.basis(S, kind, **paper[kind]) for S in (M, N)) for kind in ("pcgau", "lb")}
    return M, N, corr, bases


@pytest.mark.slow
def test_remeshed_tree_pose_refinement_lb_upsampling(tree_pair):
    """ZoomOut from the ground-truth C at k0=20 on remeshed FAUST 007 -> 020: with its own
    upsampling PC-GAU ends far above LB; upsampled in LB and refined in PC-GAU it ends below
    LB refined the same way."""
    M, N, corr, bases = tree_pair
    ages = {}
    for kind in ("pcgau", "lb"):
        PM, PN = bases[kind]
        for upsample in ("own", "lb"):
            UM, UN = (M.lb(60)[1], N.lb(60)[1]) if upsample == "lb" else (PM, PN)
            C0, _ = pipeline.match(M, N, UM, UN, "gt", corr, k=20)
            p2p = fmaps.zoomout(C0, UM, UN, N.mass, 60)[1]
            if upsample == "lb":
                p2p = fmaps.refine_fixed(p2p, PM, PN, N.mass, 10)[1]
            ages[kind, upsample] = pipeline.evaluate(M, p2p, corr)[1]
    print({k: round(v, 5) for k, v in ages.items()})
    assert ages["pcgau", "own"] > 1.1 * ages["lb", "own"]  # the drift documented in docs/remeshed.md
    assert ages["pcgau", "lb"] < ages["lb", "lb"]
    assert ages["pcgau", "lb"] < ages["lb", "own"]


@pytest.mark.slow
def test_remeshed_auto_keeps_the_better_path_where_one_fails(tree_pair):
    """NO17 at k0=20 then ZoomOut on remeshed FAUST 007 -> 020 with 6 landmarks by farthest point
    sampling (docs/remeshed.md, "Landmark robustness"): PC-GAU's own path fails there (above
    1.5 x LB). ``upsample="auto"`` ranks it against the LB path refined in PC-GAU by their spectral
    leak (no ground truth), keeps the LB path, and ends within 1.1 x LB.
    The candidates are built here as match builds them (checked on a small mesh above), so that
    each ZoomOut runs once."""
    from pcgau.geometry.correspondence import landmark_pairs

    M, N, corr, bases = tree_pair
    lm = landmark_pairs({"fps": 6}, corr, M)
    descr = no17_descriptors(M.lb(200), N.lb(200), M.mass, *lm)
    own = {
        kind: pipeline.match(M, N, *bases[kind], "zoomout", corr, lm, descriptors=descr, **pipeline.PRESETS["paper"])[1]
        for kind in ("pcgau", "lb")
    }
    candidates = [own["pcgau"], fmaps.refine_fixed(own["lb"], *bases["pcgau"], N.mass, 10)[1]]
    cost = [map_leak(p2p, M, N, 60) for p2p in candidates]
    age = {
        name: pipeline.evaluate(M, p2p, corr)[1]
        for name, p2p in (
            ("pcgau own", own["pcgau"]),
            ("lb own", own["lb"]),
            ("pcgau auto", candidates[int(np.argmin(cost))]),
        )
    }
    print({k: round(v, 5) for k, v in age.items()}, cost)
    assert age["pcgau own"] > 1.5 * age["lb own"]
    assert age["pcgau auto"] < 1.1 * age["lb own"]
