"""The orientation-preserving term of functional maps (Ren et al. 2018, "Continuous and
orientation-preserving correspondences via functional maps"), for any A-orthonormal basis.

For a descriptor ``f`` the operator ``O_f(g) = <n x grad f, grad g>`` is linear in ``g``; it is
the normal component of ``grad f x grad g``, so a map that preserves orientation carries it over
(``C O^M_f = O^N_f C``) and a mirror map reverses its sign. In a basis ``Phi`` (orthonormal in
the lumped mass ``A``) its matrix is ``Phi.T A O_f Phi``, with ``O_f`` evaluated at the vertices
as the area-weighted mean over the adjacent triangles, where ``grad f`` and ``grad g`` are
constant:

    (Phi.T A O_f Phi)[i, j] = sum_t a_t / 3 * (sum_{v in t} Phi[v, i]) * <n_t x grad_t f, grad_t Phi_j>

(the vertex operator of pyFM's ``get_orientation_op``, projected with the mass). The term added
to NO17's energy is ``w/2 sum_f |C O^M_f - O^N_f C|^2``; :func:`orientation_scale` makes the
weight relative to NO17's descriptor-commutativity term, so that one value serves every basis.
"""

import numpy as np

from ..errors import InputError
from ..geometry.cloud import is_cloud
from ..geometry.mesh import face_areas
from ..geometry.operators import barycentric_gradients, face_gradients, face_normals


def orientation_operators(V, F, Phi, funcs):
    """``Phi.T A O_f Phi`` of each column f of ``funcs``: one stack (d, k, k) float64.

    Parameters
    ----------
    V (n, 3), F (m, 3) : the mesh (unit area in the pipeline)
    Phi (n, k) : a basis orthonormal in the lumped mass
    funcs (n, d) : the functions f (NO17's descriptors)
    """
    if is_cloud(F):
        raise InputError(
            "orient", "NO17's orientation term needs triangles: for a point cloud give landmarks or set orient 0"
        )
    V, F = np.asarray(V, dtype=np.float64), np.asarray(F)
    n = face_normals(V, F)
    G = barycentric_gradients(V, F, n)  # (m, 3, 3)
    weight = face_areas(V, F) / 3.0
    corners = [np.ascontiguousarray(Phi[F[:, c]]) for c in range(3)]  # (m, k) each
    left = (weight[:, None] * (corners[0] + corners[1] + corners[2])).T  # (k, m)
    rotated = np.cross(n[:, None, :], face_gradients(V, F, np.atleast_2d(funcs.T).T, G))  # (m, d, 3)
    s = np.einsum("mdx,mcx->dmc", rotated, G)  # <n x grad f, grad b_c> (d, m, 3)
    out = np.empty((s.shape[0], Phi.shape[1], Phi.shape[1]))
    for i, sd in enumerate(s):
        out[i] = left @ (sd[:, 0:1] * corners[0] + sd[:, 1:2] * corners[1] + sd[:, 2:3] * corners[2])
    return out


def commutation_energy(C, O_M, O_N):
    """``1/2 sum_f |C O^M_f - O^N_f C|^2`` and its gradient in C (k_N, k_M).

    ``O_M`` (d, k_M, k_M), ``O_N`` (d, k_N, k_N): the same descriptors' operators on the source
    and the target. The gradient is ``sum_f R_f O^M_f.T - O^N_f.T R_f`` with ``R_f`` the residual
    (the operators are not symmetric: :func:`orientation_operators` are nearly skew).
    """
    R = np.matmul(C, O_M) - np.matmul(O_N, C)  # (d, k_N, k_M)
    grad = np.matmul(R, O_M.transpose(0, 2, 1)).sum(axis=0) - np.matmul(O_N.transpose(0, 2, 1), R).sum(axis=0)
    return 0.5 * float(np.sum(R * R)), grad


def commutation_gradient(O_M, O_N):
    """The gradient of :func:`commutation_energy` as a linear map ``C -> H C`` (the energy is
    ``1/2 <C, H C>``): ``C S_M + S_N C - sum_f (O^N_f C O^M_f.T + O^N_f.T C O^M_f)`` with
    ``S_M = sum O^M O^M.T``, ``S_N = sum O^N.T O^N``. For maps up to 80 x 80 the sandwich sum is
    one precomputed (k_N k_M)^2 matrix, so an evaluation is a matrix-vector product."""
    d, kN, kM = O_N.shape[0], O_N.shape[1], O_M.shape[1]
    S_M = np.matmul(O_M, O_M.transpose(0, 2, 1)).sum(axis=0)
    S_N = np.matmul(O_N.transpose(0, 2, 1), O_N).sum(axis=0)
    left = np.concatenate([O_N, O_N.transpose(0, 2, 1)])  # X in X C Y
    right = np.concatenate([O_M.transpose(0, 2, 1), O_M])  # Y
    if kN * kM > 6400:
        return lambda C: C @ S_M + S_N @ C - np.matmul(np.matmul(left, C), right).sum(axis=0)
    # (X C Y)[i, j] = sum_pq X[i, p] C[p, q] Y[q, j]: K[(i, j), (p, q)] = sum_f X_f[i, p] Y_f[q, j]
    K = (left.reshape(2 * d, -1).T @ right.reshape(2 * d, -1)).reshape(kN, kN, kM, kM)
    K = np.ascontiguousarray(K.transpose(0, 3, 1, 2)).reshape(kN * kM, kN * kM)
    return lambda C: C @ S_M + S_N @ C - (K @ C.ravel()).reshape(kN, kM)


def random_rotation_energy(X, Y):
    """The mean of ``sum_f |C X_f - Y_f C|^2`` over Haar-random orthogonal C (k, k):
    ``sum_f |X_f|^2 + |Y_f|^2 - 2 tr(X_f) tr(Y_f) / k`` (for square stacks of one size k)."""
    k = X.shape[1]
    tr_X, tr_Y = np.trace(X, axis1=1, axis2=2), np.trace(Y, axis1=1, axis2=2)
    return float(np.sum(X * X) + np.sum(Y * Y) - 2.0 * np.dot(tr_X, tr_Y) / k)


def orientation_scale(X_M, X_N, O_M, O_N):
    """The factor that gives the orientation term, at weight 1, the mean energy of NO17's
    descriptor-commutativity term (multiplication operators ``X``) over random rotations C:
    ``E[sum |C X^M - X^N C|^2] / E[sum |C O^M - O^N C|^2]`` (sizes truncated to the smaller k)."""
    k = min(X_M.shape[1], X_N.shape[1])
    num = random_rotation_energy(X_M[:, :k, :k], X_N[:, :k, :k])
    den = random_rotation_energy(O_M[:, :k, :k], O_N[:, :k, :k])
    return num / den if den > 0 else 0.0
