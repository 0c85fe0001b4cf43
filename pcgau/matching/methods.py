"""The matching methods: GT, NO17 and ZoomOut, each a run function and a registry entry.

Each works for any basis orthonormal in the mass (PC-GAU, LB, a plug-in's), takes the pair's
shapes and bases, and returns C (k, k) and the point-wise map N -> M (:func:`pcgau.pipeline.match`
calls them through the registry):

- ``gt``: C from the ground-truth correspondence (the paper's section 4.1);
- ``no17``: Nogneng & Ovsjanikov 2017, from WKS and landmark heat-kernel descriptors of ``n_lb``
  LB eigenpairs, with ``icp`` ICP passes (section 4.2). Without landmarks (WKS alone), the
  orientation-preserving term of Ren et al. 2018 (:mod:`pcgau.matching.orientation`) of weight
  ``orient`` keeps the map from ending left/right mirrored; with landmarks it is off;
- ``zoomout``: NO17 at ``k0``, then ZoomOut to k (section 4.3). ``init``: the first map on k0
  atoms, NO17 solved there (``k0``, the paper), NO17's own map at k (``no17``: a map that NO17
  at k0 half-flips may be right at k, and the other way round), or both (``auto``, judged as
  below). ``upsample``: ``own`` (the paper) upsamples in the given bases; ``lb`` in the LB
  eigenfunctions of both shapes, then ``final_iters`` fixed-size iterations
  (:func:`~pcgau.matching.fmaps.refine_fixed`) in the given bases; ``auto`` runs both paths and
  keeps the map of the lower :func:`map_leak`, the spectral leak of M's first k/2 LB
  eigenfunctions out of N's first 2k (a map that tears or swaps parts creates high frequencies; no
  ground truth and no landmark is used, docs/remeshed.md). ``alt`` replaces the LB eigenfunctions
  of the second path by other bases (to give LB itself two starts under ``auto``, the PC-GAU
  atoms). ``polish``: the kept map's last ``final_iters`` fixed-size iterations on the given bases
  and the first ``polish`` LB eigenfunctions (``k``: k) at once (:func:`~pcgau.matching.fmaps.refine_joint`).
"""

import numpy as np

from ..defaults import DEFAULTS as _D
from ..defaults import LB, UPSAMPLE, ZOOMOUT_INITS, polish_size
from ..errors import InputError, check_positive_int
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


def run_zoomout(
    M,
    N,
    PM,
    PN,
    k,
    corr=None,
    landmarks=(),
    descriptors=None,
    alt=None,
    k0=_D["k0"],
    icp=_D["icp"],
    n_lb=_D["n_lb"],
    upsample=_D["upsample"],
    final_iters=_D["final_iters"],
    orient=_D["orient"],
    fixed_iters=_D["fixed_iters"],
    init=_D["init"],
    start=_D["start"],
    polish=_D["polish"],
):
    """Method ``zoomout``: from NO17 (solved at k0, NO17's own map at k projected onto k0 atoms,
    or both: ``init``), ZoomOut to k, upsampled as ``upsample`` says, the kept map polished beside
    ``polish`` LB eigenfunctions (see :func:`pcgau.pipeline.match`)."""
    return run_zoomout_sizes(
        M, N, PM, PN, [k], corr, landmarks, descriptors, alt, k0, icp, n_lb, upsample, final_iters, orient,
        fixed_iters, init, start, polish,
    )[0]  # fmt: skip


def run_zoomout_sizes(
    M,
    N,
    PM,
    PN,
    ks,
    corr=None,
    landmarks=(),
    descriptors=None,
    alt=None,
    k0=_D["k0"],
    icp=_D["icp"],
    n_lb=_D["n_lb"],
    upsample=_D["upsample"],
    final_iters=_D["final_iters"],
    orient=_D["orient"],
    fixed_iters=_D["fixed_iters"],
    init=_D["init"],
    start=_D["start"],
    polish=_D["polish"],
):
    """:func:`run_zoomout` at each k of ``ks`` (bases with at least max(ks) atoms). ``init="k0"``:
    one NO17 map at k0 and one ZoomOut run per path, taken at every size on the way;
    ``init="no17"``: for each k, NO17's map at k (:func:`run_no17`, with ``start``), its C on the
    first k0 atoms of each path's bases, and ZoomOut from there; ``init="auto"``: both, keeping
    the map of lower spectral leak (:func:`_lowest_leak`, the judge of ``upsample="auto"``).
    Then each kept map is polished (:func:`_polished`)."""
    if polish not in (0, "k"):  # "k": as many LB eigenfunctions as the basis has atoms, at each k
        polish = check_positive_int("polish", polish)  # at most n - 1 are solved for
    args = (corr, landmarks, descriptors, alt, k0, icp, n_lb, upsample, final_iters, orient, fixed_iters)
    maps = _zoomout_kept(M, N, PM, PN, ks, *args, init, start)
    return _polished(maps, M, N, PM, PN, ks, polish, final_iters)


def _polished(maps, M, N, PM, PN, ks, polish, iters):
    """Each (C, p2p) of ``maps`` (one per k of ``ks``) after ``iters`` fixed-size iterations on the
    first k atoms of PM, PN and the first ``polish`` LB eigenfunctions (``"k"``: k; n - 1 if fewer)
    of both shapes at once (:func:`~pcgau.matching.fmaps.refine_joint`), C projected in PM, PN."""
    if not polish:
        return maps
    sizes = [polish_size(polish, k) for k in ks]
    LM, LN = M.lb(max(sizes))[1], N.lb(max(sizes))[1]
    p2ps = [fmaps.refine_joint(p2p, [(PM[:, :k], PN[:, :k]), (LM[:, :K], LN[:, :K])], N.mass, iters)
            for k, K, (_, p2p) in zip(ks, sizes, maps)]  # fmt: skip
    return [(fmap_from_p2p(p2p, PM[:, :k], PN[:, :k], N.mass), p2p) for k, p2p in zip(ks, p2ps)]


def _zoomout_kept(M, N, PM, PN, ks, corr, landmarks, descriptors, alt, k0, icp, n_lb, upsample, final_iters,
                  orient, fixed_iters, init, start):  # fmt: skip
    """:func:`run_zoomout_sizes` before the polish."""
    kmax = max(ks)
    kk = check_positive_int("k0", k0, min(ks), "k")
    upsample = _check_upsample(upsample, final_iters)
    _, _, descriptors = _no17_setup(M, N, landmarks, descriptors, n_lb)
    if _check_init(init) == "auto" or (init == "no17" and len(ks) > 1):
        args = (corr, landmarks, descriptors, alt, k0, icp, n_lb, upsample, final_iters, orient, fixed_iters)
        return _each_start(M, N, PM, PN, ks, args, init, start)
    PM, PN = PM[:, :kmax], PN[:, :kmax]
    if init == "no17":
        p2p = run_no17(M, N, PM, PN, kmax, corr, landmarks, descriptors, alt, icp, n_lb, orient, fixed_iters, start)[1]

        def first(UM, UN):
            return fmap_from_p2p(p2p, UM[:, :kk], UN[:, :kk], N.mass)
    else:
        orient = _orient_weight(orient, landmarks)

        def first(UM, UN):
            return _no17_at(M, N, UM, UN, kk, descriptors, icp, orient, fixed_iters)

    return _zoomout_paths(M, N, PM, PN, ks, alt, first, upsample, final_iters)


def _each_start(M, N, PM, PN, ks, args, init, start):
    """:func:`run_zoomout_sizes` under ``init="auto"`` (both starts, the map of lower spectral leak
    kept at each k), or ``init="no17"`` at several sizes (each from its own NO17 map); ``args``:
    its arguments from ``corr`` to ``fixed_iters``."""
    if init == "no17":
        return [_zoomout_kept(M, N, PM, PN, [k], *args, init, start)[0] for k in ks]
    both = [_zoomout_kept(M, N, PM, PN, ks, *args, i, start) for i in ZOOMOUT_INITS[:2]]
    return [_lowest_leak(candidates, M, N, k) for k, candidates in zip(ks, zip(*both))]


def _zoomout_paths(M, N, PM, PN, ks, alt, first, upsample, final_iters):
    """ZoomOut to each k of ``ks`` along the ``upsample`` path(s) from ``first(UM, UN)``, the C on
    k0 atoms of the bases ``UM, UN`` where a path starts (see :func:`run_zoomout_sizes`)."""
    kmax = max(ks)
    if upsample == "own":
        return fmaps.zoomout_sizes(first(PM, PN), PM, PN, N.mass, ks)
    # the LB atoms come from the same M.lb(k) solve as zoomout_map's (not a separate k0 solve)
    AM, AN = (M.lb(kmax)[1], N.lb(kmax)[1]) if alt is None else (alt[0][:, :kmax], alt[1][:, :kmax])
    polished = _upsampled_in(first(AM, AN), AM, AN, PM, PN, N.mass, ks, final_iters)
    if upsample == LB:
        return polished
    own = fmaps.zoomout_sizes(first(PM, PN), PM, PN, N.mass, ks)
    return [_lowest_leak(candidates, M, N, k) for k, candidates in zip(ks, zip(own, polished))]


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


def _check_init(init):
    if init not in ZOOMOUT_INITS:
        raise InputError("init", f"unknown start {init!r}; choose one of {', '.join(ZOOMOUT_INITS)}")
    return init


def _check_upsample(upsample, final_iters):
    check_positive_int("final_iters", final_iters, 1000, "1000")
    return _check_path("upsample", upsample)


def zoomout_map(M, N, C0, Phi_M, Phi_N, k=_D["k"], upsample="own", final_iters=_D["final_iters"]):
    """ZoomOut from C0 (k0, k0) to (k, k), as :func:`match` runs it after NO17.

    ``own``: C0 is in ``Phi_M, Phi_N`` and the upsampling runs there. ``lb``: C0 is in the first
    k0 LB eigenfunctions of M and N, the upsampling runs in LB, then ``final_iters`` fixed-size
    iterations (:func:`~pcgau.matching.fmaps.refine_fixed`) in ``Phi_M, Phi_N``.

    Returns C (k, k), p2p (n_N,) int64.
    """
    PM, PN = Phi_M[:, :k], Phi_N[:, :k]
    if upsample not in ("own", LB):
        raise InputError(
            "upsample", f"zoomout_map upsamples in the bases themselves (own) or in LB (lb), not {upsample!r}"
        )
    check_positive_int("final_iters", final_iters, 1000, "1000")
    if upsample == "own":
        return fmaps.zoomout(C0, PM, PN, N.mass, k)
    return _upsampled_in(C0, M.lb(k)[1], N.lb(k)[1], PM, PN, N.mass, [k], final_iters)[0]


def _upsampled_in(C0, AM, AN, PM, PN, mass_N, ks, final_iters):
    """ZoomOut's second path at each k of ``ks``: the upsampling from C0 in the atoms ``AM, AN``
    (LB's, or another basis's), then ``final_iters`` fixed-size iterations in ``PM, PN``."""
    maps = fmaps.zoomout_sizes(C0, AM, AN, mass_N, ks)
    return [fmaps.refine_fixed(p2p, PM[:, :k], PN[:, :k], mass_N, final_iters) for k, (_, p2p) in zip(ks, maps)]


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
register(
    Method(
        "zoomout",
        "ZoomOut",
        run_zoomout,
        needs_descriptors=True,
        run_sizes=run_zoomout_sizes,
        params=(
            K0,
            ICP,
            N_LB,
            ORIENT,
            FIXED_ITERS,
            Param("upsample", _D["upsample"], "where NO17 and the upsampling from k0 to k run: the basis itself "
                  "(own, the paper), LB (lb), or both, keeping the map that sends low LB frequencies to low "
                  "frequencies best (auto; docs/remeshed.md)", ("zoomout", "upsample"), UPSAMPLE),
            Param("final_iters", _D["final_iters"], "fixed-size iterations in the basis after the LB upsampling"),
            Param("init", _D["init"], "ZoomOut's first map: NO17 solved at k0 atoms (k0, the paper), NO17's "
                  "own map at k on its first k0 atoms (no17), or both, keeping the map of lower spectral leak "
                  "(auto; docs/benchmarks.md)", ("zoomout", "init"), ZOOMOUT_INITS),
            START,
            Param("polish", _D["polish"], "LB eigenfunctions beside the basis in ZoomOut's last final_iters "
                  "fixed-size iterations, so that a point is matched where both agree (k: as many as the "
                  "basis has atoms; 0: none, the paper; docs/benchmarks.md)", ("zoomout", "polish"),
                  check=lambda v: None if v >= 0 else f"must be >= 0 or k, got {v}", words=("k",)),
        ),
    )
)  # fmt: skip
