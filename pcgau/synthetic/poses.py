"""Poses of the synthetic body: the skinning of the template (:func:`rig`), bends of the limbs
at their joints that keep each centre line at its length (:func:`bend`), a slight soft warp
(:func:`soft_warp`), and the draw of joint angles that keeps the limbs apart
(:func:`draw_pose`); :func:`make_pose` puts them together.
"""

import numpy as np

from .body import body_box, make_body, primitive_fields

CLEARANCE = 0.06  # minimal distance between moved limbs and the rest of the body
WARP_AMPLITUDE = 0.004  # soft-tissue variation of the poses (see soft_warp)
WARP_SCALE = 0.5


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
            a = [[rng.uniform(-0.5, 0.5), rng.uniform(-0.15, 0.15)], [rng.uniform(-0.8, 0.3), rng.uniform(-0.1, 0.1)]]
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
        for s0, (sag, lat) in reversed(list(zip(limb.joints, ang))):  # distal joints first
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
