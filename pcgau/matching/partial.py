"""A partial-aware method: ZoomOut along a slanted diagonal set by the area ratio (``partial``).

When N is a part of M (or both are parts of one body), the functional map of the part is not
square: by Weyl's law the i-th atom of a part of area a_N oscillates like the (i a_M / a_N)-th of
the whole, so C (k_N, k_M) has a *slanted* diagonal of slope r = a_N / a_M and rank about r k
(Rodolà et al. 2017, "Partial functional correspondence"; ZoomOut's partial setting, Melzi et al.
2019). The same holds for PC-GAU's atoms, the principal components of Gaussians of one width
scattered over the part (a kernel of one width: its PCs are ordered by frequency as LB's). This
method keeps that structure all the way:

1. NO17 (:func:`pcgau.matching.fmaps.no17`: descriptors, their commutativity and the
   Laplacian's) at the rectangular size (r k0, k0) instead of (k0, k0);
2. ZoomOut along the slanted diagonal from there to (r k, k), one atom at a time on the longer
   side: at each size the point-wise map N -> M, then ``C = Phi_N.T A_N Phi_M[p2p]``. A source
   point off the part carries an embedding that C sends near zero, far from every target point,
   so the map stays on the part of M that N covers.

With ``indicator`` R > 0 the method alternates, as Rodolà et al. do, the map and a soft
indicator v (n_M,) of the part on M (:func:`overlap_indicator`): R times, v is computed from the
last map and steps 1-2 are run again with M's descriptors multiplied by v (their data term
``C (Phi_M.T A_M diag(v) F_M) ~ Phi_N.T A_N F_N``: a descriptor off the part no longer pulls C);
of the R + 1 maps the one of lowest spectral leak is kept (the criterion of ZoomOut's ``auto``).
Their v-step (an area term and a perimeter term, optimized) is replaced by a closed form: the
function 1 on N carried to M by the map, low-passed in M's atoms; it is as smooth as the atoms
and its area is N's, the two things their two terms ask for.

For r > 1 (a larger target) the slope is taken on M's side: (k, k / r). C is returned (k, k),
zero beyond the slanted block (the same point-wise map). ``area_ratio`` 0 takes r from the
shapes' areas, which needs them at a common scale: partial shapes written at their whole's
scale and loaded with ``scale="file"`` (:mod:`pcgau.synthetic.partial`); meshes each scaled to
unit area give r = 1, a square ZoomOut in the basis itself.
"""

import numpy as np

from ..defaults import DEFAULTS as _D
from ..errors import check_positive_int
from ..geometry.laplacian import mass_vector
from ..params import Param
from ..registry import Method, register
from . import fmaps
from .methods import FIXED_ITERS, ICP, K0, N_LB, ORIENT, _lowest_leak, _no17_setup, _orient_weight
from .orientation import orientation_operators
from .p2p import p2p_from_fmap


def shape_area_ratio(M, N):
    """a_N / a_M from the lumped masses of the shapes."""
    return float(mass_vector(N.mass).sum() / mass_vector(M.mass).sum())


def slanted_size(k, r):
    """(k_N, k_M) of the slanted block at size k and slope r: (round(r k), k) for r <= 1, else
    (k, round(k / r)), each at least 1."""
    if r <= 1:
        return max(1, round(r * k)), k
    return k, max(1, round(k / r))


def slanted_path(start, end):
    """The sizes (k_N, k_M) from ``start`` to ``end``, one atom at a time on the side with more to
    grow, the other side following the straight line between them."""
    (n0, m0), (n1, m1) = start, end
    steps = max(n1 - n0, m1 - m0, 0)
    return [(round(n0 + (n1 - n0) * t / steps), round(m0 + (m1 - m0) * t / steps)) for t in range(1, steps + 1)]


def slanted_zoomout(C0, Phi_M, Phi_N, mass_N, end):
    """ZoomOut from C0 (k_N0, k_M0) along :func:`slanted_path` to the size ``end`` (k_N, k_M):
    returns C (k_N, k_M) and its point-wise map (n_N,)."""
    APhi_N = (mass_vector(mass_N)[:, None] * Phi_N[:, : end[0]]).T
    C = C0
    for kN, kM in slanted_path(C0.shape, end):
        p2p = p2p_from_fmap(C, Phi_M, Phi_N)
        C = APhi_N[:kN] @ Phi_M[p2p, :kM]
    return C, p2p_from_fmap(C, Phi_M, Phi_N)


def overlap_indicator(p2p, Phi_M, mass_N):
    """A soft indicator (n_M,) in [0, 1] of the part of M that N covers, from a map N -> M
    ``p2p`` (n_N,): the function 1 on N carried to M, low-passed in the atoms ``Phi_M`` (n_M, k_M).

    The area of N that lands on each vertex of M, over that vertex's own area, is the density of
    the push-forward of N's area (about 1 where the map covers M, 0 elsewhere); its coefficients
    in the A_M-orthonormal atoms are ``Phi_M.T w`` (``w``: the area landing on each vertex), so
    the low-passed density is ``Phi_M Phi_M.T w``, clipped to [0, 1]. With an exact map and
    enough atoms its A_M-weighted sum is N's area.
    """
    w = np.bincount(np.asarray(p2p), weights=mass_vector(mass_N), minlength=Phi_M.shape[0])
    return np.clip(Phi_M @ (Phi_M.T @ w), 0.0, 1.0)


def _no17_slanted(M, N, PM, PN, size, descriptors, icp, orient):
    """NO17's C at the rectangular ``size`` (k_N, k_M) in the first atoms of PM and PN."""
    kN, kM = size
    UM, UN = PM[:, :kM], PN[:, :kN]
    dM, dN = descriptors
    orientation = None
    if orient > 0:
        orientation = (orient, orientation_operators(M.V, M.F, UM, dM), orientation_operators(N.V, N.F, UN, dN))
    lap_M, lap_N = UM.T @ (M.stiffness @ UM), UN.T @ (N.stiffness @ UN)
    return fmaps.no17(UM, UN, M.mass, N.mass, dM, dN, lap_M, lap_N, icp=icp, orientation=orientation)


def run_partial(
    M,
    N,
    PM,
    PN,
    k,
    corr=None,
    landmarks=(),
    descriptors=None,
    alt=None,
    k0=K0.default,
    icp=ICP.default,
    n_lb=N_LB.default,
    orient=ORIENT.default,
    fixed_iters=FIXED_ITERS.default,
    area_ratio=_D["area_ratio"],
    indicator=_D["indicator"],
):
    """Method ``partial``: NO17 at the slanted size of k0 (and its ``fixed_iters`` fixed-size
    iterations), then ZoomOut along the slanted diagonal to that of k (see the module).
    ``area_ratio``: the slope, 0 for :func:`shape_area_ratio`; ``indicator``: rounds of the
    overlap indicator on M (0: none). Returns C (k, k), zero beyond the slanted block, and p2p
    (n_N,)."""
    k0 = check_positive_int("k0", k0, k, "k")
    r = area_ratio or shape_area_ratio(M, N)
    _, _, (dM, dN) = _no17_setup(M, N, landmarks, descriptors, n_lb)
    orient = _orient_weight(orient, landmarks)

    def one_map(v=None):
        """Steps 1-2, with M's descriptors weighted by the indicator ``v`` (n_M, 1) if given."""
        size = slanted_size(k0, r)
        C0 = _no17_slanted(M, N, PM, PN, size, (dM if v is None else v * dM, dN), icp, orient)
        if fixed_iters:
            UM, UN = PM[:, : size[1]], PN[:, : size[0]]
            C0, _ = fmaps.refine_fixed(p2p_from_fmap(C0, UM, UN), UM, UN, N.mass, fixed_iters)
        return slanted_zoomout(C0, PM[:, :k], PN[:, :k], N.mass, slanted_size(k, r))

    maps = [one_map()]
    for _ in range(indicator):
        maps.append(one_map(overlap_indicator(maps[-1][1], PM[:, :k], N.mass)[:, None]))
    C, p2p = _lowest_leak(maps, M, N, k) if indicator else maps[0]
    full = np.zeros((k, k))
    full[: C.shape[0], : C.shape[1]] = C
    return full, p2p


AREA_RATIO = Param(
    "area_ratio",
    _D["area_ratio"],
    "slope of the partial method's slanted diagonal, the target's area over the source's (0: from the "
    "shapes' areas, which needs them at one scale: scale: file)",
    ("partial", "area_ratio"),
    check=lambda v: None if v >= 0 else f"must be >= 0, got {v}",
)

INDICATOR = Param(
    "indicator",
    _D["indicator"],
    "rounds of the partial method's soft indicator of the overlap on the source: each solves the "
    "map again with the source's descriptors weighted by it, the map of lowest spectral leak kept (0: none)",
    ("partial", "indicator"),
    check=lambda v: None if 0 <= v <= 10 else f"must be 0 to 10, got {v}",
)

register(
    Method(
        "partial",
        "Partial",
        run_partial,
        needs_descriptors=True,
        params=(K0, ICP, N_LB, ORIENT, FIXED_ITERS, AREA_RATIO, INDICATOR),
    )
)
