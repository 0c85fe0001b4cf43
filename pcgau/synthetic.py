"""The default dataset: a synthetic quadruped in several poses, with exact ground truth.

The shape is the kind of mesh where the Laplace-Beltrami basis is weak (the paper's point):
a massive core (an ellipsoidal torso) with long thin extremities (four legs, a tail, and a
neck carrying a small head). It is the zero level set of a smooth union of an ellipsoid and
round cones, meshed once by marching tetrahedra and made isotropic by pymeshlab's explicit
remeshing. That mesh is the *template*.

Poses bend the limbs at their joints (hip and knee, two tail joints, one neck joint) with a
bend that keeps every limb's centre line at its length, after a slight smooth warp of the
whole body (soft-tissue variation, about 1% of edge length), so geodesics are nearly
preserved; the poses share the template's connectivity, so the ground truth is the identity
on vertex ids. Remeshed shapes are further poses of the same body, posed on the fine
marching-tetrahedra surface and remeshed to another vertex count: their own connectivity,
with the nearest vertex to each posed template vertex as ground truth.

Every shape is written as ``NAME.off`` with ``NAME.vts`` beside it (the data README's
``vts`` format): row r of every ``.vts`` is template vertex r (1-based vertex id of that
shape), so every pair of shapes has ground truth. Everything is deterministic in ``seed``::

    from pcgau.synthetic import write_dataset
    names = write_dataset("data/synthetic", seed=0)   # pose0..pose3, remesh0
"""

import os
from dataclasses import dataclass

import numpy as np

from .errors import InputError, check_positive_int
from .mesh import face_areas, largest_component, validate_mesh

DEFAULT_RESOLUTION = 3000   # vertices of the template (approximately)
REMESH_RATIOS = (0.75, 1.25, 0.6, 1.35)  # vertex count of remesh j relative to the template
MIN_RESOLUTION = 1000
BLEND = 0.08                # smooth-union radius between the primitives
CLEARANCE = 0.06            # minimal distance between moved limbs and the rest of the body
SURFACE_TOLERANCE = 0.3     # remeshing may move the surface by this many edge lengths
MIN_ANGLE = 18.0            # degrees: the remesher's extra passes aim at no smaller angle
WARP_AMPLITUDE = 0.004      # soft-tissue variation of the poses (see soft_warp)
WARP_SCALE = 0.5


# ---------------------------------------------------------------------------- the body

@dataclass
class Limb:
    """A straight limb: a round cone from ``root`` along the unit ``axis``.

    ``joints`` are the arc-length positions (from the root) where a pose may bend the limb,
    each over a region of length ``bend_len``; ``extra`` lists further primitives carried by
    the limb (the head on the neck). ``forward`` is the direction, orthogonal to ``axis``,
    of the main (sagittal) bends.
    """

    name: str
    root: np.ndarray
    axis: np.ndarray
    length: float
    r0: float
    r1: float
    joints: tuple
    bend_len: float
    forward: np.ndarray
    extra: tuple = ()


@dataclass
class Body:
    """The template's construction: the torso ellipsoid and the limbs."""

    center: np.ndarray
    radii: np.ndarray
    limbs: list


def _unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def _orthogonal(v, axis):
    """The component of ``v`` orthogonal to the unit ``axis``, normalized."""
    v = np.asarray(v, dtype=np.float64)
    return _unit(v - (v @ axis) * axis)


def make_body(seed=0):
    """The proportions of the creature, jittered by ``seed`` (a few percent per part).

    Units: the torso is about 2 long; total area about 7 (the method rescales to 1).

    Returns
    -------
    :class:`Body`
    """
    rng = np.random.default_rng([int(seed), 0])
    jit = lambda scale=0.06: 1.0 + scale * rng.uniform(-1.0, 1.0)
    radii = np.array([1.0 * jit(), 0.42 * jit(), 0.38 * jit()])
    limbs = []
    for side_x, xname in ((1.0, "front"), (-1.0, "hind")):
        for side_y, yname in ((1.0, "left"), (-1.0, "right")):
            root = np.array([0.6 * side_x * jit(0.04), 0.22 * side_y, -0.15])
            axis = _unit([0.08 * side_x * jit(0.5), 0.22 * side_y * jit(0.3), -1.0])
            length = 1.25 * jit(0.05)
            limbs.append(Limb(f"{xname}_{yname}_leg", root, axis, length, 0.075 * jit(0.05), 0.06 * jit(0.05),
                              joints=(0.32, 0.78 * length - 0.2), bend_len=0.4,
                              forward=_orthogonal([1.0, 0.0, 0.0], axis)))
    axis = _unit([-1.0, 0.0, 0.35 * jit(0.2)])
    limbs.append(Limb("tail", np.array([-0.75 * radii[0], 0.0, 0.05]), axis, 1.35 * jit(), 0.065 * jit(0.05), 0.045,
                      joints=(0.45, 0.95), bend_len=0.4, forward=_orthogonal([0.0, 0.0, 1.0], axis)))
    axis = _unit([1.0, 0.0, 0.9 * jit(0.1)])
    root = np.array([0.75 * radii[0], 0.0, 0.1])
    length = 0.85 * jit()
    head_center = root + (length + 0.12) * axis + np.array([0.06, 0.0, 0.0])
    head = ("ellipsoid", head_center, np.array([0.26, 0.15, 0.16]) * jit(0.04))
    limbs.append(Limb("neck", root, axis, length, 0.09 * jit(0.05), 0.08, joints=(0.35,), bend_len=0.35,
                      forward=_orthogonal([0.0, 0.0, 1.0], axis), extra=(head,)))
    return Body(np.zeros(3), radii, limbs)


def ellipsoid_field(P, center, radii):
    """Approximate signed distance to an ellipsoid (negative inside), (p,) float64."""
    X = (P - center) / radii
    k0 = np.linalg.norm(X, axis=1)
    k1 = np.linalg.norm(X / radii, axis=1)
    return k0 * (k0 - 1.0) / np.maximum(k1, 1e-12)


def round_cone_field(P, a, b, r0, r1):
    """Approximate signed distance to a segment ``a -> b`` of radius ``r0 -> r1``, (p,)."""
    ab = b - a
    t = np.clip((P - a) @ ab / (ab @ ab), 0.0, 1.0)
    return np.linalg.norm(P - a - t[:, None] * ab, axis=1) - (r0 + t * (r1 - r0))


def primitive_fields(P, body):
    """Field of every primitive at points ``P`` (p, 3), and the chain each belongs to.

    Returns
    -------
    D : (p, c) float64, one column per primitive (torso first)
    chain : (c,) int64, 0 for the torso and ``1 + i`` for limb i and what it carries
    """
    cols, chain = [ellipsoid_field(P, body.center, body.radii)], [0]
    for i, limb in enumerate(body.limbs):
        cols.append(round_cone_field(P, limb.root, limb.root + limb.length * limb.axis, limb.r0, limb.r1))
        chain.append(i + 1)
        for kind, c, r in limb.extra:
            assert kind == "ellipsoid"
            cols.append(ellipsoid_field(P, c, r))
            chain.append(i + 1)
    return np.column_stack(cols), np.array(chain)


def smooth_min(D, k=BLEND):
    """Smooth minimum over the columns of ``D`` (p, c): exponential blend of radius ``k``."""
    m = D.min(axis=1)
    return m - k * np.log(np.exp(-(D - m[:, None]) / k).sum(axis=1))


def body_field(P, body):
    """The implicit surface of the body (negative inside), (p,) float64."""
    return smooth_min(primitive_fields(P, body)[0])


# -------------------------------------------------------------------- surface meshing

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
    shape = values.shape
    flat = values.ravel()
    inside = flat < 0
    ins3 = values < 0
    count = sum(ins3[i:shape[0] - 1 + i, j:shape[1] - 1 + j, k:shape[2] - 1 + k].astype(np.int8)
                for i, j, k in _CUBE)                             # inside corners per cube
    strides = np.array([shape[1] * shape[2], shape[2], 1])
    base = np.argwhere((count > 0) & (count < 8)) @ strides      # crossed cubes' first corner
    cubes = base[:, None] + (_CUBE @ strides)[None, :]            # (cubes, 8) grid ids
    tets = cubes[:, _TETS].reshape(-1, 4)                         # (tets, 4) grid ids
    n_in = inside[tets].sum(axis=1)
    keep = (n_in > 0) & (n_in < 4)
    tets, n_in = tets[keep], n_in[keep]
    # inside corners first, so that the crossed edges depend on the count only
    tets = np.take_along_axis(tets, np.argsort(~inside[tets], axis=1, kind="stable"), axis=1)
    cases = ((1, [(0, 1), (0, 2), (0, 3)]),
             (3, [(0, 3), (1, 3), (2, 3)]),
             (2, [(0, 2), (0, 3), (1, 3)]),      # the quad of a 2-2 tet, split in two
             (2, [(0, 2), (1, 3), (1, 2)]))
    edges, direction = [], []
    pos = lambda g: origin + h * np.column_stack(np.unravel_index(g, shape)).astype(np.float64)
    for c, pattern in cases:
        T = tets[n_in == c]
        edges.append(np.stack([np.sort(T[:, list(e)], axis=1) for e in pattern], axis=1))
        p_in = pos(T[:, :c].ravel()).reshape(len(T), c, 3).mean(axis=1)
        p_out = pos(T[:, c:].ravel()).reshape(len(T), 4 - c, 3).mean(axis=1)
        direction.append(p_out - p_in)
    edges = np.concatenate(edges)                                 # (m, 3, 2) crossed edges
    direction = np.concatenate(direction)                         # (m, 3) outwards
    uniq, F = np.unique(edges[..., 0] * flat.size + edges[..., 1], return_inverse=True)
    F = F.reshape(-1, 3).astype(np.int64)
    a, b = uniq // flat.size, uniq % flat.size
    t = flat[a] / (flat[a] - flat[b])
    V = pos(a) + t[:, None] * (pos(b) - pos(a))
    normal = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    flip = np.einsum("ij,ij->i", normal, direction) < 0
    F[flip] = F[flip][:, ::-1]
    return V, F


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
    ms.meshing_isotropic_explicit_remeshing(iterations=int(iterations), targetlen=value(float(edge_length)),
                                            featuredeg=180.0, checksurfdist=True,
                                            maxsurfdist=value(SURFACE_TOLERANCE * float(edge_length)))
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


def body_box(body):
    """Corners (lo, hi), each (3,), of a box holding every primitive of the body."""
    pts = [body.center - body.radii, body.center + body.radii]
    for limb in body.limbs:
        r = max(limb.r0, limb.r1)
        for p in (limb.root, limb.root + limb.length * limb.axis):
            pts += [p - r, p + r]
        for _, c, rad in limb.extra:
            pts += [c - rad, c + rad]
    pts = np.array(pts)
    return pts.min(axis=0), pts.max(axis=0)


def grid_spacing(resolution):
    """Marching-tetrahedra grid spacing for a template of ``resolution`` vertices: well
    below the edge length, and fine enough for the thinnest tip (radius 0.045)."""
    edge = np.sqrt(7.4 / (0.95 * resolution))      # 7.4: about the body's area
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
    for i, x in enumerate(axes[0]):                               # one slab at a time
        Y, Z = np.meshgrid(axes[1], axes[2], indexing="ij")
        P = np.column_stack([np.full(Y.size, x), Y.ravel(), Z.ravel()])
        values[i] = body_field(P, body).reshape(Y.shape)
    values[values == 0.0] = 1e-12          # marching tetrahedra needs no zero at grid points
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
    ms.meshing_decimation_quadric_edge_collapse(targetfacenum=int(n_faces), qualitythr=0.5,
                                                preservenormal=True, optimalplacement=True)
    ms.meshing_remove_unreferenced_vertices()
    m = ms.current_mesh()
    return (np.ascontiguousarray(m.vertex_matrix(), dtype=np.float64),
            np.ascontiguousarray(m.face_matrix(), dtype=np.int64))


def remesh_to_count(V, F, n_vertices):
    """:func:`remesh` to about ``n_vertices`` vertices (one corrective pass if off by 5%).

    A much finer input is first decimated to 5 triangles per wanted vertex (faster, and the
    same result up to the remesher's reprojection tolerance).
    """
    if len(F) > 8 * n_vertices:
        V, F = decimate(V, F, 5 * n_vertices)
    edge = edge_length_for(V, F, n_vertices)
    V2, F2 = remesh(V, F, edge)
    if abs(V2.shape[0] / n_vertices - 1.0) > 0.05:     # thin parts made the count drift
        V2, F2 = remesh(V, F, edge * np.sqrt(V2.shape[0] / n_vertices))
    return V2, F2


def _check_resolution(resolution):
    resolution = check_positive_int("resolution", resolution)
    if resolution < MIN_RESOLUTION:
        raise InputError("resolution", f"must be at least {MIN_RESOLUTION} vertices to resolve the thin limbs, "
                                       f"got {resolution}")
    return resolution


def _template(seed, resolution):
    body = make_body(seed)
    V0, F0 = implicit_mesh(body, grid_spacing(resolution))
    V, F = remesh_to_count(V0, F0, resolution)
    validate_mesh(V, F, "synthetic template")
    return body, V, F, V0, F0


def make_template(seed=0, resolution=DEFAULT_RESOLUTION):
    """The template mesh of the creature in its rest pose (straight limbs).

    Parameters
    ----------
    seed : int, sets the proportions (:func:`make_body`)
    resolution : int >= ``MIN_RESOLUTION``, the approximate number of vertices (within
        about 10%)

    Returns
    -------
    V : (n, 3) float64, F : (m, 3) int64: a closed, connected, manifold mesh of genus 0 with
    nearly equilateral triangles (minimal angle about 20 degrees or more).
    """
    _, V, F, _, _ = _template(seed, _check_resolution(resolution))
    return V, F


# ------------------------------------------------------------------------------ poses

def rig(V, body):
    """Skinning of template vertices: the chain of each vertex and its rest arc length.

    Each vertex belongs to the primitive of lowest field (torso: chain 0, limb i: chain
    i + 1, with the primitives it carries). Returns chain (n,) int64 and s (n,) float64,
    the position along its limb's axis from the root (0 on the torso).
    """
    D, chain_of = primitive_fields(V, body)
    chain = chain_of[np.argmin(D, axis=1)]
    s = np.zeros(V.shape[0])
    for i, limb in enumerate(body.limbs):
        on = chain == i + 1
        s[on] = (V[on] - limb.root) @ limb.axis
    return chain, s


def _rotate(X, center, axis, angle):
    """Rotate points X (p, 3) about the line (center, unit axis) by angles (p,) or scalar."""
    v = X - center
    c, s = np.cos(angle), np.sin(angle)
    c, s = np.broadcast_to(c, len(X))[:, None], np.broadcast_to(s, len(X))[:, None]
    return center + v * c + np.cross(axis, v) * s + np.outer(v @ axis, axis) * (1.0 - c)


def bend(X, s, root, axis, direction, s0, length, angle):
    """Bend a straight limb towards ``direction`` over arc lengths ``[s0, s0 + length]``.

    Barr's bend: the axis becomes a circular arc of the same length turning by ``angle``;
    points beyond the region move rigidly with the arc's end, points before it stay.
    ``s`` are the rest arc lengths of the points, ``X`` their current positions (points
    beyond the region may have been moved rigidly by a more distal bend).

    Parameters
    ----------
    X : (p, 3), s : (p,), root, axis, direction : (3,) (``direction`` unit, orthogonal to
    the unit ``axis``), s0, length, angle : float (angle >= 0, radians)

    Returns (p, 3) float64.
    """
    X = np.array(X, dtype=np.float64)
    if angle < 1e-9:
        return X
    radius = length / angle
    center = root + s0 * axis + radius * direction
    w = np.cross(axis, direction)
    mid = (s > s0) & (s < s0 + length)
    far = s >= s0 + length
    X[mid] = _rotate(X[mid] - np.outer(s[mid] - s0, axis), center, w, (s[mid] - s0) / radius)
    X[far] = _rotate(X[far] - length * axis, center, w, angle)
    return X


def pose_angles(body, pose, seed=0, amplitude=1.0, attempt=0):
    """Random joint bends of one pose: for each limb, (sagittal, lateral) angle per joint.

    Legs swing at the hip and fold at the knee, the tail and the neck bend in any
    direction. Returns a list (one per limb) of (joints, 2) float64 arrays, radians.
    """
    rng = np.random.default_rng([int(seed), 1, int(pose), int(attempt)])
    angles = []
    for limb in body.limbs:
        if limb.name.endswith("leg"):
            a = [[rng.uniform(-0.5, 0.5), rng.uniform(-0.15, 0.15)],
                 [rng.uniform(-0.8, 0.3), rng.uniform(-0.1, 0.1)]]
        elif limb.name == "tail":
            a = [[rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6)] for _ in limb.joints]
        else:
            a = [[rng.uniform(-0.45, 0.45), rng.uniform(-0.5, 0.5)] for _ in limb.joints]
        angles.append(amplitude * np.array(a))
    return angles


def apply_pose(V, body, chain, s, angles):
    """Bend every limb of the template by ``angles`` (see :func:`pose_angles`); (n, 3)."""
    X = np.array(V, dtype=np.float64)
    for i, (limb, ang) in enumerate(zip(body.limbs, angles)):
        on = chain == i + 1
        side = np.cross(limb.axis, limb.forward)
        Y, t = X[on], s[on]
        for (s0, (sag, lat)) in reversed(list(zip(limb.joints, ang))):   # distal joints first
            theta = float(np.hypot(sag, lat))
            if theta < 1e-9:
                continue
            direction = (sag * limb.forward + lat * side) / theta
            Y = bend(Y, t, limb.root, limb.axis, direction, s0, limb.bend_len, theta)
        X[on] = Y
    return X


def clearance(X, chain, s, body):
    """Smallest distance between a bent part of a limb and any other part of the body."""
    from scipy.spatial import cKDTree

    gap = np.inf
    for i, limb in enumerate(body.limbs):
        moved = (chain == i + 1) & (s > limb.joints[0])
        others = chain != i + 1
        if moved.any():
            gap = min(gap, float(cKDTree(X[others]).query(X[moved])[0].min()))
    return gap


def soft_warp(P, body, pose=0, seed=0, amplitude=WARP_AMPLITUDE, scale=WARP_SCALE, n_centers=60):
    """A smooth random displacement of space, the pose's "soft tissue" variation.

    ``x + sum_c a_c exp(-|x - p_c|^2 / (2 scale^2))`` with ``n_centers`` centres ``p_c``
    drawn in the body's box and Gaussian amplitudes ``a_c`` (3,) of standard deviation
    ``amplitude``, from ``(seed, pose)``. With the defaults edges change length by about 1%
    on average: without it the articulated poses are so exactly isometric that a
    ground-truth functional map is near-perfect in any basis and compares nothing.

    Returns (p, 3) float64.
    """
    rng = np.random.default_rng([int(seed), 2, int(pose)])
    lo, hi = body_box(body)
    centers = rng.uniform(lo, hi, (n_centers, 3))
    a = amplitude * rng.standard_normal((n_centers, 3))
    d2 = ((P[:, None, :] - centers[None, :, :]) ** 2).sum(axis=-1)
    return P + np.exp(-d2 / (2.0 * scale**2)) @ a


def deform(P, body, angles, pose=0, seed=0, warp=WARP_AMPLITUDE):
    """The pose as a map of the rest surface: soft warp, then bends (:func:`apply_pose`).

    ``P`` (p, 3) are points of the rest surface (the template's vertices, or a finer mesh
    of the same body); the skinning (:func:`rig`) is computed from them. Returns (p, 3).
    """
    P = np.asarray(P, dtype=np.float64)
    chain, s = rig(P, body)
    W = soft_warp(P, body, pose, seed, warp) if warp > 0 else P
    return apply_pose(W, body, chain, s, angles)


def draw_pose(V, body, pose=0, seed=0, amplitude=1.0, warp=WARP_AMPLITUDE):
    """The joint angles of pose ``pose``: the first draw from ``(seed, pose)`` that keeps
    every bent limb ``CLEARANCE`` away from the rest of the template ``V`` (n, 3).

    Redraws are deterministic, with a smaller amplitude after ten attempts. Returns the
    angles (see :func:`pose_angles`).
    """
    chain, s = rig(V, body)
    for attempt in range(40):
        angles = pose_angles(body, pose, seed, amplitude * 0.97 ** max(0, attempt - 10), attempt)
        if clearance(deform(V, body, angles, pose, seed, warp), chain, s, body) >= CLEARANCE:
            return angles
    raise RuntimeError(f"synthetic pose {pose}: no self-intersection-free draw found")  # not reached in practice


def make_pose(V, F, pose=0, seed=0, amplitude=1.0, warp=WARP_AMPLITUDE):
    """One near-isometric pose of the template ``(V, F)`` made by :func:`make_template`
    with the same ``seed``.

    The template is warped slightly (:func:`soft_warp`, amplitude ``warp``; 0 for a purely
    articulated pose), then its limbs are bent by angles drawn from ``(seed, pose)``
    (:func:`draw_pose`) and scaled by ``amplitude``.

    Returns
    -------
    V : (n, 3) float64 (same vertex order), F : (m, 3) int64 (the template's, copied)
    """
    body = make_body(seed)
    angles = draw_pose(V, body, pose, seed, amplitude, warp)
    return deform(V, body, angles, pose, seed, warp), np.array(F, dtype=np.int64)


# ---------------------------------------------------------------------------- dataset

def nearest_vertices(points, V):
    """For each point (p, 3), the index of the nearest vertex of ``V`` (n, 3); (p,) int64."""
    from scipy.spatial import cKDTree

    return cKDTree(V).query(points)[1].astype(np.int64)


def make_dataset(seed=0, n_poses=4, n_remeshed=1, resolution=DEFAULT_RESOLUTION):
    """All shapes of the dataset in memory.

    ``pose0 .. pose{n_poses-1}`` share the template's connectivity. ``remesh{j}`` is pose
    ``n_poses + j`` of the fine marching-tetrahedra surface, remeshed to
    ``REMESH_RATIOS[j % 4]`` times the template's vertex count: its own connectivity, the
    same surface as that pose of the template; its ground truth is the nearest vertex.

    Returns
    -------
    dict name -> (V (n, 3) float64, F (m, 3) int64, vts (R,) int64 0-based), in order:
    row r of every ``vts`` is template vertex r (R = the template's vertex count).
    """
    n_poses = check_positive_int("n_poses", n_poses)
    if isinstance(n_remeshed, bool) or int(n_remeshed) != n_remeshed or n_remeshed < 0:
        raise InputError("n_remeshed", f"must be a non-negative integer, got {n_remeshed!r}")
    body, V, F, V0, F0 = _template(seed, _check_resolution(resolution))
    shapes = {}
    for p in range(n_poses):
        X = deform(V, body, draw_pose(V, body, p, seed), p, seed)
        shapes[f"pose{p}"] = (X, F, np.arange(V.shape[0]))
    for j in range(int(n_remeshed)):
        p = n_poses + j
        angles = draw_pose(V, body, p, seed)
        X = deform(V, body, angles, p, seed)
        V2, F2 = remesh_to_count(deform(V0, body, angles, p, seed), F0,
                                 round(REMESH_RATIOS[j % len(REMESH_RATIOS)] * V.shape[0]))
        validate_mesh(V2, F2, f"remesh{j}")
        shapes[f"remesh{j}"] = (V2, F2, nearest_vertices(X, V2))
    return shapes


def off_text(V, F):
    """An OFF file's text with fixed formatting (``%.9g``), so equal arrays give equal bytes."""
    lines = ["OFF", f"{len(V)} {len(F)} 0"]
    lines += ["%.9g %.9g %.9g" % tuple(v) for v in np.asarray(V, np.float64)]
    lines += ["3 %d %d %d" % tuple(f) for f in np.asarray(F, np.int64)]
    return "\n".join(lines) + "\n"


def write_off(path, V, F):
    """Write a triangle mesh as OFF (see :func:`off_text`)."""
    with open(path, "w", newline="\n") as fh:
        fh.write(off_text(V, F))


def write_vts(path, ids):
    """Write 0-based vertex ids (R,) as a ``.vts`` file: one 1-based id per line."""
    with open(path, "w", newline="\n") as fh:
        fh.write("".join(f"{int(i) + 1}\n" for i in ids))


def write_dataset(outdir, seed=0, n_poses=4, n_remeshed=1, resolution=DEFAULT_RESOLUTION):
    """Generate the synthetic dataset and write ``NAME.off`` and ``NAME.vts`` per shape.

    Parameters
    ----------
    outdir : folder (created if missing); existing files of the same names are replaced
    seed : int, sets the proportions and the poses
    n_poses : shapes sharing the template's connectivity (``pose0 ..``)
    n_remeshed : further poses with their own connectivity (``remesh0 ..``)
    resolution : approximate vertex count of the template

    Returns
    -------
    list of str, the shape names (file stems) in order. Same arguments give byte-identical
    files. Read the ground truth of a pair with
    ``Correspondence.from_vts(M.vts, N.vts, n_M, n_N)`` (``correspondence: vts``).
    """
    shapes = make_dataset(seed, n_poses, n_remeshed, resolution)
    os.makedirs(outdir, exist_ok=True)
    for name, (V, F, vts) in shapes.items():
        write_off(os.path.join(outdir, name + ".off"), V, F)
        write_vts(os.path.join(outdir, name + ".vts"), vts)
    return list(shapes)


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
