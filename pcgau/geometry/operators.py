"""Normals and per-face gradients of a triangle mesh: what the orientation-preserving term of
functional maps (Ren et al. 2018, :mod:`pcgau.matching.orientation`) is made of.

A function ``f`` given at the vertices is linear on each triangle; its gradient there is
``sum_c f(v_c) grad b_c`` with ``grad b_c = n x e_c / (2 a)``, ``e_c`` the edge opposite corner c
(counter-clockwise about the normal ``n``) and ``a`` the triangle's area. Normals point outward:
when a closed mesh's faces wind clockwise (negative signed volume), every normal is flipped, so
two shapes agree on orientation whatever their files' winding convention.
"""

import numpy as np


def signed_volume(V, F):
    """The volume enclosed by the faces as wound, ``sum v0 . (v1 x v2) / 6``: positive when the
    counter-clockwise normals point outward (for a mesh with holes, of the surface closed by cones
    to the origin)."""
    V = np.asarray(V, dtype=np.float64)
    return float(np.einsum("ij,ij->", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])) / 6.0)


def outward_sign(V, F):
    """+1 if the faces' winding gives outward normals (signed volume >= 0), else -1."""
    return 1.0 if signed_volume(V, F) >= 0 else -1.0


def face_normals(V, F, outward=True):
    """Unit normal of each triangle, (m, 3) float64: ``(v1 - v0) x (v2 - v0)`` normalized, flipped
    by :func:`outward_sign` when ``outward``."""
    V = np.asarray(V, dtype=np.float64)
    N = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    N /= np.linalg.norm(N, axis=1, keepdims=True)
    return N * outward_sign(V, F) if outward else N


def vertex_normals(V, F, outward=True):
    """Unit normal at each vertex, (n, 3) float64: the area-weighted mean of its faces' normals."""
    V = np.asarray(V, dtype=np.float64)
    N = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])  # twice the area times the normal
    out = np.zeros_like(V)
    for c in range(3):
        np.add.at(out, F[:, c], N)
    out /= np.maximum(np.linalg.norm(out, axis=1, keepdims=True), np.finfo(float).tiny)
    return out * outward_sign(V, F) if outward else out


def barycentric_gradients(V, F, normals=None):
    """The gradient of each corner's hat function on each triangle, (m, 3 corners, 3) float64:
    ``grad b_c = n x e_c / (2 a)`` with ``e_c`` the edge opposite corner c, taken counter-clockwise
    about the (outward, :func:`face_normals`) normal ``n``; the three sum to zero."""
    V = np.asarray(V, dtype=np.float64)
    n = face_normals(V, F) if normals is None else normals
    P = V[F]  # (m, 3, 3)
    twice_area = np.einsum("ij,ij->i", np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0]), n)  # signed
    edges = np.stack([P[:, 2] - P[:, 1], P[:, 0] - P[:, 2], P[:, 1] - P[:, 0]], axis=1)  # opposite c
    return np.cross(n[:, None, :], edges) / twice_area[:, None, None]


def face_gradients(V, F, f, grads=None):
    """Per-face gradient of vertex functions ``f`` (n,) or (n, d): (m, 3) or (m, d, 3) float64,
    tangent to each triangle. ``grads``: :func:`barycentric_gradients`, when already computed."""
    G = barycentric_gradients(V, F) if grads is None else grads
    f = np.asarray(f, dtype=np.float64)
    vals = f[F]  # (m, 3) or (m, 3, d)
    if f.ndim == 1:
        return np.einsum("mc,mcx->mx", vals, G)
    return np.einsum("mcd,mcx->mdx", vals, G)
