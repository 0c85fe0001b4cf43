"""The matching method ZoomOut (``zoomout``): its run functions and its registry entry.

Like GT and NO17 (:mod:`pcgau.matching.methods`, whose NO17 at a size, descriptors, judge of
candidate maps and parameters it shares), it works for any basis orthonormal in the mass, takes the
pair's shapes and bases, and returns C (k, k) and the point-wise map N -> M
(:func:`pcgau.pipeline.match` calls it through the registry).

``zoomout``: NO17 at ``k0``, then ZoomOut to k (section 4.3). ``init``: the first map on k0
atoms, NO17 solved there (``k0``, the paper), NO17's own map at k (``no17``: a map that NO17
at k0 half-flips may be right at k, and the other way round), or both (``auto``, judged as
below). ``upsample``: ``own`` (the paper) upsamples in the given bases; ``lb`` in the LB
eigenfunctions of both shapes, then ``final_iters`` fixed-size iterations
(:func:`~pcgau.matching.fmaps.refine_fixed`) in the given bases; ``auto`` runs both paths and
keeps the map of the lower :func:`~pcgau.matching.methods.map_leak`, the spectral leak of M's
first k/2 LB eigenfunctions out of N's first 2k (a map that tears or swaps parts creates high
frequencies; no ground truth and no landmark is used, docs/remeshed.md). ``alt`` replaces the LB
eigenfunctions of the second path by other bases (to give LB itself two starts under ``auto``,
the PC-GAU atoms). ``polish``: the kept map's last ``final_iters`` fixed-size iterations on the
given bases and the first ``polish`` LB eigenfunctions (``k``: k) at once
(:func:`~pcgau.matching.fmaps.refine_joint`).
"""

from ..defaults import DEFAULTS as _D
from ..defaults import LB, UPSAMPLE, ZOOMOUT_INITS, polish_size
from ..errors import InputError, check_positive_int
from ..params import Param
from ..registry import Method, register
from . import fmaps
from .methods import (
    FIXED_ITERS,
    ICP,
    K0,
    N_LB,
    ORIENT,
    START,
    _check_path,
    _lowest_leak,
    _no17_at,
    _no17_setup,
    _orient_weight,
    run_no17,
)
from .p2p import fmap_from_p2p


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
    ``init="no17"``: for each k, NO17's map at k (:func:`~pcgau.matching.methods.run_no17`, with
    ``start``), its C on the first k0 atoms of each path's bases, and ZoomOut from there;
    ``init="auto"``: both, keeping the map of lower spectral leak
    (:func:`~pcgau.matching.methods._lowest_leak`, the judge of ``upsample="auto"``).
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


# ----- the registry entry -----------------------------------------------------------------------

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
