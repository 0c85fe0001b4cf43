"""Functional bases: PC-GAU (PCA of scattered Gaussians) and LB (Laplace-Beltrami).

Both return atoms ``Phi`` (n, k) float64, orthonormal in the lumped mass ``A``
(``Phi.T @ A @ Phi = I``), ordered from low to high frequency, with a deterministic sign.
"""

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from .errors import InputError, check_positive_int
from .mesh import cotmatrix, mass_vector, massmatrix, validate_mesh
from .registry import DEFAULTS as _D


def sign_convention(Phi, mass):
    """Flip each column so that its third moment ``sum(a * phi**3)`` is positive.

    The third moment is intrinsic (isometry-invariant), so isometric shapes get matching
    signs. Where it vanishes (atoms odd under a symmetry of the shape), the entry of largest
    magnitude is made positive instead. Returns a new (n, k) array.
    """
    a = mass_vector(mass)
    cube = Phi * Phi * Phi  # not Phi**3: numpy calls pow() per entry for a power of 3 (10x slower)
    m3 = a @ cube
    scale = a @ np.abs(cube)
    weak = np.abs(m3) <= 1e-6 * scale
    ref = Phi[np.argmax(np.abs(Phi), axis=0), np.arange(Phi.shape[1])]
    s = np.where(weak, np.sign(ref), np.sign(m3))
    s[s == 0] = 1.0
    return Phi * s


def check_sigma(sigma, n, q):
    """Validate sigma: a positive scalar, or one positive value per vertex (n,) or per centre (q,)."""
    s = np.asarray(sigma, dtype=np.float64)
    if s.ndim > 1 or (s.ndim == 1 and len(s) not in (n, q)):
        raise InputError("sigma", f"must be a scalar or one value per vertex ({n}), got shape {s.shape}")
    if not np.isfinite(s).all() or (s <= 0).any():
        raise InputError(
            "sigma", f"must be positive and finite, got {sigma if s.ndim == 0 else 'an array with min %g' % s.min()}"
        )
    return s


def pc_gau_from_geodesics(D, mass, sigma=_D["sigma"], k=_D["k"], normalize=_D["normalize"], centers=None):
    """PC-GAU atoms from the geodesic distances to the q centres.

    Gaussians ``G[i, j] = exp(-D[i, j]**2 / sigma)``, optionally normalized in the mesh
    inner product, then uncentered PCA of ``G.T`` with the vertices (variables) weighted by
    their area: the atoms are ``A^{-1/2} U`` where ``A^{1/2} G = U S W.T``.

    Parameters
    ----------
    D : (n, q) geodesic distances (``D[i, j]`` from centre j to vertex i)
    mass : lumped mass, (n, n) sparse diagonal or (n,) vector
    sigma : float, or (n,) one value per vertex (the centre's value is used), or (q,)
    k : number of atoms, 1 <= k <= q
    normalize : divide each Gaussian by its norm ``sqrt(g.T A g)`` first (the paper: yes)
    centers : (q,) vertex ids of the centres; needed when sigma is per vertex

    Returns
    -------
    Phi : (n, k) float64, ``Phi.T @ A @ Phi = I``, by decreasing explained energy.
    """
    D = np.asarray(D)
    n, q = D.shape
    k = check_positive_int("k", k, q, "q, the number of Gaussians")
    s = check_sigma(sigma, n, q)
    if s.ndim == 1 and len(s) == n and n != q:
        if centers is None:
            raise InputError("sigma", "a per-vertex sigma needs the centres' vertex ids")
        s = s[np.asarray(centers)]
    a = mass_vector(mass)
    return principal_atoms(weighted_gaussians(D, a, s, normalize), a, k)


def weighted_gaussians(D, mass, sigma, normalize=True):
    """``A^{1/2} G`` (n, q) float64: the Gaussians ``G[i, j] = exp(-D[i, j]**2 / sigma)`` of the
    geodesic distances ``D`` (n, q), each divided by its norm ``sqrt(g.T A g)`` when
    ``normalize``, then weighted by the square root of the vertex areas, so that the plain
    inner product of two columns is their mesh inner product. ``sigma``: a scalar or (q,).
    Built in place: one (n, q) float64 array is the peak memory."""
    if not np.isfinite(D).all():
        raise InputError("geodesics", "infinite distances: the mesh is disconnected")
    a = mass_vector(mass)
    X = np.asarray(D).astype(np.float64)
    X **= 2
    X /= -np.asarray(sigma, dtype=np.float64)
    np.exp(X, out=X)
    if normalize:
        X /= np.sqrt(np.einsum("i,ij,ij->j", a, X, X))  # no (n, q) temporary
    X *= np.sqrt(a)[:, None]
    return X


def principal_atoms(X, mass, k):
    """The ``k`` leading principal directions of the columns of ``X = A^{1/2} G`` (uncentered,
    by decreasing explained energy), as atoms ``A^{-1/2} U`` orthonormal in ``A``, with the
    sign convention. ``X`` is consumed (overwritten)."""
    a = mass_vector(mass)
    q = X.shape[1]
    # Gram route: X^T X = W S^2 W^T, atoms A^{-1/2} X W S^-1: one GEMM and a q x q eigh
    evals, W = la.eigh(X.T @ X, subset_by_index=[q - k, q - 1])
    evals, W = evals[::-1], W[:, ::-1]
    if evals[-1] > 1e-9 * evals[0]:
        Phi = X @ (W / np.sqrt(evals))
    else:  # near the numerical rank the Gram matrix loses accuracy: use the SVD
        Phi = la.svd(X, full_matrices=False)[0][:, :k]
    del X
    Phi /= np.sqrt(a)[:, None]
    Phi = reorthonormalize(Phi, a)
    return sign_convention(Phi, a)


def reorthonormalize(Phi, mass):
    """One Cholesky-QR pass in the ``A`` inner product (keeps order and span)."""
    a = mass_vector(mass)
    M = Phi.T @ (a[:, None] * Phi)
    L = la.cholesky(M, lower=True)
    return la.solve_triangular(L, Phi.T, lower=True).T


def pc_gau_basis(
    V,
    F,
    mass=None,
    q=_D["q"],
    sigma=_D["sigma"],
    k=_D["k"],
    normalize=_D["normalize"],
    sampling=_D["sampling"],
    seed=0,
    workers=None,
    return_centers=False,
):
    """The PC-GAU basis of a mesh (the paper's defaults: q=1000, sigma=0.05, normalized, k=60).

    ``sigma`` is in squared length units: 0.05 is meant for a mesh of unit total area
    (``load_mesh(..., normalize=True)``).

    Parameters
    ----------
    V : (n, 3) float64, F : (m, 3) int64
    mass : lumped mass (default: :func:`pcgau.massmatrix`)
    q : number of Gaussians (centres), 1 <= q <= n
    sigma : amplitude, scalar or (n,) per vertex
    k : number of atoms, 1 <= k <= q
    normalize : normalize each Gaussian in the mesh inner product
    sampling : ``euclidean`` (farthest point, the paper), ``geodesic`` or ``random``
    seed : used by ``random`` sampling
    workers : processes for the q Dijkstra runs

    Returns
    -------
    Phi : (n, k) float64; with ``return_centers`` also centres (q,) int64.
    """
    validate_mesh(V, F)
    V, F = np.asarray(V, dtype=np.float64), np.asarray(F, dtype=np.int64)
    n = V.shape[0]
    q = check_positive_int("q", q, n, "the number of vertices")
    check_positive_int("k", k, q, "q, the number of Gaussians")
    check_sigma(sigma, n, q)
    mass = massmatrix(V, F) if mass is None else mass
    D, centers = centre_geodesics(V, F, q, sampling, seed, workers)
    Phi = pc_gau_from_geodesics(D, mass, sigma, k, normalize, centers)
    return (Phi, centers) if return_centers else Phi


def centre_geodesics(V, F, q, sampling=_D["sampling"], seed=0, workers=None):
    """``(D, centers)``: q centres sampled on the mesh (``sampling``, see
    :func:`pcgau.sampling.sample_vertices`) and the (n, q) float32 geodesic distances from them,
    the input of PC-GAU and of the bases built on it."""
    from .geodesics import geodesics_from
    from .sampling import sample_vertices

    q = check_positive_int("q", q, len(V), "the number of vertices")
    centers = sample_vertices(V, F, q, sampling, seed)
    return geodesics_from(V, F, centers, dtype=np.float32, workers=workers), centers


def lb_basis(V, F, k=_D["k"], mass=None, stiffness=None):
    """Laplace-Beltrami eigenpairs: the k smallest of ``S phi = lambda A phi``.

    Shift-invert Lanczos (``eigsh``) near 0, or a dense solver for meshes of at most 1500
    vertices.

    Returns
    -------
    evals : (k,) float64 ascending, Phi : (n, k) float64 with ``Phi.T @ A @ Phi = I``.
    """
    validate_mesh(V, F)
    V, F = np.asarray(V, dtype=np.float64), np.asarray(F, dtype=np.int64)
    n = V.shape[0]
    k = check_positive_int("k", k, n - 1, "the number of vertices minus one")
    A = massmatrix(V, F) if mass is None else sp.csr_matrix(mass)
    S = cotmatrix(V, F) if stiffness is None else sp.csr_matrix(stiffness)
    if n <= 1500:  # small meshes: the dense solver is faster and exact (and k may be near n)
        evals, Phi = la.eigh(S.toarray(), A.toarray(), subset_by_index=[0, k - 1])
    else:
        v0 = np.random.default_rng(0).standard_normal(n)  # deterministic Lanczos start
        evals, Phi = sla.eigsh(S, k=k, M=A, sigma=-0.01, which="LM", v0=v0)
    order = np.argsort(evals)
    evals, Phi = evals[order], Phi[:, order]
    a = mass_vector(A)
    Phi = Phi / np.sqrt(a @ Phi**2)
    return evals, sign_convention(Phi, a)
