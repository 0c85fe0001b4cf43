"""The mesh's operators and spectrum: lumped mass, cotangent stiffness, Laplace-Beltrami eigenpairs.

Every basis is orthonormal in the lumped mass ``A`` (``Phi.T @ A @ Phi = I``); LB's
eigenfunctions are the k smallest of ``S phi = lambda A phi``, and every basis takes the same
deterministic sign (:func:`sign_convention`).
"""

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from ..defaults import DEFAULTS as _D
from ..errors import check_positive_int
from .cloud import cloud_operators, is_cloud
from .mesh import face_areas, validate_mesh


def massmatrix(V, F):
    """Lumped mass: diagonal ``A`` with one third of the adjacent triangles' area per vertex.

    A point cloud's (no faces): robust-laplacian's (:func:`pcgau.geometry.cloud.cloud_operators`).
    Returns a (n, n) scipy.sparse.csr_matrix (diagonal).
    """
    if is_cloud(F):
        return cloud_operators(V)[0]
    a = np.zeros(V.shape[0])
    np.add.at(a, F.ravel(), np.repeat(face_areas(V, F) / 3.0, 3))
    return sp.diags(a).tocsr()


def mass_vector(mass):
    """The diagonal of a lumped mass given as a sparse/dense matrix or a vector; (n,) float64."""
    if sp.issparse(mass):
        return np.asarray(mass.diagonal(), dtype=np.float64)
    mass = np.asarray(mass, dtype=np.float64)
    return np.diag(mass).copy() if mass.ndim == 2 else mass


def cotmatrix(V, F):
    """Cotangent stiffness ``S`` (positive semi-definite): ``S_ij = -(cot a_ij + cot b_ij) / 2``.

    Rows sum to zero; ``f.T @ S @ f`` is the Dirichlet energy of ``f``. (n, n) csr_matrix. A
    point cloud's (no faces): robust-laplacian's (:func:`pcgau.geometry.cloud.cloud_operators`).
    """
    if is_cloud(F):
        return cloud_operators(V)[1]
    n = V.shape[0]
    rows, cols, vals = [], [], []
    for i, j, o in ((1, 2, 0), (2, 0, 1), (0, 1, 2)):
        u = V[F[:, i]] - V[F[:, o]]
        w = V[F[:, j]] - V[F[:, o]]
        cot = np.einsum("ij,ij->i", u, w) / np.linalg.norm(np.cross(u, w), axis=1)
        rows += [F[:, i], F[:, j]]
        cols += [F[:, j], F[:, i]]
        vals += [-0.5 * cot, -0.5 * cot]
    W = sp.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)).tocsr()
    return (W - sp.diags(np.asarray(W.sum(axis=1)).ravel())).tocsr()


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


def reorthonormalize(Phi, mass):
    """One Cholesky-QR pass in the ``A`` inner product (keeps order and span)."""
    a = mass_vector(mass)
    M = Phi.T @ (a[:, None] * Phi)
    L = la.cholesky(M, lower=True)
    return la.solve_triangular(L, Phi.T, lower=True).T


LB_SOLVE = _D["n_lb"]
"""Fewer LB eigenpairs than this are the first k of one solve for this many (:func:`lb_solve_size`)."""


def lb_solve_size(k, n):
    """How many eigenpairs :func:`lb_basis` solves for to give k of a mesh of n vertices: at least
    :data:`LB_SOLVE` (NO17's descriptors' count), so that the LB atoms, the descriptors and
    ZoomOut's LB path of one shape are columns of one solve, whatever k each asks for and in
    whichever order (the library, the CLI and the workflow give the same numbers); the solvers'
    last bits depend on the count solved for, and NO17 can turn such bits into another map."""
    return min(n - 1, max(k, LB_SOLVE))


def lb_basis(V, F, k=_D["k"], mass=None, stiffness=None):
    """Laplace-Beltrami eigenpairs: the k smallest of ``S phi = lambda A phi``, the first k of the
    :func:`lb_solve_size` smallest.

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
    m = lb_solve_size(k, n)
    A = massmatrix(V, F) if mass is None else sp.csr_matrix(mass)
    S = cotmatrix(V, F) if stiffness is None else sp.csr_matrix(stiffness)
    if n <= 1500:  # small meshes: the dense solver is faster and exact (and k may be near n)
        evals, Phi = la.eigh(S.toarray(), A.toarray(), subset_by_index=[0, m - 1])
    else:
        v0 = np.random.default_rng(0).standard_normal(n)  # deterministic Lanczos start
        evals, Phi = sla.eigsh(S, k=m, M=A, sigma=-0.01, which="LM", v0=v0)
    order = np.argsort(evals)[:k]
    evals, Phi = evals[order], Phi[:, order]
    a = mass_vector(A)
    Phi = Phi / np.sqrt(a @ Phi**2)
    return evals, sign_convention(Phi, a)
