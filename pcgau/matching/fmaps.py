"""Functional maps for any orthonormal basis: ground truth, NO17, ICP and ZoomOut.

``C`` has shape (k_N, k_M) and maps coefficients of a function on the source M to the
coefficients of its transfer on the target N. Bases are (n, k) arrays orthonormal in their
lumped mass; nothing here assumes they are LB eigenfunctions.
"""

import numpy as np

from ..geometry.laplacian import mass_vector
from ..progress import report
from .descriptors import multiplication_operators, project
from .orientation import commutation_gradient, orientation_scale
from .p2p import nearest_neighbors, p2p_from_fmap


def fmap_from_pairs(idx_M, idx_N, Phi_M, Phi_N):
    r"""C from sparse corresponding pairs (M[idx_M[r]] ~ N[idx_N[r]]) by least squares.

    Solves ``min_C || Phi_N[idx_N] C - Phi_M[idx_M] ||_F`` (the reference code's
    ``Phi_N(T,:) \ Phi_M(T,:)``). Needs at least k_N pairs. Returns (k_N, k_M).
    """
    C, *_ = np.linalg.lstsq(Phi_N[np.asarray(idx_N)], Phi_M[np.asarray(idx_M)], rcond=None)
    return C


def fmap_from_pairs_on_source(idx_M, idx_N, Phi_M, Phi_N):
    """C from sparse corresponding pairs fitted on the source side, for partial ground truth:
    ``min_C || Phi_M[idx_M] C.T - Phi_N[idx_N] ||_F``, the transferred embeddings that
    :func:`~pcgau.matching.p2p.p2p_from_fmap` compares with the target's. When the pairs cover
    only part of N (two parts that overlap), ``Phi_N[idx_N]`` is ill-conditioned and
    :func:`fmap_from_pairs` amplifies what the overlap does not determine (AGE 0.87 against 0.012
    on a FAUST_r partial-to-partial pair, docs/partial.md). Needs at least k_M pairs. Returns (k_N, k_M).
    """
    Ct, *_ = np.linalg.lstsq(Phi_M[np.asarray(idx_M)], Phi_N[np.asarray(idx_N)], rcond=None)
    return Ct.T


def icp_refine(C, Phi_M, Phi_N, n_iter=5):
    """Orthogonal ICP refinement of C (Ovsjanikov et al. 2012): alternate the point-wise map
    and the orthogonal C that best aligns ``Phi_M[p2p] C.T`` with ``Phi_N``."""
    kN, kM = C.shape
    for _ in range(n_iter):
        p2p = p2p_from_fmap(C, Phi_M, Phi_N)
        U, _, Vt = np.linalg.svd(Phi_M[p2p, :kM].T @ Phi_N[:, :kN], full_matrices=False)
        C = (U @ Vt).T
    return C


def zoomout(C0, Phi_M, Phi_N, mass_N, k=60, step=1):
    """ZoomOut (Melzi et al. 2019): grow C from (k0, k0) to (k, k), ``step`` atoms at a time.

    Each iteration converts C to a point-wise map and projects that map back with one more
    atom on each side (``C = Phi_N.T A_N Phi_M[p2p]``, as :func:`pcgau.matching.p2p.fmap_from_p2p`). Returns the
    final C (k, k) and its point-wise map (n_N,).
    """
    return zoomout_sizes(C0, Phi_M, Phi_N, mass_N, [k], step)[0]


def zoomout_sizes(C0, Phi_M, Phi_N, mass_N, ks, step=1):
    """:func:`zoomout` to each size of ``ks``: ``[(C, p2p) for k in ks]``, from as few runs as
    the sizes allow.

    An iteration does not depend on where the run stops, so a run to the largest k passes
    through every smaller size on its way (with ``step=1``: all of them), and the (C, p2p) taken
    there are those of a run to that size, the same arrays bit for bit (tests/test_library.py).
    A size the larger runs step over gets a run of its own.
    """
    out = {}
    for k in sorted({int(k) for k in ks}, reverse=True):
        if k not in out:
            out.update(_zoomout_run(C0, Phi_M, Phi_N, mass_N, k, step, ks))
    return [out[int(k)] for k in ks]


def _zoomout_run(C0, Phi_M, Phi_N, mass_N, k, step, keep):
    """One ZoomOut run to k: ``{size: (C, p2p)}`` at k and at each size of ``keep`` it passes."""
    kN, kM = C0.shape
    C, out = C0, {}
    if kN < k or kM < k:
        report("ZoomOut: %d to %d atoms", min(kN, kM), k)
    Phi_M = np.ascontiguousarray(Phi_M[:, :k])
    APhi_N = np.ascontiguousarray((mass_vector(mass_N)[:, None] * Phi_N[:, :k]).T)  # (k, n_N)
    while kN < k or kM < k:
        p2p = p2p_from_fmap(C, Phi_M, Phi_N)
        if kN == kM and kN in keep:
            out[kN] = C, p2p
        kN, kM = min(kN + step, k), min(kM + step, k)
        C = APhi_N[:kN] @ Phi_M[p2p, :kM]
        if kN % 10 == 0 and kN < k:
            report("ZoomOut: %d of %d atoms", kN, k)  # a message every 10 sizes
    out[k] = C, p2p_from_fmap(C, Phi_M, Phi_N)
    return out


def refine_fixed(p2p, Phi_M, Phi_N, mass_N, n_iter=10):
    """ZoomOut iterations at a fixed size: ``C = Phi_N.T A_N Phi_M[p2p]``, then the point-wise
    map of C, ``n_iter`` times, with all the atoms given (k_M = Phi_M.shape[1], k_N likewise).

    Used after ZoomOut's upsampling ran in another basis (``upsample=lb`` in
    :func:`pcgau.pipeline.match`): the map found along LB's nested eigenspaces is refined at the
    final size in the compared basis. Returns the final C (k_N, k_M) and its map (n_N,).
    """
    APhi_N = np.ascontiguousarray((mass_vector(mass_N)[:, None] * Phi_N).T)
    C = APhi_N @ Phi_M[np.asarray(p2p)]
    for _ in range(n_iter - 1):
        C = APhi_N @ Phi_M[p2p_from_fmap(C, Phi_M, Phi_N)]
    return C, p2p_from_fmap(C, Phi_M, Phi_N)


def refine_joint(p2p, bases, mass_N, n_iter=10):
    """Fixed-size iterations on several bases at once: each pair ``(Phi_M, Phi_N)`` of ``bases``
    gets its C from the map (``C = Phi_N.T A_N Phi_M[p2p]``), and the map is the nearest neighbour
    of the stacked transferred embeddings ``[Phi_M C.T, ...]`` among the stacked ``[Phi_N, ...]``.

    ZoomOut's last stage under ``polish`` (:func:`pcgau.matching.zoomout.run_zoomout_sizes`):
    PC-GAU's atoms beside LB's first eigenfunctions, whose errors differ, so that a point must
    be near in both (docs/benchmarks.md, "ZoomOut's polish"). Returns the final map (n_N,).
    """
    a = mass_vector(mass_N)
    bases = [(np.ascontiguousarray(BM), np.ascontiguousarray((a[:, None] * BN).T), BN) for BM, BN in bases]
    target = np.hstack([BN for _, _, BN in bases])
    p2p = np.asarray(p2p)
    for _ in range(n_iter):
        p2p = nearest_neighbors(np.hstack([BM @ (ABN @ BM[p2p]).T for BM, ABN, _ in bases]), target)
    return p2p


def _sandwich_sum(X, Y):
    """A function ``C -> sum_i X[i] @ C @ Y[i]`` for stacks of symmetric matrices X, Y.

    For maps up to 80 x 80 the sum is one precomputed (k_N k_M)^2 matrix (a single GEMM to
    build, one matrix-vector product per call); larger ones use batched products.
    """
    d, kN, kM = X.shape[0], X.shape[1], Y.shape[1]
    if kN * kM <= 6400:
        K = (X.reshape(d, -1).T @ Y.reshape(d, -1)).reshape(kN, kN, kM, kM)
        K = np.ascontiguousarray(K.transpose(0, 2, 1, 3)).reshape(kN * kM, kN * kM)
        return lambda C: (K @ C.ravel()).reshape(kN, kM)
    return lambda C: np.matmul(np.matmul(X, C), Y).sum(axis=0)


def no17(
    Phi_M,
    Phi_N,
    mass_M,
    mass_N,
    desc_M,
    desc_N,
    lap_M,
    lap_N,
    weights=(1e-1, 1.0, 1e-3),
    maxiter=500,
    icp=0,
    orientation=None,
):
    """NO17 (Nogneng & Ovsjanikov 2017): descriptor preservation with commutativity.

    Minimizes, from C = 0 with L-BFGS,

    ``a/2 |C F_M - F_N|^2 + b/2 sum_i |X^N_i C - C X^M_i|^2 + c/2 |L_N C - C L_M|^2``

    where ``F = Phi.T A desc`` are the descriptors' coefficients, ``X_i = Phi.T A diag(f_i)
    Phi`` their multiplication operators and ``L = Phi.T S Phi`` the Laplacian in the basis
    (diagonal only for LB). Weights a, b, c = 0.1, 1, 1e-3 as in the reference code.

    Parameters
    ----------
    Phi_M (n_M, k_M), Phi_N (n_N, k_N) : any A-orthonormal bases
    desc_M (n_M, d), desc_N (n_N, d) : corresponding descriptor functions
    lap_M (k_M, k_M), lap_N (k_N, k_N) : ``Phi.T @ S @ Phi``
    icp : passes of :func:`icp_refine` after the optimization (the reference code: 5)
    orientation : None, or ``(w, O_M, O_N)``: adds Ren et al. 2018's ``w'/2 sum_f |C O^M_f - O^N_f C|^2``
        (operators of :mod:`pcgau.matching.orientation`), ``w' = w b`` times its ``orientation_scale``

    Returns C (k_N, k_M).
    """
    kN, kM = Phi_N.shape[1], Phi_M.shape[1]
    energy = _no17_energy(Phi_M, Phi_N, mass_M, mass_N, desc_M, desc_N, lap_M, lap_N, weights, orientation)

    from scipy.optimize import minimize  # imported here: it costs ~0.5 s and only NO17 needs it

    res = minimize(
        energy,
        np.zeros(kN * kM),
        jac=True,
        method="L-BFGS-B",
        options={"maxiter": maxiter, "maxcor": 20, "ftol": 1e-14, "gtol": 1e-10},
    )
    C = res.x.reshape(kN, kM)
    return icp_refine(C, Phi_M, Phi_N, icp) if icp else C


def _no17_energy(Phi_M, Phi_N, mass_M, mass_N, desc_M, desc_N, lap_M, lap_N, weights, orientation=None):
    """NO17's energy as a function ``x -> (f, grad f)`` of the flattened C (see :func:`no17`)."""
    a, b, c = weights
    kN, kM = Phi_N.shape[1], Phi_M.shape[1]
    aM, aN = mass_vector(mass_M), mass_vector(mass_N)
    F_M, F_N = project(desc_M, Phi_M, aM), project(desc_N, Phi_N, aN)
    X_M, X_N = multiplication_operators(Phi_M, aM, desc_M), multiplication_operators(Phi_N, aN, desc_N)
    XX_N, XX_M = np.matmul(X_N, X_N).sum(axis=0), np.matmul(X_M, X_M).sum(axis=0)
    cross = _sandwich_sum(X_N, X_M)
    LL_N, LL_M = lap_N @ lap_N, lap_M @ lap_M
    w_o = 0.0
    if orientation is not None and orientation[0] > 0:
        w, O_M, O_N = orientation
        w_o = w * b * orientation_scale(X_M, X_N, O_M, O_N)
        G_o = commutation_gradient(O_M, O_N)  # its energy: 1/2 <C, G_o(C)>

    def energy(x):
        C = x.reshape(kN, kM)
        R = C @ F_M - F_N
        # gradient of 1/2 sum |X C - C Y|^2 for symmetric X, Y: X^2 C + C Y^2 - 2 X C Y
        G_b = XX_N @ C + C @ XX_M - 2.0 * cross(C)
        G_c = LL_N @ C + C @ LL_M - 2.0 * lap_N @ C @ lap_M
        f = 0.5 * a * np.sum(R * R) + 0.5 * b * np.sum(C * G_b) + 0.5 * c * np.sum(C * G_c)
        g = a * R @ F_M.T + b * G_b + c * G_c
        if w_o:
            g_o = G_o(C)
            f, g = f + 0.5 * w_o * np.sum(C * g_o), g + w_o * g_o
        return f, g.ravel()

    return energy
