"""Surface meshing of the synthetic body: marching tetrahedra on a grid (:func:`implicit_mesh`),
then pymeshlab's isotropic remeshing to a vertex count (:func:`remesh_to_count`); midpoint
subdivision (:func:`subdivide`), which keeps shared connectivity shared.
"""

import numpy as np

from ..geometry.mesh import face_areas, largest_component
from .body import BLEND, body_box, body_field

SURFACE_TOLERANCE = 0.3  # remeshing may move the surface by this many edge lengths
MIN_ANGLE = 18.0  # degrees: the remesher's extra passes aim at no smaller angle


# Kuhn decomposition of the unit cube into 6 tetrahedra around the diagonal 000-111: it is
# a triangulation of the whole grid (faces of neighbouring cubes match).
_CUBE = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)])
_TETS = []
for _perm in ((0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0)):
    _c = np.zeros(3, int)
    _tet = [_c.copy()]
    for _ax in _perm:
        _c[_ax] = 1
        _tet.append(_c.copy())
    _TETS.append([int(4 * t[0] + 2 * t[1] + t[2]) for t in _tet])
_TETS = np.array(_TETS)


# The triangles of a crossed tetrahedron, by its number of inside corners (inside corners first):
# the crossed edges of each triangle, as pairs of corners of the tetrahedron.
_CASES = (
    (1, [(0, 1), (0, 2), (0, 3)]),
    (3, [(0, 3), (1, 3), (2, 3)]),
    (2, [(0, 2), (0, 3), (1, 3)]),  # the quad of a 2-2 tet, split in two
    (2, [(0, 2), (1, 3), (1, 2)]),
)


def _grid_points(g, shape, origin, h):
    """Positions of the grid points of flat ids ``g`` (p,) in a grid of ``shape``, (p, 3) float64."""
    return origin + h * np.column_stack(np.unravel_index(g, shape)).astype(np.float64)


def _crossed_tets(values):
    """The tetrahedra of the grid that the zero level set crosses.

    Parameters
    ----------
    values : (nx, ny, nz) float64, negative inside

    Returns
    -------
    tets : (t, 4) int64, flat grid ids of the corners, the inside corners first
    n_in : (t,) int64, the number of inside corners of each (1, 2 or 3)
    """
    shape = values.shape
    inside = values.ravel() < 0
    ins3 = values < 0
    count = sum(
        ins3[i : shape[0] - 1 + i, j : shape[1] - 1 + j, k : shape[2] - 1 + k].astype(np.int8) for i, j, k in _CUBE
    )  # inside corners per cube
    strides = np.array([shape[1] * shape[2], shape[2], 1])
    base = np.argwhere((count > 0) & (count < 8)) @ strides  # crossed cubes' first corner
    cubes = base[:, None] + (_CUBE @ strides)[None, :]  # (cubes, 8) grid ids
    tets = cubes[:, _TETS].reshape(-1, 4)  # (tets, 4) grid ids
    n_in = inside[tets].sum(axis=1)
    keep = (n_in > 0) & (n_in < 4)
    tets, n_in = tets[keep], n_in[keep]
    # inside corners first, so that the crossed edges depend on the count only
    tets = np.take_along_axis(tets, np.argsort(~inside[tets], axis=1, kind="stable"), axis=1)
    return tets, n_in


def _crossed_edges(tets, n_in, shape, origin, h):
    """The triangles of the crossed tetrahedra (:func:`_crossed_tets`), as crossed edges.

    Returns
    -------
    edges : (m, 3, 2) int64, per triangle its three crossed edges (flat grid ids, sorted)
    direction : (m, 3) float64, outwards: from the inside corners' centroid to the outside ones'
    """
    edges, direction = [], []
    for c, pattern in _CASES:
        T = tets[n_in == c]
        edges.append(np.stack([np.sort(T[:, list(e)], axis=1) for e in pattern], axis=1))
        p_in = _grid_points(T[:, :c].ravel(), shape, origin, h).reshape(len(T), c, 3).mean(axis=1)
        p_out = _grid_points(T[:, c:].ravel(), shape, origin, h).reshape(len(T), 4 - c, 3).mean(axis=1)
        direction.append(p_out - p_in)
    return np.concatenate(edges), np.concatenate(direction)


def _edge_vertices(edges, flat, shape, origin, h):
    """One vertex per crossed edge, where the field interpolated along it vanishes.

    Parameters
    ----------
    edges : (m, 3, 2) int64, the triangles' crossed edges (:func:`_crossed_edges`)
    flat : (nx * ny * nz,) float64, the field at the grid points

    Returns
    -------
    V : (n, 3) float64, F : (m, 3) int64 (not oriented yet: :func:`_orient_outwards`)
    """
    uniq, F = np.unique(edges[..., 0] * flat.size + edges[..., 1], return_inverse=True)
    F = F.reshape(-1, 3).astype(np.int64)
    a, b = uniq // flat.size, uniq % flat.size
    t = flat[a] / (flat[a] - flat[b])
    pa, pb = _grid_points(a, shape, origin, h), _grid_points(b, shape, origin, h)
    V = pa + t[:, None] * (pb - pa)
    return V, F


def _orient_outwards(V, F, direction):
    """``F`` (m, 3) with the triangles whose normal points against ``direction`` (m, 3) flipped
    (in place)."""
    normal = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    flip = np.einsum("ij,ij->i", normal, direction) < 0
    F[flip] = F[flip][:, ::-1]
    return F


def marching_tetrahedra(values, origin, h):
    """Triangulate the zero level set of a sampled field by marching tetrahedra.

    Parameters
    ----------
    values : (nx, ny, nz) float64, negative inside; it must not vanish at grid points
    origin : (3,) position of ``values[0, 0, 0]``
    h : grid spacing

    Returns
    -------
    V : (n, 3) float64, F : (m, 3) int64: a closed manifold oriented outwards (triangles
    may be tiny or thin: remesh before use).
    """
    tets, n_in = _crossed_tets(values)
    edges, direction = _crossed_edges(tets, n_in, values.shape, origin, h)
    V, F = _edge_vertices(edges, values.ravel(), values.shape, origin, h)
    return V, _orient_outwards(V, F, direction)


def min_angles(V, F):
    """Smallest interior angle of each triangle, in degrees, (m,) float64."""
    angles = []
    for i in range(3):
        u = V[F[:, (i + 1) % 3]] - V[F[:, i]]
        w = V[F[:, (i + 2) % 3]] - V[F[:, i]]
        cos = np.einsum("ij,ij->i", u, w) / (np.linalg.norm(u, axis=1) * np.linalg.norm(w, axis=1))
        angles.append(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))
    return np.min(angles, axis=0)


def _isotropic_pass(V, F, edge_length, iterations):
    """One call of pymeshlab's isotropic explicit remeshing; (V, F) of its largest component."""
    import pymeshlab

    value = getattr(pymeshlab, "AbsoluteValue", None) or pymeshlab.PureValue
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(np.asarray(V, np.float64), np.asarray(F, np.int32)))
    ms.meshing_isotropic_explicit_remeshing(
        iterations=int(iterations),
        targetlen=value(float(edge_length)),
        featuredeg=180.0,
        checksurfdist=True,
        maxsurfdist=value(SURFACE_TOLERANCE * float(edge_length)),
    )
    ms.meshing_remove_unreferenced_vertices()
    m = ms.current_mesh()
    V2 = np.ascontiguousarray(m.vertex_matrix(), dtype=np.float64)
    F2 = np.ascontiguousarray(m.face_matrix(), dtype=np.int64)
    V2, F2, _ = largest_component(V2, F2)
    return V2, F2


def remesh(V, F, edge_length, iterations=12, min_angle=MIN_ANGLE, max_passes=6):
    """Isotropic explicit remeshing (pymeshlab) to a target edge length.

    The new vertices are reprojected on the input surface; no feature edges are kept (the
    body is smooth); an operation that would move the surface by more than
    ``SURFACE_TOLERANCE`` edge lengths is refused (without that check, collapses eat the
    thin tips of the limbs away, by several edge lengths over 12 iterations). The remesher
    now and then leaves a needle (an edge it failed to collapse): short extra passes of 3
    iterations run until every angle is at least ``min_angle`` degrees (at most
    ``max_passes``).

    Returns
    -------
    V : (n', 3) float64, F : (m', 3) int64, the largest component, every vertex used.
    """
    V2, F2 = _isotropic_pass(V, F, edge_length, iterations)
    for _ in range(max_passes):
        if min_angles(V2, F2).min() >= min_angle:
            break
        V2, F2 = _isotropic_pass(V2, F2, edge_length, 3)
    return V2, F2


def edge_length_for(V, F, n_vertices):
    """Target edge length giving about ``n_vertices`` after isotropic remeshing of (V, F)."""
    return float(np.sqrt(face_areas(V, F).sum() / (0.95 * n_vertices)))


def grid_spacing(resolution):
    """Marching-tetrahedra grid spacing for a template of ``resolution`` vertices: well
    below the edge length, and fine enough for the thinnest tip (radius 0.045)."""
    edge = np.sqrt(7.4 / (0.95 * resolution))  # 7.4: about the body's area
    return float(np.clip(0.6 * edge, 0.012, 0.03))


def implicit_mesh(body, h):
    """The body's surface at grid spacing ``h``, by marching tetrahedra (fine, not remeshed).

    Returns V (n, 3) float64, F (m, 3) int64 (the largest component; many thin triangles).
    """
    lo, hi = body_box(body)
    lo = lo - 3 * h - BLEND
    shape = np.ceil((hi + 3 * h + BLEND - lo) / h).astype(int) + 1
    axes = [lo[i] + h * np.arange(shape[i]) for i in range(3)]
    values = np.empty(tuple(shape))
    for i, x in enumerate(axes[0]):  # one slab at a time
        Y, Z = np.meshgrid(axes[1], axes[2], indexing="ij")
        P = np.column_stack([np.full(Y.size, x), Y.ravel(), Z.ravel()])
        values[i] = body_field(P, body).reshape(Y.shape)
    values[values == 0.0] = 1e-12  # marching tetrahedra needs no zero at grid points
    V, F = marching_tetrahedra(values, lo, h)
    V, F, _ = largest_component(V, F)
    return V, F


def decimate(V, F, n_faces):
    """Quadric edge collapse (pymeshlab) to ``n_faces`` triangles, keeping the shape.

    Returns V (n', 3) float64, F (m', 3) int64.
    """
    import pymeshlab

    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(np.asarray(V, np.float64), np.asarray(F, np.int32)))
    ms.meshing_decimation_quadric_edge_collapse(
        targetfacenum=int(n_faces), qualitythr=0.5, preservenormal=True, optimalplacement=True
    )
    ms.meshing_remove_unreferenced_vertices()
    m = ms.current_mesh()
    return (
        np.ascontiguousarray(m.vertex_matrix(), dtype=np.float64),
        np.ascontiguousarray(m.face_matrix(), dtype=np.int64),
    )


def remesh_to_count(V, F, n_vertices):
    """:func:`remesh` to about ``n_vertices`` vertices (one corrective pass if off by 5%).

    A much finer input is first decimated to 5 triangles per wanted vertex (faster, and the
    same result up to the remesher's reprojection tolerance).
    """
    if len(F) > 8 * n_vertices:
        V, F = decimate(V, F, 5 * n_vertices)
    edge = edge_length_for(V, F, n_vertices)
    V2, F2 = remesh(V, F, edge)
    if abs(V2.shape[0] / n_vertices - 1.0) > 0.05:  # thin parts made the count drift
        V2, F2 = remesh(V, F, edge * np.sqrt(V2.shape[0] / n_vertices))
    return V2, F2


def subdivide(V, F, levels=1):
    """Midpoint subdivision: every triangle split into four, ``levels`` times.

    New vertices are the edge midpoints, appended after the old ones (which keep their ids),
    so two meshes sharing connectivity still share it after subdivision. Vertex count grows
    about fourfold per level (n + edges). Returns (V, F).
    """
    V = np.asarray(V, dtype=np.float64)
    F = np.asarray(F, dtype=np.int64)
    for _ in range(levels):
        E = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
        edges, inv = np.unique(E, axis=0, return_inverse=True)
        mid = len(V) + inv.reshape(3, -1).T  # (m, 3): midpoints of edges 01, 12, 20
        V = np.vstack([V, 0.5 * (V[edges[:, 0]] + V[edges[:, 1]])])
        a, b, c = F.T
        ab, bc, ca = mid.T
        F = np.concatenate([np.stack(t, axis=1) for t in ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))])
    return V, F
