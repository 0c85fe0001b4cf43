"""NO17 from two starts (``pipeline.match(..., "no17", start=...)``): solved in the basis itself
(``own``, the paper), in LB and refined in the basis (``lb``), or both, with the own start also
refined in LB and back, the map of lowest spectral leak kept (``auto``), on a generated mesh and
on FAUST_r pairs where one start tears the body (docs/benchmarks.md)."""

import numpy as np
import pytest

from meshes import stretched_torus_pair
from pcgau import pipeline
from pcgau.errors import InputError
from pcgau.geometry.correspondence import Correspondence
from pcgau.matching import fmaps
from pcgau.matching.descriptors import no17_descriptors
from pcgau.matching.methods import map_leak


@pytest.fixture(scope="module")
def torus_pair():
    return stretched_torus_pair((1.1, 0.95, 1.0), 20)


@pytest.mark.parametrize("landmarks", [True, False])
def test_start_auto_keeps_the_start_of_lower_spectral_leak(torus_pair, landmarks):
    M, N, corr, PM, PN = torus_pair
    lm = corr.landmarks([0, 100, 200, 300, 400, 500]) if landmarks else ()
    kw = dict(k=20, n_lb=40, icp=2)
    own = pipeline.match(M, N, PM, PN, "no17", corr, lm, start="own", **kw)
    via_lb = pipeline.match(M, N, PM, PN, "no17", corr, lm, start="lb", **kw)
    auto = pipeline.match(M, N, PM, PN, "no17", corr, lm, start="auto", **kw)
    LM, LN = M.lb(20)[1], N.lb(20)[1]
    # the third: the own start's map through 5 fixed-size iterations in LB, then 5 in the basis
    back = fmaps.refine_fixed(fmaps.refine_fixed(own[1], LM, LN, N.mass, 5)[1], PM, PN, N.mass, 5)
    leak = [map_leak(p2p, M, N, 20) for _, p2p in (own, via_lb, back)]
    assert not np.array_equal(own[1], via_lb[1]) and leak[0] != leak[1]
    best = (own, via_lb, back)[int(np.argmin(leak))]
    assert np.array_equal(auto[1], best[1]) and np.allclose(auto[0], best[0])
    # lb: LB's own NO17 map, refined in the basis with fixed_iters (5) iterations
    _, p_lb = pipeline.match(M, N, LM, LN, "no17", corr, lm, start="own", **kw)
    assert np.array_equal(via_lb[1], fmaps.refine_fixed(p_lb, PM, PN, N.mass, 5)[1])
    # alt replaces LB as the second basis (the CLI's and the workflow's second start of LB)
    alt = pipeline.match(M, N, LM, LN, "no17", corr, lm, start="lb", alt=(PM, PN), **kw)
    assert np.array_equal(alt[1], fmaps.refine_fixed(own[1], LM, LN, N.mass, 5)[1])
    with pytest.raises(InputError, match="start: must be one of own, lb, auto, got 'pcgau'"):
        pipeline.match(M, N, PM, PN, "no17", corr, lm, start="pcgau", **kw)


def test_paper_preset_solves_in_the_basis_only(torus_pair):
    M, N, corr, PM, PN = torus_pair
    lm = corr.landmarks([0, 100, 200, 300, 400, 500])
    paper = pipeline.match(M, N, PM, PN, "no17", corr, lm, k=20, n_lb=40, **pipeline.PRESETS["paper"])
    own = pipeline.match(M, N, PM, PN, "no17", corr, lm, k=20, n_lb=40, fixed_iters=0, start="own")
    assert pipeline.PRESETS["paper"]["start"] == "own" and np.array_equal(paper[1], own[1])


@pytest.mark.slow
def test_faust_r_pair_where_pc_gau_s_own_start_half_flips(data_dir):
    """FAUST_r 097 -> 098 without landmarks (heat-method Gaussians): PC-GAU's own NO17 start
    tears the body (more than 2 x LB's error, and 3 x the spectral leak of the LB start refined
    in PC-GAU); ``auto`` keeps the LB start, within 1.1 x LB's own NO17."""
    from pcgau.geometry.shape import load_shape

    root = data_dir / "faust_r"
    M, N = (load_shape(root / f"tr_reg_{i}.off", warn=False) for i in ("097", "098"))
    corr = Correspondence.from_vts(root / "tr_reg_097.vts", root / "tr_reg_098.vts", M.n, N.n)
    PM, PN = (pipeline.basis(S, "pcgau", 60, geodesics="heat") for S in (M, N))
    none = np.zeros(0, np.int64)
    desc = no17_descriptors(M.lb(200), N.lb(200), M.mass, none, none)
    kw = dict(k=60, descriptors=desc)
    own = pipeline.match(M, N, PM, PN, "no17", corr, start="own", **kw)[1]
    via_lb = pipeline.match(M, N, PM, PN, "no17", corr, start="lb", **kw)[1]
    auto = pipeline.match(M, N, PM, PN, "no17", corr, start="auto", **kw)[1]
    lb = pipeline.match(M, N, M.lb(60)[1], N.lb(60)[1], "no17", corr, start="own", **kw)[1]
    age = {name: pipeline.evaluate(M, p2p, corr)[1] for name, p2p in (("own", own), ("lb", lb), ("auto", auto))}
    leak = [map_leak(p2p, M, N, 60) for p2p in (own, via_lb)]
    print({k: round(v, 5) for k, v in age.items()}, leak)
    assert age["own"] > 2 * age["lb"] and leak[0] > 2 * leak[1]
    assert np.array_equal(auto, via_lb) and age["auto"] < 1.1 * age["lb"]


@pytest.mark.slow
def test_faust_r_pair_where_the_own_start_refined_in_lb_and_back_is_kept(data_dir):
    """FAUST_r 080 -> 086 without landmarks, PC-GAU of sigma 0.03 on heat distances: its own NO17
    start is torn (more than 2 x the third map's error), LB's start refined in PC-GAU is
    half-flipped; the own start refined in LB and back in PC-GAU has the lowest spectral leak,
    ``auto`` keeps it, and it beats LB's NO17 with its two starts (docs/benchmarks.md)."""
    from pcgau.geometry.shape import load_shape

    root = data_dir / "faust_r"
    M, N = (load_shape(root / f"tr_reg_{i}.off", warn=False) for i in ("080", "086"))
    corr = Correspondence.from_vts(root / "tr_reg_080.vts", root / "tr_reg_086.vts", M.n, N.n)
    PM, PN = (pipeline.basis(S, sigma=0.03, geodesics="heat") for S in (M, N))
    LM, LN = M.lb(60)[1], N.lb(60)[1]
    none = np.zeros(0, np.int64)
    kw = dict(k=60, descriptors=no17_descriptors(M.lb(200), N.lb(200), M.mass, none, none))
    own = pipeline.match(M, N, PM, PN, "no17", corr, start="own", **kw)[1]
    via_lb = pipeline.match(M, N, PM, PN, "no17", corr, start="lb", **kw)[1]
    auto = pipeline.match(M, N, PM, PN, "no17", corr, start="auto", **kw)[1]
    back = fmaps.refine_fixed(fmaps.refine_fixed(own, LM, LN, N.mass, 5)[1], PM, PN, N.mass, 5)[1]
    lb = pipeline.match(M, N, LM, LN, "no17", corr, alt=(PM, PN), **kw)[1]
    maps = {"own": own, "lb start": via_lb, "back": back}
    age = {n: pipeline.evaluate(M, p, corr)[1] for n, p in maps.items()}
    leak = {n: map_leak(p, M, N, 60) for n, p in maps.items()}
    print({n: round(v, 5) for n, v in age.items()}, leak)
    assert age["own"] > 2 * age["back"] and age["lb start"] > 4 * age["back"]
    assert min(leak, key=leak.get) == "back" and np.array_equal(auto, back)
    assert age["back"] < pipeline.evaluate(M, lb, corr)[1]


@pytest.mark.slow
def test_remeshed_faust_pair_where_the_judge_needs_twice_the_basis_s_span(data_dir):
    """Remeshed FAUST 007 -> 000 without landmarks (the shape that touches itself), the default
    PC-GAU: LB's NO17 start, refined in PC-GAU, swaps parts (more than 3 x the own start's error)
    yet, of the three maps, leaks least out of N's first k LB eigenfunctions. Out of N's first 2k
    (:func:`map_leak`, the judge) the third map (the own start through LB and back) leaks least,
    by a thin margin (docs/benchmarks.md, "The judge"); ``auto`` keeps it, and it beats LB's NO17
    with its three starts."""
    from pcgau.evaluation.metrics import spectral_leak
    from pcgau.geometry.shape import load_shape

    root = data_dir / "faust_remeshed"
    M, N = (load_shape(root / f"tr_reg_{i}.off", warn=False) for i in ("007", "000"))
    corr = Correspondence.from_vts(root / "tr_reg_007.vts", root / "tr_reg_000.vts", M.n, N.n)
    PM, PN = (pipeline.basis(S) for S in (M, N))
    LM, LN = M.lb(60)[1], N.lb(60)[1]
    none = np.zeros(0, np.int64)
    kw = dict(k=60, descriptors=no17_descriptors(M.lb(200), N.lb(200), M.mass, none, none))
    own = pipeline.match(M, N, PM, PN, "no17", corr, start="own", **kw)[1]
    via_lb = pipeline.match(M, N, PM, PN, "no17", corr, start="lb", **kw)[1]
    auto = pipeline.match(M, N, PM, PN, "no17", corr, **kw)[1]
    back = fmaps.refine_fixed(fmaps.refine_fixed(own, LM, LN, N.mass, 5)[1], PM, PN, N.mass, 5)[1]
    lb = pipeline.match(M, N, LM, LN, "no17", corr, alt=(PM, PN), **kw)[1]
    maps = {"own": own, "lb start": via_lb, "back": back}
    age = {n: pipeline.evaluate(M, p, corr)[1] for n, p in maps.items()}
    narrow = {n: spectral_leak(p, LM[:, :30], LN, N.mass) for n, p in maps.items()}
    wide = {n: map_leak(p, M, N, 60) for n, p in maps.items()}
    print({n: round(v, 5) for n, v in age.items()}, narrow, wide)
    assert age["lb start"] > 3 * max(age["own"], age["back"])
    assert min(narrow, key=narrow.get) == "lb start" and min(wide, key=wide.get) == "back"
    assert np.array_equal(auto, back) and age["back"] < pipeline.evaluate(M, lb, corr)[1]
