"""The synthetic creature's body: its proportions (:func:`make_body`) and its implicit surface.

A massive core (an ellipsoidal torso) with long thin extremities (four legs, a tail, and a neck
carrying a small head): the zero level set of a smooth union (:func:`smooth_min`, radius
``BLEND``) of an ellipsoid and round cones, each primitive's field an approximate signed
distance (negative inside).
"""

from dataclasses import dataclass

import numpy as np

BLEND = 0.08  # smooth-union radius between the primitives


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


def _jitter(rng):
    """The jitter of a proportion: ``jit(scale=0.06)`` is a factor ``1 + scale * u``, ``u`` drawn
    uniformly in [-1, 1] from ``rng`` (every call draws once: the order of the calls sets the body)."""
    return lambda scale=0.06: 1.0 + scale * rng.uniform(-1.0, 1.0)


def _leg(jit, side_x, side_y, name):
    """A leg under the torso, at the front (``side_x`` 1) or hind (-1), left (``side_y`` 1) or
    right (-1): a hip and a knee joint, bending forward along x.

    Returns
    -------
    :class:`Limb`
    """
    root = np.array([0.6 * side_x * jit(0.04), 0.22 * side_y, -0.15])
    axis = _unit([0.08 * side_x * jit(0.5), 0.22 * side_y * jit(0.3), -1.0])
    length = 1.25 * jit(0.05)
    return Limb(
        name,
        root,
        axis,
        length,
        0.075 * jit(0.05),
        0.06 * jit(0.05),
        joints=(0.32, 0.78 * length - 0.2),
        bend_len=0.4,
        forward=_orthogonal([1.0, 0.0, 0.0], axis),
    )


def _tail(jit, radii):
    """The tail, from the back of the torso (``radii``: its semi-axes, (3,)), rising a little
    backwards: two joints, bending up and down.

    Returns
    -------
    :class:`Limb`
    """
    axis = _unit([-1.0, 0.0, 0.35 * jit(0.2)])
    return Limb(
        "tail",
        np.array([-0.75 * radii[0], 0.0, 0.05]),
        axis,
        1.35 * jit(),
        0.065 * jit(0.05),
        0.045,
        joints=(0.45, 0.95),
        bend_len=0.4,
        forward=_orthogonal([0.0, 0.0, 1.0], axis),
    )


def _neck(jit, radii):
    """The neck, from the front of the torso (``radii``: its semi-axes, (3,)), rising forwards and
    carrying the head (an ellipsoid beyond its tip): one joint, bending up and down.

    Returns
    -------
    :class:`Limb`
    """
    axis = _unit([1.0, 0.0, 0.9 * jit(0.1)])
    root = np.array([0.75 * radii[0], 0.0, 0.1])
    length = 0.85 * jit()
    head_center = root + (length + 0.12) * axis + np.array([0.06, 0.0, 0.0])
    head = ("ellipsoid", head_center, np.array([0.26, 0.15, 0.16]) * jit(0.04))
    return Limb(
        "neck",
        root,
        axis,
        length,
        0.09 * jit(0.05),
        0.08,
        joints=(0.35,),
        bend_len=0.35,
        forward=_orthogonal([0.0, 0.0, 1.0], axis),
        extra=(head,),
    )


def make_body(seed=0):
    """The proportions of the creature, jittered by ``seed`` (a few percent per part).

    Units: the torso is about 2 long; total area about 7 (the method rescales to 1).

    Returns
    -------
    :class:`Body`
    """
    jit = _jitter(np.random.default_rng([int(seed), 0]))
    radii = np.array([1.0 * jit(), 0.42 * jit(), 0.38 * jit()])
    limbs = [
        _leg(jit, side_x, side_y, f"{xname}_{yname}_leg")
        for side_x, xname in ((1.0, "front"), (-1.0, "hind"))
        for side_y, yname in ((1.0, "left"), (-1.0, "right"))
    ]
    limbs.append(_tail(jit, radii))
    limbs.append(_neck(jit, radii))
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
