"""ZoomOut's first map (``pipeline.match(..., "zoomout", init=...)``): NO17 solved at k0 atoms
(``k0``, the paper), NO17's own map at k taken on the first k0 atoms (``no17``), or both with the
map of lower spectral leak kept (``auto``, the default), on a generated mesh, and on a FAUST_r
pair where NO17 at k0 without landmarks half-flips the body while NO17 at k does not
(docs/benchmarks.md)."""

import numpy as np
import pytest

from meshes import stretched_torus_pair
from pcgau import pipeline
from pcgau.defaults import DEFAULTS
from pcgau.errors import InputError
from pcgau.geometry.correspondence import Correspondence
from pcgau.matching import fmaps
from pcgau.matching.methods import _no17_at, descriptors_for, map_leak
from pcgau.matching.p2p import fmap_from_p2p

KW = dict(n_lb=40, icp=2, k0=8, upsample="own", polish=0)  # the maps before the polish


@pytest.fixture(scope="module")
def torus_pair():
    return stretched_torus_pair((1.6, 0.7, 1.2), 24)


@pytest.mark.parametrize("landmarks", [True, False])
def test_init_no17_zooms_out_from_no17_s_map_at_k(torus_pair, landmarks):
    M, N, corr, PM, PN = torus_pair
    lm = corr.landmarks([0, 100, 200, 300, 400, 500]) if landmarks else ()
    _, p2p = pipeline.match(M, N, PM, PN, "no17", corr, lm, k=20, **KW)
    C0 = fmap_from_p2p(p2p, PM[:, :8], PN[:, :8], N.mass)
    by_hand = fmaps.zoomout(C0, PM[:, :20], PN[:, :20], N.mass, 20)
    zoomed = pipeline.match(M, N, PM, PN, "zoomout", corr, lm, k=20, init="no17", **KW)
    assert np.array_equal(zoomed[1], by_hand[1]) and np.allclose(zoomed[0], by_hand[0])
    # k0: NO17 solved on the first k0 atoms, the paper's start; a different map here
    orient = 0.0 if landmarks else 10.0
    desc = descriptors_for(M, N, lm, 40)
    C0 = _no17_at(M, N, PM[:, :20], PN[:, :20], 8, desc, 2, orient, 5)
    paper = pipeline.match(M, N, PM, PN, "zoomout", corr, lm, k=20, init="k0", **KW)
    assert np.array_equal(paper[1], fmaps.zoomout(C0, PM[:, :20], PN[:, :20], N.mass, 20)[1])
    assert (paper[1] != zoomed[1]).mean() > 0.2  # a strong stretch: the two starts part ways


def test_init_auto_keeps_the_start_of_lower_spectral_leak(torus_pair):
    M, N, corr, PM, PN = torus_pair
    maps = {i: pipeline.match(M, N, PM, PN, "zoomout", corr, (), k=20, init=i, **KW) for i in ("k0", "no17", "auto")}
    leak = [map_leak(maps[i][1], M, N, 20) for i in ("k0", "no17")]
    assert not np.array_equal(maps["k0"][1], maps["no17"][1]) and leak[0] != leak[1]
    assert np.array_equal(maps["auto"][1], maps[("k0", "no17")[int(np.argmin(leak))]][1])


def test_init_no17_at_several_sizes_gives_each_size_s_map(torus_pair):
    """match_sizes promises the maps of match at each k: with init no17 each size starts from its
    own NO17 map, so no run is shared."""
    M, N, corr, PM, PN = torus_pair
    lm = corr.landmarks([0, 100, 200, 300, 400, 500])
    sizes = pipeline.match_sizes(M, N, PM, PN, "zoomout", [16, 24], corr, lm, **KW)
    for k, (C, p2p) in zip((16, 24), sizes):
        one = pipeline.match(M, N, PM, PN, "zoomout", corr, lm, k=k, **KW)
        assert np.array_equal(p2p, one[1]) and np.allclose(C, one[0])


def test_paper_preset_and_bad_value(torus_pair):
    M, N, corr, PM, PN = torus_pair
    assert pipeline.PRESETS["paper"]["init"] == "k0" and DEFAULTS["init"] == "auto"
    with pytest.raises(InputError, match="init: must be one of k0, no17, auto, got 'lb'"):
        pipeline.match(M, N, PM, PN, "zoomout", corr, (), k=20, init="lb", **KW)


@pytest.mark.slow
def test_faust_r_pair_where_no17_at_k0_half_flips_without_landmarks(data_dir):
    """FAUST_r 097 -> 098 without landmarks, the default PC-GAU: NO17 solved at k0=20 atoms
    half-flips the body and neither ZoomOut path mends it (AGE 0.196); NO17's own map at k=60
    is right, ZoomOut from it stays right (0.028), and auto keeps it (docs/benchmarks.md)."""
    from pcgau.geometry.shape import load_shape

    folder = data_dir / "faust_r"
    M, N = (load_shape(folder / f"tr_reg_{i}.off", warn=False) for i in ("097", "098"))
    corr = Correspondence.from_vts(folder / "tr_reg_097.vts", folder / "tr_reg_098.vts", M.n, N.n)
    PM, PN = (pipeline.basis(S, "pcgau", 60) for S in (M, N))
    desc = descriptors_for(M, N, (), 200)
    maps = {i: pipeline.match(M, N, PM, PN, "zoomout", descriptors=desc, init=i)[1] for i in ("k0", "no17", "auto")}
    age = {i: pipeline.evaluate(M, p2p, corr)[1] for i, p2p in maps.items()}
    assert age["k0"] > 0.1 and age["no17"] < 0.04, age
    assert np.array_equal(maps["auto"], maps["no17"])
