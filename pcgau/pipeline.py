"""The method end to end on a pair of shapes, shared by the command line and the workflow.

    from pcgau.geometry.correspondence import Correspondence
    from pcgau.geometry.shape import load_shape
    from pcgau.pipeline import basis, evaluate, match

    M, N = load_shape("tr_reg_000.off"), load_shape("tr_reg_007.off")  # two FAUST registrations
    corr = Correspondence.identity(M.n, N.n)         # the same vertex order: the ground truth
    PM, PN = basis(M), basis(N)                      # PC-GAU, the default basis: (n, 60) atoms
    lm = corr.landmarks([500, 1500, 2500, 3500, 4500, 5500])  # (lm_M, lm_N) vertex ids
    C, p2p = match(M, N, PM, PN, "zoomout", landmarks=lm)     # C (60, 60); p2p: N -> M
    err, age = evaluate(M, p2p, corr)                # geodesic errors on M (unit area), their mean
    print(f"AGE {age:.4f}")

Defaults are the paper's: k=60, PC-GAU with q=1000 normalized Gaussians; NO17 with WKS and
landmark heat-kernel maps from 200 LB eigenpairs, weights 0.1/1/1e-3, 5 ICP passes; ZoomOut from
NO17 at k0=20; except these, measured on the standard benchmarks (docs/benchmarks.md): PC-GAU's
Gaussians have sigma=0.03 on heat-method distances (the paper's: 0.05 along the edges); NO17 ends
with 5 fixed-size iterations (``fixed_iters``) and keeps the best of its starts
(``start="auto"``: solved in the basis, in LB, and the first refined in LB and back), and
ZoomOut the best of its first maps and upsampling paths (``init="auto"``,
``upsample="auto"``). ``basis(S, **BASIS_PRESETS["paper"])`` and ``match(...,
**PRESETS["paper"])`` are the paper's pipeline.
"""

from . import registry
from .defaults import BASIS_PRESETS, PRESETS, UPSAMPLE  # noqa: F401 (named parameter sets; ZoomOut's paths)
from .defaults import DEFAULTS as _D
from .errors import InputError, check_positive_int
from .evaluation.pair_metrics import ground_truth_errors, up_to_symmetry
from .matching.zoomout import zoomout_map  # noqa: F401 (ZoomOut from a given C0, public here too)


def __getattr__(name):
    """``BASES`` and ``METHODS``: the names registered in :mod:`pcgau.registry` now."""
    if name == "BASES":
        return registry.basis_names()
    if name == "METHODS":
        return registry.method_names()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def build_basis(shape, kind=_D["basis"], k=_D["k"], workers=None, **params):
    """The :class:`~pcgau.registry.Built` of the registered basis ``kind`` on a
    :class:`~pcgau.geometry.shape.Shape`: its atoms (n, k) and its extras (LB's ``evals``,
    the ``sigma`` that ``pcgau_auto`` chose, ...).

    ``params`` are the basis's parameters (PC-GAU: ``q``, ``sigma``, ``normalize``, ``sampling``);
    those of other registered bases are ignored, so one set of keywords serves every kind.
    """
    spec = registry.basis(kind)
    unknown = set(params) - registry.param_names()
    if unknown:
        raise InputError("basis", f"unknown parameter {sorted(unknown)[0]!r} for basis {kind!r}")
    return spec.build(shape, k, workers, **{p.name: params[p.name] for p in spec.params if p.name in params})


def basis(shape, kind=_D["basis"], k=_D["k"], workers=None, **params):
    """Atoms (n, k) of the registered basis ``kind`` (``pcgau``, ``lb``, ...): :func:`build_basis`'s."""
    return build_basis(shape, kind, k, workers, **params).atoms


def method_params(method, params):
    """The parameters of ``method`` among ``params`` (any registered method's names: one set of
    keywords serves every method), each checked by its :class:`~pcgau.registry.Param`, the
    others at their defaults; an unknown name is an :class:`InputError`."""
    spec = registry.method(method)
    known = {p.name for m in registry.methods() for p in m.params}
    unknown = sorted(set(params) - known)
    if unknown:
        raise InputError(method, f"unknown parameter {unknown[0]!r}; the methods take {', '.join(sorted(known))}")
    return {p.name: p.parse(params[p.name]) if p.name in params else p.default for p in spec.params}


def match(M, N, Phi_M, Phi_N, method, corr=None, landmarks=(), k=_D["k"], descriptors=None, alt=None, **params):
    """Estimate C (k, k) and the point-wise map N -> M with ``method``.

    Parameters
    ----------
    M, N : :class:`~pcgau.geometry.shape.Shape` source and target
    Phi_M, Phi_N : (n, >= k) bases (any A-orthonormal basis)
    method : a registered method (:mod:`pcgau.registry`): ``gt`` (C from the ground truth ``corr``),
        ``no17`` (:mod:`pcgau.matching.methods`) or ``zoomout`` (NO17 at k0, then ZoomOut to k;
        :mod:`pcgau.matching.zoomout`)
    corr : :class:`~pcgau.geometry.correspondence.Correspondence`, needed by ``gt``
    landmarks : (lm_M, lm_N) vertex-id pairs used by NO17's heat-kernel descriptors
    descriptors : (desc_M, desc_N) precomputed :func:`~pcgau.matching.descriptors.no17_descriptors`,
        or None to compute them from ``n_lb`` LB eigenpairs and ``landmarks``
    alt : ZoomOut under ``upsample`` ``lb`` and ``auto``, NO17 under ``start`` ``lb`` and ``auto``:
        the (Psi_M, Psi_N) bases of the second path instead of the LB eigenfunctions of both shapes
    params : the method's parameters (:func:`method_params`): ``icp``, ``n_lb``, ``orient``,
        ``fixed_iters`` (NO17, ZoomOut), ``start`` (NO17), ``k0``, ``upsample``, ``final_iters``
        (ZoomOut), a plug-in method's own

    Returns C (k, k), p2p (n_N,) int64.
    """
    return match_sizes(M, N, Phi_M, Phi_N, method, [k], corr, landmarks, descriptors, alt, **params)[0]


def match_sizes(M, N, Phi_M, Phi_N, method, ks, corr=None, landmarks=(), descriptors=None, alt=None, **params):
    """:func:`match` at each basis size of ``ks``: ``[(C, p2p) for k in ks]``, the same maps.

    A method that can share work between sizes declares ``run_sizes`` in the registry (ZoomOut:
    one run to the largest k passes through the smaller ones, :func:`pcgau.matching.fmaps.zoomout_sizes`);
    the others run once per k. The workflow computes all the sizes of a pair in one job.
    """
    limit = min(Phi_M.shape[1], Phi_N.shape[1])
    ks = [check_positive_int("k", k, limit, "the basis size") for k in ks]
    spec = registry.method(method)
    params = method_params(method, params)
    if spec.run_sizes is not None:
        return spec.run_sizes(M, N, Phi_M, Phi_N, ks, corr, landmarks, descriptors, alt, **params)
    return [spec.run(M, N, Phi_M[:, :k], Phi_N[:, :k], k, corr, landmarks, descriptors, alt, **params) for k in ks]


def evaluate(M, p2p, corr, D_M=None, geodesics=_D["evaluation_geodesics"], sym=None):
    """Per-point geodesic errors on M (unit area) at the corresponded points, and their mean (the
    workflow's ``age`` pair metric computes the same): ``(errors, age)``.

    ``geodesics``: the distances, ``edges`` (along the mesh edges, the paper's), ``heat`` (the
    heat method) or ``exact`` (exact polyhedral geodesics, as the literature evaluates); ``D_M``,
    M's (n, n) matrix of them if already computed (``D_M[i, j]`` from j to i).

    ``sym``: the mirrored ground truth, a :class:`~pcgau.geometry.correspondence.Correspondence`
    (:func:`~pcgau.geometry.correspondence.mirrored`: for FAUST_r, the source's ``.sym.vts``
    with the target's ``.vts``); then ``(errors, age, up)`` with ``up`` the workflow's
    ``symmetry`` pair metric: ``{"age_sym", "age_up_to_sym", "mirrored"}``, the AGE against the
    mirrored ground truth, ``min(age, age_sym)`` (the AGE up to symmetry, as the literature
    reports it) and ``age_sym < age``::

        sym = mirrored("vts", ["tr_reg_080.sym.vts", "tr_reg_081.vts"], M, N)
        err, age, up = evaluate(M, p2p, corr, sym=sym)   # up["age_up_to_sym"] <= age
    """
    from .geometry.geodesics import check_method

    check_method(geodesics)
    err, age = ground_truth_errors(M, p2p, corr, D_M, geodesics)
    if sym is None:
        return err, age
    return err, age, up_to_symmetry(age, ground_truth_errors(M, p2p, sym, D_M, geodesics)[1])
