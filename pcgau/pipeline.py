"""The method end to end on a pair of shapes, shared by the command line and the workflow.

    from pcgau.correspondence import Correspondence
    from pcgau.pipeline import basis, evaluate, match
    from pcgau.shape import load_shape

    M, N = load_shape("tr_reg_000.off"), load_shape("tr_reg_007.off")  # two FAUST registrations
    corr = Correspondence.identity(M.n, N.n)         # the same vertex order: the ground truth
    PM, PN = basis(M), basis(N)                      # PC-GAU, the default basis: (n, 60) atoms
    lm = corr.landmarks([500, 1500, 2500, 3500, 4500, 5500])  # (lm_M, lm_N) vertex ids
    C, p2p = match(M, N, PM, PN, "zoomout", landmarks=lm)     # C (60, 60); p2p: N -> M
    err, age = evaluate(M, p2p, corr)                # geodesic errors on M (unit area), their mean
    print(f"AGE {age:.4f}")

Defaults are the paper's: k=60, PC-GAU with q=1000, sigma=0.05 and normalization; NO17 with
WKS and landmark heat-kernel maps from 200 LB eigenpairs, weights 0.1/1/1e-3, 5 ICP passes;
ZoomOut from NO17 at k0=20, upsampled in the basis itself (``upsample`` in :func:`match`).
"""

import inspect

import numpy as np

from . import fmaps, metrics, registry
from .descriptors import no17_descriptors
from .errors import InputError, check_positive_int
from .p2p import fmap_from_p2p, p2p_from_fmap
from .progress import report

# Read from pcgau.registry: the names (BASES, METHODS, live, see __getattr__ below), the defaults
# and ZoomOut's upsampling paths (see match).
DEFAULTS = {name: registry.DEFAULTS[name] for name in ("k", "q", "sigma", "normalize", "k0", "icp", "n_lb_descr")}
UPSAMPLE = registry.UPSAMPLE
_D = registry.DEFAULTS


def __getattr__(name):
    """``BASES`` and ``METHODS``: the names registered in :mod:`pcgau.registry` now."""
    if name == "BASES":
        return registry.basis_names()
    if name == "METHODS":
        return registry.method_names()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def basis(shape, kind=_D["basis"], k=_D["k"], workers=None, **params):
    """Atoms (n, k) of the registered basis ``kind`` (``pcgau``, ``lb``, ...) on a :class:`~pcgau.shape.Shape`.

    ``params`` are the basis's parameters (PC-GAU: ``q``, ``sigma``, ``normalize``, ``sampling``);
    those of other registered bases are ignored, so one set of keywords serves every kind.
    """
    spec = registry.basis(kind)
    unknown = set(params) - registry.param_names()
    if unknown:
        raise InputError("basis", f"unknown parameter {sorted(unknown)[0]!r} for basis {kind!r}")
    own = {p.name: params[p.name] for p in spec.params if p.name in params}
    if workers is not None and "workers" in inspect.signature(spec.compute).parameters:
        own["workers"] = workers
    return spec.compute(shape, k, **own)


def match(
    M,
    N,
    Phi_M,
    Phi_N,
    method,
    corr=None,
    landmarks=(),
    k=_D["k"],
    k0=_D["k0"],
    icp=_D["icp"],
    n_lb_descr=_D["n_lb_descr"],
    descriptors=None,
    upsample=_D["upsample"],
    final_iters=_D["final_iters"],
    alt=None,
):
    """Estimate C (k, k) and the point-wise map N -> M with ``method``.

    Parameters
    ----------
    M, N : :class:`~pcgau.shape.Shape` source and target
    Phi_M, Phi_N : (n, >= k) bases (any A-orthonormal basis)
    method : a registered method (:mod:`pcgau.registry`): ``gt`` (C from the ground truth ``corr``),
        ``no17`` or ``zoomout`` (NO17 at k0, then ZoomOut to k); it takes the keywords it declares
    corr : :class:`~pcgau.correspondence.Correspondence`, needed by ``gt``
    landmarks : (lm_M, lm_N) vertex-id pairs used by NO17's heat-kernel descriptors
    descriptors : (desc_M, desc_N) precomputed :func:`~pcgau.descriptors.no17_descriptors`, or None
        to compute them from ``n_lb_descr`` LB eigenpairs and ``landmarks``
    upsample : ZoomOut only. ``own`` (the paper): NO17 at k0 and ZoomOut's upsampling in the
        given bases. ``lb``: NO17 at k0 and the upsampling to k in the LB eigenfunctions of both
        shapes, then ``final_iters`` fixed-size iterations (:func:`~pcgau.fmaps.refine_fixed`) in
        the given bases; for LB itself this is ZoomOut followed by ``final_iters`` more LB
        iterations, so both bases get the same pipeline (see docs/remeshed.md for why).
        ``auto``: both paths, the given bases' own and the one in ``alt``, the second followed
        by ``final_iters`` fixed-size iterations in the given bases; the map kept is the one with
        the lower :func:`~pcgau.metrics.spectral_leak` of M's first k/2 LB eigenfunctions out of
        N's first k (a map that tears or swaps parts creates high frequencies). No ground truth
        and no landmark is used (docs/remeshed.md).
    alt : ``lb`` and ``auto``: the (Psi_M, Psi_N) bases of the second path instead of the LB
        eigenfunctions of both shapes. To give LB itself the same two starts as PC-GAU under
        ``auto``, pass the PC-GAU atoms here.

    Returns C (k, k), p2p (n_N,) int64.
    """
    return match_sizes(
        M, N, Phi_M, Phi_N, method, [k], corr, landmarks, k0, icp, n_lb_descr, descriptors, upsample, final_iters, alt
    )[0]


def match_sizes(
    M,
    N,
    Phi_M,
    Phi_N,
    method,
    ks,
    corr=None,
    landmarks=(),
    k0=_D["k0"],
    icp=_D["icp"],
    n_lb_descr=_D["n_lb_descr"],
    descriptors=None,
    upsample=_D["upsample"],
    final_iters=_D["final_iters"],
    alt=None,
):
    """:func:`match` at each basis size of ``ks``: ``[(C, p2p) for k in ks]``, the same maps.

    A method that can share work between sizes declares ``run_sizes`` in the registry (ZoomOut:
    one run to the largest k passes through the smaller ones, :func:`pcgau.fmaps.zoomout_sizes`);
    the others run once per k. The workflow computes all the sizes of a pair in one job.
    """
    limit = min(Phi_M.shape[1], Phi_N.shape[1])
    ks = [check_positive_int("k", k, limit, "the basis size") for k in ks]
    spec = registry.method(method)
    given = {"k0": k0, "icp": icp, "n_lb_descr": n_lb_descr, "upsample": upsample, "final_iters": final_iters}
    params = {p.name: given.get(p.name, p.default) for p in spec.params}
    if spec.run_sizes is not None:
        return spec.run_sizes(M, N, Phi_M, Phi_N, ks, corr, landmarks, descriptors, alt, **params)
    return [spec.run(M, N, Phi_M[:, :k], Phi_N[:, :k], k, corr, landmarks, descriptors, alt, **params) for k in ks]


def run_gt(M, N, PM, PN, k, corr, landmarks=(), descriptors=None, alt=None):
    """Method ``gt``: C from the ground-truth correspondence, then its point-wise map."""
    if corr is None:
        raise InputError("gt", "the ground-truth method needs a correspondence")
    if corr.full:
        C = fmap_from_p2p(corr.corr_M, PM, PN, N.mass)
    else:
        if len(corr.corr_N) < k:
            raise InputError("correspondence", f"{len(corr.corr_N)} corresponding points are fewer than k={k}")
        C = fmaps.fmap_from_pairs(corr.corr_M, corr.corr_N, PM, PN)
    return C, p2p_from_fmap(C, PM, PN)


def _no17_setup(M, N, landmarks, descriptors, n_lb_descr):
    """Landmark vertex ids (lm_M, lm_N) and NO17's descriptors (given, or from the LB eigenpairs)."""
    lm_M, lm_N = (np.asarray(landmarks[0]), np.asarray(landmarks[1])) if len(landmarks) else (np.zeros(0, int),) * 2
    if descriptors is None:
        report("NO17: descriptors from %d LB eigenpairs of each shape", n_lb_descr)
        descriptors = no17_descriptors(M.lb(n_lb_descr), N.lb(n_lb_descr), M.mass, lm_M, lm_N)
    return lm_M, lm_N, descriptors


def _no17_at(M, N, UM, UN, kk, descriptors, icp):
    """NO17's C (kk, kk) in the first kk columns of the bases UM, UN."""
    UM, UN = UM[:, :kk], UN[:, :kk]
    dM, dN = descriptors
    return fmaps.no17(UM, UN, M.mass, N.mass, dM, dN, UM.T @ (M.stiffness @ UM), UN.T @ (N.stiffness @ UN), icp=icp)


def run_no17(
    M, N, PM, PN, k, corr=None, landmarks=(), descriptors=None, alt=None, icp=_D["icp"], n_lb_descr=_D["n_lb_descr"]
):
    """Method ``no17``: Nogneng & Ovsjanikov 2017 at k (see :func:`match`)."""
    _, _, descriptors = _no17_setup(M, N, landmarks, descriptors, n_lb_descr)
    C = _no17_at(M, N, PM, PN, k, descriptors, icp)
    return C, p2p_from_fmap(C, PM, PN)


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
    n_lb_descr=_D["n_lb_descr"],
    upsample=_D["upsample"],
    final_iters=_D["final_iters"],
):
    """Method ``zoomout``: NO17 at k0, then ZoomOut to k, upsampled as ``upsample`` says (see :func:`match`)."""
    return run_zoomout_sizes(
        M, N, PM, PN, [k], corr, landmarks, descriptors, alt, k0, icp, n_lb_descr, upsample, final_iters
    )[0]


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
    n_lb_descr=_D["n_lb_descr"],
    upsample=_D["upsample"],
    final_iters=_D["final_iters"],
):
    """:func:`run_zoomout` at each k of ``ks`` (bases with at least max(ks) atoms): one NO17 map
    at k0 and one ZoomOut run per path, taken at every size on the way."""
    kmax = max(ks)
    kk = check_positive_int("k0", k0, min(ks), "k")
    upsample = _check_upsample(upsample, final_iters)
    _, _, descriptors = _no17_setup(M, N, landmarks, descriptors, n_lb_descr)
    PM, PN = PM[:, :kmax], PN[:, :kmax]

    def no17_at(UM, UN):
        return _no17_at(M, N, UM, UN, kk, descriptors, icp)

    if upsample == "own":
        return fmaps.zoomout_sizes(no17_at(PM, PN), PM, PN, N.mass, ks)
    # the LB atoms come from the same M.lb(k) solve as zoomout_map's (not a separate k0 solve)
    AM, AN = (M.lb(kmax)[1], N.lb(kmax)[1]) if alt is None else (alt[0][:, :kmax], alt[1][:, :kmax])
    polished = _upsampled_in(no17_at(AM, AN), AM, AN, PM, PN, N.mass, ks, final_iters)
    if upsample == registry.LB:
        return polished
    own = fmaps.zoomout_sizes(no17_at(PM, PN), PM, PN, N.mass, ks)
    # judged in LB for every basis: M's first k/2 eigenfunctions pulled back, against N's first k
    LM, LN = M.lb(kmax)[1], N.lb(kmax)[1]
    out = []
    for k, candidates in zip(ks, zip(own, polished)):
        cost = [metrics.spectral_leak(p2p, LM[:, : max(1, k // 2)], LN[:, :k], N.mass) for _, p2p in candidates]
        out.append(candidates[int(np.argmin(cost))])
    return out


def _check_upsample(upsample, final_iters):
    if upsample not in UPSAMPLE:
        raise InputError("upsample", f"unknown ZoomOut upsampling {upsample!r}; choose one of {', '.join(UPSAMPLE)}")
    check_positive_int("final_iters", final_iters, 1000, "1000")
    return upsample


def zoomout_map(M, N, C0, Phi_M, Phi_N, k=_D["k"], upsample="own", final_iters=_D["final_iters"]):
    """ZoomOut from C0 (k0, k0) to (k, k), as :func:`match` runs it after NO17.

    ``own``: C0 is in ``Phi_M, Phi_N`` and the upsampling runs there. ``lb``: C0 is in the first
    k0 LB eigenfunctions of M and N, the upsampling runs in LB, then ``final_iters`` fixed-size
    iterations (:func:`~pcgau.fmaps.refine_fixed`) in ``Phi_M, Phi_N``.

    Returns C (k, k), p2p (n_N,) int64.
    """
    PM, PN = Phi_M[:, :k], Phi_N[:, :k]
    if upsample not in ("own", registry.LB):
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


def evaluate(M, p2p, corr, D_M=None):
    """Per-point geodesic errors on M (unit area) at the corresponded points, and their mean."""
    err = metrics.geodesic_errors(p2p, corr.corr_M, corr.corr_N, D_M, M.V, M.F)
    return err, metrics.age(err)
