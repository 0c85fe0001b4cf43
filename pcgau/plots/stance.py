"""How well a mesh stands with a given direction up: the evidence :mod:`.upright` weighs.

For a unit direction ``u`` (up), the mesh's vertices are expressed in a frame whose third axis is
``u`` (:func:`frame`) and four things are measured (:func:`stance`), each invariant to rotations
about ``u``, to translation and, the mesh at unit area, to scale:

- **the ground** (:func:`ground_support`): the ground contact is the surface in the lowest
  :data:`CONTACT` of the extent along ``u`` (parts of it holding less than :data:`MIN_CONTACT` of
  the area, a lone toe, left out). ``support``: the area of the contact's convex hull seen from
  above, over that of the whole mesh's (four paws far apart: large; a head, a nose, a hand: small).
  ``stability``: the distance of the centre of mass, seen from above, inside that hull (negative:
  outside; it would tip over), over the square root of the mesh's hull area, clipped to
  ``+-`` :data:`STABILITY_CLIP`.
- **the legs** (:func:`slab_parts`, :func:`legs_run`): slabs across ``u`` cut the legs of a
  standing figure into several parts side by side; ``legs_low`` and ``legs_high`` are the lengths
  (in units of ``sqrt(area)``) of such runs of slabs starting at the low end and at the high end.
- **the mass** (``mass``): the area fraction in the upper third of the extent minus that in the
  lower third (the body above thin legs: positive).

:func:`settle` tilts a direction onto the mesh's ground plane: the face of its convex hull it
would rest on, put down with that direction up.
"""

import numpy as np
import scipy.sparse as sp

from ..geometry.cloud import is_cloud, knn_graph

SLABS = 30  # slabs across the up direction (the legs)
SKIP = 0.13  # a legs' run may start this fraction of the slabs above the end (a lone foot lowest)
MIN_PART = 0.002  # a part of a slab counts when it holds this fraction of the vertices (and 3)
CONTACT = 0.03  # the ground contact: the lowest fraction of the extent along up
MIN_CONTACT = 0.001  # a part of the contact counts when it holds this fraction of the area
STABILITY_CLIP = 0.3  # |stability| is clipped to this: beyond, stable (or not) is all it says
SETTLE_STEPS = 100  # at most this many faces of the convex hull rolled over (:func:`settle`)


def edges(F, n, V=None):
    """The unique undirected edges (m, 2) of the faces; of a point cloud (no faces, ``V`` given),
    those of its neighbour graph (:func:`pcgau.geometry.cloud.knn_graph`)."""
    if is_cloud(F) and V is not None:
        G = sp.triu(knn_graph(V), 1).tocoo()
        return np.column_stack([G.row, G.col]).astype(np.int64)
    F = np.asarray(F, dtype=np.int64)
    e = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    key = np.unique(e[:, 0] * n + e[:, 1])
    return np.column_stack([key // n, key % n])


def vertex_areas(V, F):
    """The lumped (one third of each triangle) area of each vertex; 1 for each point of a cloud
    (no faces: the view's weights need no Laplacian)."""
    if is_cloud(F):
        return np.ones(len(V))
    a = 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1)
    return np.bincount(F.ravel(), np.repeat(a / 3.0, 3), len(V))


def frame(u):
    """A rotation (3, 3) whose third column is the unit vector ``u`` (``V @ frame(u)``: the
    coordinates with ``u`` as the third axis)."""
    u = np.asarray(u, dtype=np.float64)
    t = np.eye(3)[np.argmin(np.abs(u))]
    e1 = np.cross(u, t)
    e1 /= np.linalg.norm(e1)
    return np.column_stack([e1, np.cross(u, e1), u])


def _components(edge_list, mask):
    """The connected components of the vertices of ``mask`` (bool (n,)) joined by the edges
    between them: (their indices, the component label of each)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    idx = np.flatnonzero(mask)
    local = np.full(len(mask), -1)
    local[idx] = np.arange(len(idx))
    e = edge_list[mask[edge_list[:, 0]] & mask[edge_list[:, 1]]]
    graph = coo_matrix((np.ones(len(e)), (local[e[:, 0]], local[e[:, 1]])), shape=(len(idx), len(idx)))
    return idx, connected_components(graph, directed=False)[1]


def _hull_area(P):
    """The area of the convex hull of 2-D points (0 when they span no area)."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        return float(ConvexHull(P).volume) if len(P) > 2 else 0.0
    except QhullError:
        return 0.0


def _inside(P, c):
    """How far the 2-D point ``c`` lies inside the convex hull of ``P`` (negative: outside, by its
    distance to the nearest face's line), or None when the points span no area."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull = ConvexHull(P)
    except (QhullError, ValueError):
        return None
    return float(-(hull.equations[:, :2] @ c + hull.equations[:, 2]).max())


def ground_support(W, edge_list, a):
    """``(support, stability)`` of the mesh in up-frame coordinates ``W`` (n, 3), with its
    ``edge_list`` and unit-sum vertex areas ``a``: see the module's docstring."""
    h = W[:, 2]
    t = (h - h.min()) / max(np.ptp(h), 1e-300)
    idx, labels = _components(edge_list, t < CONTACT)
    keep = (np.bincount(labels, a[idx]) >= MIN_CONTACT)[labels]
    contact, whole = W[idx[keep], :2], _hull_area(W[:, :2])
    inside = _inside(contact, a @ W[:, :2]) if len(contact) > 2 else None
    if inside is None or whole <= 0:
        return 0.0, -STABILITY_CLIP
    stability = float(np.clip(inside / np.sqrt(whole), -STABILITY_CLIP, STABILITY_CLIP))
    return _hull_area(contact) / whole, stability


def slab_parts(W, edge_list, slabs=SLABS):
    """The number of separate parts in each of ``slabs`` slabs across the third coordinate of
    ``W`` (n, 3), from the lowest to the highest: (slabs,) int. A slab is as thick as its
    spacing, and at least 2.5 mean edge lengths (so that the ring a slab cuts from a limb stays
    one part); a part counts when it holds :data:`MIN_PART` of the vertices (and at least 3)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    n, h = len(W), W[:, 2]
    lo, spacing = h.min(), np.ptp(h) / slabs
    half = 0.5 * max(spacing, 2.5 * np.linalg.norm(W[edge_list[:, 0]] - W[edge_list[:, 1]], axis=1).mean())
    # one graph holding a copy of each slab's vertices and edges: its parts are the slabs' parts;
    # vertex v is in the slabs first[v] .. last[v], its copy in slab s is node offset[v] + s - first[v]
    first = np.clip(np.ceil((h - half - lo) / spacing - 0.5).astype(int), 0, slabs - 1)
    last = np.clip(np.floor((h + half - lo) / spacing - 0.5).astype(int), first, slabs - 1)
    count = last - first + 1
    offset = np.concatenate([[0], np.cumsum(count)[:-1]])
    slab_of = np.repeat(first, count) + np.arange(count.sum()) - np.repeat(offset, count)  # of each copy
    # an edge is in the slabs that hold both its ends
    a, b = edge_list[:, 0], edge_list[:, 1]
    lo_e, hi_e = np.maximum(first[a], first[b]), np.minimum(last[a], last[b])
    m = np.maximum(hi_e - lo_e + 1, 0)
    s = np.repeat(lo_e, m) + np.arange(m.sum()) - np.repeat(np.cumsum(m) - m, m)
    a, b = np.repeat(a, m), np.repeat(b, m)
    rows, cols = offset[a] + s - first[a], offset[b] + s - first[b]
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(len(slab_of), len(slab_of)))
    _, labels = connected_components(graph, directed=False)
    sizes = np.bincount(labels)
    part_slab = np.zeros(len(sizes), dtype=int)
    part_slab[labels] = slab_of
    min_size = max(3, int(np.ceil(MIN_PART * n)))
    return np.bincount(part_slab[sizes >= min_size], minlength=slabs)


def legs_run(parts, skip=SKIP):
    """The number of slabs of the run of slabs in several parts that starts within the first
    ``skip`` fraction of the slabs of ``parts`` (at least the first); one slab in one part
    inside the run (a crossing, the hips between legs and arms) does not end it."""
    parts = np.asarray(parts)
    starts = np.flatnonzero(parts[: max(1, int(round(skip * len(parts))))] >= 2)
    if starts.size == 0:
        return 0
    start, end, singles = starts[0], starts[0], 0
    for i in range(start, len(parts)):
        if parts[i] >= 2:
            end = i
        else:
            singles += 1
            if singles > 1:
                break
    return int(end - start + 1)


class Mesh:
    """A mesh prepared for :func:`stance`: vertices ``V`` (n, 3) scaled to unit area, its edges,
    unit-sum vertex areas ``a``, centre of mass ``centre`` (of the surface) and convex hull."""

    def __init__(self, V, F):
        from scipy.spatial import ConvexHull

        V, F = np.asarray(V, dtype=np.float64), np.asarray(F, dtype=np.int64)
        a = vertex_areas(V, F)
        self.V = V / np.sqrt(a.sum())
        self.a = a / a.sum()
        self.edges = edges(F, len(V), V)
        self.centre = self.a @ self.V
        self.hull = ConvexHull(self.V)


def stance(mesh, u):
    """The evidence (a dict, see the module's docstring) that the :class:`Mesh` stands with the
    unit vector ``u`` up."""
    W = mesh.V @ frame(u)
    h = W[:, 2]
    t = (h - h.min()) / max(np.ptp(h), 1e-300)
    parts = slab_parts(W, mesh.edges)
    step = np.ptp(h) / SLABS
    support, stability = ground_support(W, mesh.edges, mesh.a)
    return {
        "support": support,
        "stability": stability,
        "legs_low": legs_run(parts) * step,
        "legs_high": legs_run(parts[::-1]) * step,
        "mass": float(mesh.a[t > 2 / 3].sum() - mesh.a[t < 1 / 3].sum()),
    }


def settle(mesh, u):
    """The up direction (a unit vector) of the :class:`Mesh` put down on a floor with ``u`` up
    and left to tip over onto a face of its convex hull: from the hull face below the centre of
    mass, roll over to the face below it along that face's normal, until the centre of mass is
    above the face it rests on (or after :data:`SETTLE_STEPS` faces)."""
    normals, offsets = mesh.hull.equations[:, :3], mesh.hull.equations[:, 3]
    down = -np.asarray(u, dtype=np.float64)
    seen = set()
    for _ in range(SETTLE_STEPS):
        facing = normals @ down
        # the face where the ray from the centre along `down` leaves the hull
        with np.errstate(divide="ignore", invalid="ignore"):
            s = np.where(facing > 1e-12, -(normals @ mesh.centre + offsets) / facing, np.inf)
        face = int(np.argmin(s))
        if face in seen or np.allclose(normals[face], down):
            break
        seen.add(face)
        down = normals[face]
    return -normals[face]


def rests(mesh, tol_degrees=3.0):
    """The up directions (k, 3) in which the :class:`Mesh` rests on a face of its convex hull:
    the foot of the perpendicular from its centre of mass to the face's plane is inside the face
    (coplanar triangles of the hull make one face); one per direction within ``tol_degrees``."""
    normals, offsets = mesh.hull.equations[:, :3], mesh.hull.equations[:, 3]
    T = mesh.V[mesh.hull.simplices]  # (m, 3, 3)
    foot = mesh.centre - (normals @ mesh.centre + offsets)[:, None] * normals
    # the foot in each triangle's barycentric coordinates
    e1, e2, r = T[:, 1] - T[:, 0], T[:, 2] - T[:, 0], foot - T[:, 0]
    d11, d12, d22 = (e1 * e1).sum(1), (e1 * e2).sum(1), (e2 * e2).sum(1)
    r1, r2 = (r * e1).sum(1), (r * e2).sum(1)
    det = np.maximum(d11 * d22 - d12 * d12, 1e-300)
    b1, b2 = (d22 * r1 - d12 * r2) / det, (d11 * r2 - d12 * r1) / det
    stable = (b1 >= -1e-9) & (b2 >= -1e-9) & (b1 + b2 <= 1 + 1e-9)
    out = []
    for n in -normals[stable]:
        if not any(n @ m > np.cos(np.radians(tol_degrees)) for m in out):
            out.append(n)
    return np.array(out).reshape(-1, 3)
