"""NO17 and NO17 -> ZoomOut on FAUST with the 6 reference landmarks, PC-GAU against LB,
and our LB pipeline against pyFM's own (FunctionalMapping with WKS and the same landmarks,
then its ZoomOut to k=60); and every method end to end on the non-isometric cat/lion pair.
"""

import functools

import numpy as np
import pytest

from pcgau import pipeline
from pcgau.geometry.correspondence import Correspondence
from pcgau.geometry.shape import load_shape
from pcgau.matching.descriptors import no17_descriptors

# same person (000/007, 020/023) and across persons; all 12 ordered pairs are in
# benchmarks/paper_numbers.py (NO17 -28.6%, ZoomOut -23.4% mean RE), four keep CI's time
PAIRS = [
    ("tr_reg_000", "tr_reg_007"),
    ("tr_reg_000", "tr_reg_020"),
    ("tr_reg_007", "tr_reg_023"),
    ("tr_reg_023", "tr_reg_020"),
]


@functools.cache
def landmarks_and_descriptors(real, a, b):
    """The pair's landmarks and NO17 descriptors (from LB, so shared by both bases and methods)."""
    M, N = real.shape(f"faust/{a}.off"), real.shape(f"faust/{b}.off")
    lm = Correspondence.identity(M.n, N.n).landmarks(real.FAUST_LANDMARKS)
    return lm, no17_descriptors(M.lb(200), N.lb(200), M.mass, *lm)


@functools.cache
def our_age(real, a, b, kind, method):
    ra, rb = f"faust/{a}.off", f"faust/{b}.off"
    M, N = real.shape(ra), real.shape(rb)
    basis = real.pcgau_basis if kind == "pcgau" else real.lb_basis
    lm, descriptors = landmarks_and_descriptors(real, a, b)
    _, p2p = pipeline.match(
        M,
        N,
        basis(ra),
        basis(rb),
        method,
        Correspondence.identity(M.n, N.n),
        lm,
        descriptors=descriptors,
        k=60,
        k0=20,
        **pipeline.PRESETS["paper"],
    )  # the paper's pipeline, as pyFM's below
    return real.age_identity(ra, p2p)


def test_faust_zoomout_pcgau_beats_lb(real):
    ages = {
        (kind, method): np.mean([our_age(real, a, b, kind, method) for a, b in PAIRS])
        for kind in ("pcgau", "lb")
        for method in ("no17", "zoomout")
    }
    print({k: round(v, 5) for k, v in ages.items()})
    assert ages["pcgau", "zoomout"] < ages["lb", "zoomout"], ages
    assert ages["pcgau", "no17"] < ages["lb", "no17"], ages
    # ZoomOut starts from NO17 at k0=20, not from the k=60 NO17 map above: it need not beat
    # it (on these four pairs LB ZoomOut 0.0204 vs LB NO17 0.0202; PC-GAU 0.0124 vs 0.0173)


def pyfm_ages(real, a, b):
    """``pyFM``'s own pipeline on the same unit-area meshes: NO17-like fit at k=60, and fit at
    k=20 followed by its ZoomOut to 60. Returns (age_fit60, age_zoomout)."""
    from pyFM.functional import FunctionalMapping
    from pyFM.mesh import TriMesh

    ra, rb = f"faust/{a}.off", f"faust/{b}.off"
    M, N = real.shape(ra), real.shape(rb)
    fm = FunctionalMapping(TriMesh(M.V, M.F), TriMesh(N.V, N.F))
    fm.preprocess(n_descr=100, descr_type="WKS", landmarks=real.FAUST_LANDMARKS, subsample_step=5, k_process=200)
    fm.fit(K=(60, 60), w_descr=1e-1, w_lap=1e-3, w_dcomm=1)
    age60 = real.age_identity(ra, fm.get_p2p())
    fm.fit(K=(20, 20), w_descr=1e-1, w_lap=1e-3, w_dcomm=1)
    C = fm.zoomout_refine(nit=40, step=1)
    return age60, real.age_identity(ra, fm.get_p2p(FM=C))


@pytest.mark.parametrize("a,b", PAIRS[1:3])
def test_our_lb_pipeline_matches_pyfm(real, a, b):
    ref60, ref_zo = pyfm_ages(real, a, b)
    ours60, ours_zo = our_age(real, a, b, "lb", "no17"), our_age(real, a, b, "lb", "zoomout")
    print(f"{a}->{b}: NO17 ours {ours60:.5f} pyFM {ref60:.5f}; ZoomOut ours {ours_zo:.5f} pyFM {ref_zo:.5f}")
    assert ours60 <= 1.15 * ref60
    assert ours_zo <= 1.15 * ref_zo


def test_cat_lion_every_method_runs(data_dir):
    """Non-isometric pair (source cat, target lion, ground truth lion2cat): every basis and
    method runs end to end and gives a finite AGE (no sign is demanded)."""
    M = load_shape(data_dir / "cat_lion" / "cat-00.off")
    N = load_shape(data_dir / "cat_lion" / "lion-00.off")
    corr = Correspondence.from_map(data_dir / "cat_lion" / "lion2cat", M.n, N.n)
    pairs = np.loadtxt(data_dir / "cat_lion" / "landmarks.txt", dtype=int)
    lm = (pairs[:, 0], pairs[:, 1])
    out = {}
    for kind in ("pcgau", "lb"):
        PM, PN = pipeline.basis(M, kind), pipeline.basis(N, kind)
        for method in ("gt", "no17", "zoomout"):
            _, p2p = pipeline.match(M, N, PM, PN, method, corr, lm)
            assert p2p.shape == (N.n,) and p2p.min() >= 0 and p2p.max() < M.n
            _, out[kind, method] = pipeline.evaluate(M, p2p, corr)
    print({k: round(v, 5) for k, v in out.items()})
    assert all(np.isfinite(v) and 0 < v < 0.5 for v in out.values())
