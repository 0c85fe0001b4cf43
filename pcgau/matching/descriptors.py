"""Spectral descriptors used by NO17: wave kernel signature and landmark heat-kernel maps.

Both are computed from LB eigenpairs (any count, 200 in the reference code), combined as the
reference code does by :func:`no17_descriptors`, and can then be projected onto any
orthonormal basis with :func:`project` or turned into the multiplication operators of a
basis (:func:`multiplication_operators`) that NO17's commutativity term uses.
"""

import numpy as np

from ..errors import InputError
from ..geometry.laplacian import mass_vector


def _nonconstant(evals, evecs):
    keep = np.abs(evals) > 1e-8 * max(1.0, np.abs(evals).max())
    return np.abs(evals[keep]), evecs[:, keep]


def wks(evals, evecs, n_energies=200, variance=7.0):
    """Wave kernel signature (Aubry et al. 2011).

    ``WKS(x, e) = sum_i phi_i(x)^2 exp(-(e - log l_i)^2 / 2s^2) / sum_i exp(-(e - log l_i)^2 / 2s^2)``
    with ``n_energies`` log-energies ``e`` evenly spaced in ``[log l_2 + 2s, log l_max - 2s]``
    and ``s = variance * (log l_max - log l_2) / n_energies``. The constant eigenpair is dropped.

    Returns (n, n_energies) float64.
    """
    lam, phi = _nonconstant(np.asarray(evals), np.asarray(evecs))
    loglam = np.log(lam)
    emin, emax = loglam.min(), loglam.max()
    s = variance * (emax - emin) / n_energies
    e = np.linspace(emin + 2 * s, emax - 2 * s, n_energies)
    coef = np.exp(-((e[:, None] - loglam[None, :]) ** 2) / (2 * s**2))  # (E, K)
    return (phi**2 @ coef.T) / coef.sum(axis=1)


def heat_kernel_maps(evals, evecs, landmarks, n_times=200):
    """Heat kernel from each landmark, ``h_t(x, l) = sum_i exp(-t l_i) phi_i(x) phi_i(l)``.

    Times are log-spaced in ``[4 ln 10 / l_max, 4 ln 10 / l_2]`` (Sun et al. 2009).
    Returns (n, len(landmarks) * n_times) float64, landmark-major (all times of landmark 0
    first).
    """
    evals = np.asarray(evals)
    evecs = np.asarray(evecs)
    landmarks = np.asarray(landmarks, dtype=np.int64)
    if landmarks.size and (landmarks.min() < 0 or landmarks.max() >= evecs.shape[0]):
        raise InputError("landmarks", f"vertex ids must be in 0..{evecs.shape[0] - 1}")
    lam = np.abs(evals)
    pos = lam[lam > 1e-8 * max(1.0, lam.max())]
    t = np.geomspace(4 * np.log(10) / pos.max(), 4 * np.log(10) / pos.min(), n_times)
    decay = np.exp(-np.outer(lam, t))  # (K, T)
    coef = evecs[landmarks].T[:, :, None] * decay[:, None, :]  # (K, p, T)
    return evecs @ coef.reshape(len(lam), -1)  # one GEMM, (n, p * T), landmark-major


def project(desc, Phi, mass):
    """Coefficients of functions in an A-orthonormal basis: ``Phi.T @ A @ desc``, (k, d)."""
    return Phi.T @ (mass_vector(mass)[:, None] * desc)


def no17_descriptors(lb_M, lb_N, mass_M, landmarks_M, landmarks_N, n_wks=200, n_hk=200, subsample=10):
    """The reference code's NO17 descriptors: WKS (200 energies) and heat-kernel maps (200
    times) of each landmark, from LB eigenpairs, every ``subsample``-th column kept, all
    divided by the source descriptors' norms.

    Parameters
    ----------
    lb_M, lb_N : (evals (K,), evecs (n, K)) LB eigenpairs of each shape (K = 200 in the paper)
    landmarks_M, landmarks_N : (p,) corresponding vertex ids (p may be 0)

    Returns desc_M (n_M, d), desc_N (n_N, d).
    """
    out = []
    for (evals, evecs), lm in ((lb_M, landmarks_M), (lb_N, landmarks_N)):
        parts = [wks(evals, evecs, n_wks)]
        if len(lm):
            parts.append(heat_kernel_maps(evals, evecs, lm, n_hk))
        out.append(np.hstack(parts)[:, ::subsample])
    desc_M, desc_N = out
    norms = np.sqrt(mass_vector(mass_M) @ desc_M**2)
    return desc_M / norms, desc_N / norms


def multiplication_operators(Phi, mass, funcs, block_bytes=32 << 20):
    """The operators ``Phi.T A diag(f) Phi`` of each function f, as one stack (d, k, k).

    All d operators come from one product per block of vertices, ``(A f)[block].T`` times the
    row-wise outer products ``Phi[v] Phi[v].T`` of the block (about 32 MB at a time).
    """
    a = mass_vector(mass)
    n, k = Phi.shape
    W = a[:, None] * funcs  # (n, d)
    out = np.zeros((funcs.shape[1], k * k))
    rows = max(1, block_bytes // (8 * k * k))
    for s in range(0, n, rows):
        P = Phi[s : s + rows]
        out += W[s : s + rows].T @ (P[:, :, None] * P[:, None, :]).reshape(len(P), k * k)
    return out.reshape(-1, k, k)
