"""The matching methods GT and NO17, each a run function and a registry entry, and what they share
with ZoomOut (:mod:`pcgau.matching.zoomout`) and the partial method (:mod:`pcgau.matching.partial`):
NO17 at a size (:func:`_no17_at`), its descriptors, the judge of candidate maps (:func:`map_leak`)
and the parameters of NO17.

Each works for any basis orthonormal in the mass (PC-GAU, LB, a plug-in's), takes the pair's
shapes and bases, and returns C (k, k) and the point-wise map N -> M (:func:`pcgau.pipeline.match`
calls them through the registry):

- ``gt``: C from the ground-truth correspondence (the paper's section 4.1);
- ``no17``: Nogneng & Ovsjanikov 2017, from WKS and landmark heat-kernel descriptors of ``n_lb``
  LB eigenpairs, with ``icp`` ICP passes (section 4.2). Without landmarks (WKS alone), the
  orientation-preserving term of Ren et al. 2018 (:mod:`pcgau.matching.orientation`) of weight
  ``orient`` keeps the map from ending left/right mirrored; with landmarks it is off.
"""

import numpy as np

from ..defaults import DEFAULTS as _D
from ..defaults import LB, UPSAMPLE
from ..errors import InputError
from ..evaluation.metrics import spectral_leak
from ..params import Param, positive_int
from ..progress import report
from ..registry import Method, register
from . import fmaps
from .descriptors import no17_descriptors
from .orientation import orientation_operators
from .p2p import fmap_from_p2p, p2p_from_fmap


def run_gt(M, N, PM, PN, k, corr, landmarks=(), descriptors=None, alt=None):
    """Method ``gt``: C from the ground-truth correspondence, then its point-wise map. Partial
    ground truth (a map's -1, a ``.vts``'s 0) is fitted on the source side
    (:func:`~pcgau.matching.fmaps.fmap_from_pairs_on_source`)."""
    if corr is None:
        raise InputError("gt", "the ground-truth method needs a correspondence")
    if corr.full and len(corr.corr_N) == N.n:
        C = fmap_from_p2p(corr.corr_M, PM, PN, N.mass)
    else:
        if len(corr.corr_N) < k:
            raise InputError("correspondence", f"{len(corr.corr_N)} corresponding points are fewer than k={k}")
        fit = fmaps.fmap_from_pairs_on_source if corr.partial else fmaps.fmap_from_pairs
        C = fit(corr.corr_M, corr.corr_N, PM, PN)
    return C, p2p_from_fmap(C, PM, PN)


def _landmark_ids(landmarks):
    return (np.asarray(landmarks[0]), np.asarray(landmarks[1])) if len(landmarks) else (np.zeros(0, int),) * 2


def descriptors_for(M, N, landmarks, n_lb):
    """NO17's descriptors (desc_M, desc_N) from the first ``n_lb`` LB eigenpairs of each shape
    (:meth:`~pcgau.geometry.shape.Shape.lb`) and the landmark pairs: the one way the library, the
    CLI and the workflow's pair jobs compute them."""
    report("NO17: descriptors from %d LB eigenpairs of each shape", n_lb)
    return no17_descriptors(M.lb(n_lb), N.lb(n_lb), M.mass, *_landmark_ids(landmarks))


def _no17_setup(M, N, landmarks, descriptors, n_lb):
    """Landmark vertex ids (lm_M, lm_N) and NO17's descriptors (given, or from the LB eigenpairs)."""
    lm_M, lm_N = _landmark_ids(landmarks)
    if descriptors is None:
        descriptors = descriptors_for(M, N, landmarks, n_lb)
    return lm_M, lm_N, descriptors


def _no17_at(M, N, UM, UN, kk, descriptors, icp, orient=0.0, fixed_iters=0):
    """NO17's C (kk, kk) in the first kk columns of the bases UM, UN: the optimization (with
    ``orient`` > 0, with the orientation-preserving term of that weight, from the operators of
    every descriptor), ``icp`` orthogonal ICP passes, then ``fixed_iters`` fixed-size iterations
    (:func:`~pcgau.matching.fmaps.refine_fixed`)."""
    UM, UN = UM[:, :kk], UN[:, :kk]
    dM, dN = descriptors
    orientation = None
    if orient > 0:
        orientation = (orient, orientation_operators(M.V, M.F, UM, dM), orientation_operators(N.V, N.F, UN, dN))
    lap_M, lap_N = UM.T @ (M.stiffness @ UM), UN.T @ (N.stiffness @ UN)
    C = fmaps.no17(UM, UN, M.mass, N.mass, dM, dN, lap_M, lap_N, icp=icp, orientation=orientation)
    if fixed_iters:
        C, _ = fmaps.refine_fixed(p2p_from_fmap(C, UM, UN), UM, UN, N.mass, fixed_iters)
    return C


def _orient_weight(orient, landmarks):
    """The orientation term's weight: ``orient`` without landmarks, 0 with them (the landmarks'
    heat-kernel descriptors already tell left from right; the paper's NO17 has no such term)."""
    if orient < 0:
        raise InputError("orient", f"must be >= 0, got {orient}")
    return 0.0 if len(landmarks) and len(landmarks[0]) else float(orient)


def run_no17(
    M,
    N,
    PM,
    PN,
    k,
    corr=None,
    landmarks=(),
    descriptors=None,
    alt=None,
    icp=_D["icp"],
    n_lb=_D["n_lb"],
    orient=_D["orient"],
    fixed_iters=_D["fixed_iters"],
    start=_D["start"],
):
    """Method ``no17``: Nogneng & Ovsjanikov 2017 at k (see :func:`pcgau.pipeline.match`); without
    landmarks, with the orientation-preserving term of weight ``orient``. ``start``: where the
    optimization runs: ``own``, in PM, PN (the paper); ``lb``, in the LB eigenfunctions of both
    shapes (or in ``alt``), its point-wise map then refined in PM, PN by ``max(1, fixed_iters)``
    fixed-size iterations; ``auto``, both, and the own start's map refined by those iterations in
    LB (or ``alt``) and then in PM, PN, keeping the map of lowest spectral leak of the three, as
    ZoomOut's ``upsample="auto"`` does (:func:`_lowest_leak`; docs/benchmarks.md compares the
    criteria and measures the third map)."""
    _, _, descriptors = _no17_setup(M, N, landmarks, descriptors, n_lb)
    orient, start = _orient_weight(orient, landmarks), _check_path("start", start)
    AM, AN = (M.lb(k)[1], N.lb(k)[1]) if alt is None else (alt[0][:, :k], alt[1][:, :k])
    iters, maps = max(1, fixed_iters), []
    if start != LB:
        C = _no17_at(M, N, PM, PN, k, descriptors, icp, orient, fixed_iters)
        maps.append((C, p2p_from_fmap(C, PM, PN)))
    if start != "own":
        C = _no17_at(M, N, AM, AN, k, descriptors, icp, orient, fixed_iters)
        maps.append(fmaps.refine_fixed(p2p_from_fmap(C, AM, AN), PM, PN, N.mass, iters))
    if start == "auto":  # the own start through the other basis's iterations, then back
        _, via = fmaps.refine_fixed(maps[0][1], AM, AN, N.mass, iters)
        maps.append(fmaps.refine_fixed(via, PM, PN, N.mass, iters))
    return maps[0] if len(maps) == 1 else _lowest_leak(maps, M, N, k)


def map_leak(p2p, M, N, k):
    """The judge of the candidate maps of size k (:func:`_lowest_leak`): the spectral leak
    (:func:`~pcgau.evaluation.metrics.spectral_leak`) of M's first k/2 LB eigenfunctions, pulled
    back through the map N -> M, out of the span of N's first 2k. A map that tears a limb or
    swaps parts sends smooth functions to rough ones, past twice the basis's size, while a good
    map's small errors mostly stay below it. (Out of N's first k only, the judge of before, a
    map of remeshed FAUST that swaps parts leaked less than both right maps of its pair:
    docs/benchmarks.md, "The judge".) Judged in LB for every basis."""
    return spectral_leak(p2p, M.lb(k)[1][:, : max(1, k // 2)], N.lb(2 * k)[1], N.mass)


def _lowest_leak(maps, M, N, k):
    """The (C, p2p) of ``maps`` whose point-wise map has the lowest :func:`map_leak` at k (the
    first on a tie)."""
    return maps[int(np.argmin([map_leak(p2p, M, N, k) for _, p2p in maps]))]


def _check_path(name, value):
    """``value`` if it is one of the paths of :data:`~pcgau.defaults.UPSAMPLE` (own, lb, auto)."""
    if value not in UPSAMPLE:
        raise InputError(name, f"unknown path {value!r}; choose one of {', '.join(UPSAMPLE)}")
    return value


# ----- the registry entries ---------------------------------------------------------------------

ICP = Param(
    "icp", _D["icp"], "NO17's ICP passes", ("no17", "icp"), check=lambda v: None if v >= 0 else f"must be >= 0, got {v}"
)
N_LB = Param(
    "n_lb",
    _D["n_lb"],
    "LB eigenpairs behind the WKS and heat-kernel descriptors",
    ("no17", "n_lb"),
    check=lambda v: None if v >= 2 else f"must be at least 2, got {v}",
)
ORIENT = Param(
    "orient",
    _D["orient"],
    "weight of the orientation-preserving term (Ren et al. 2018) in NO17 without landmarks, relative "
    "to the descriptor commutativity (0: none; with landmarks the term is off)",
    ("no17", "orient"),
    check=lambda v: None if v >= 0 else f"must be >= 0, got {v}",
)
FIXED_ITERS = Param(
    "fixed_iters",
    _D["fixed_iters"],
    "NO17's fixed-size iterations after the ICP passes (C from the point-wise map, which needs no "
    "orthogonal C; 0 is the paper's NO17)",
    ("no17", "fixed_iters"),
    check=lambda v: None if v >= 0 else f"must be >= 0, got {v}",
)
# k0 is ZoomOut's (its config key), declared here as the partial method shares it
K0 = Param("k0", _D["k0"], "size of the initial NO17 map", ("zoomout", "k0"), check=positive_int)

register(Method("gt", "GT", run_gt, needs_gt=True))
START = Param(
    "start",
    _D["start"],
    "where NO17's optimization runs: the basis itself (own, the paper), LB (lb; its map then refined "
    "in the basis), or both, with the own map also refined in LB and back, keeping the map of lowest "
    "spectral leak, as ZoomOut's auto (auto; docs/benchmarks.md)",
    ("no17", "start"),
    UPSAMPLE,
)

register(Method("no17", "NO17", run_no17, params=(ICP, N_LB, ORIENT, FIXED_ITERS, START), needs_descriptors=True))
