"""Which way is up: the vertical axis of the mesh views when the config says ``up: auto``.

Meshes are stored with a coordinate axis pointing up (FAUST and the pyFM cat and lion:
``y``; TOSCA and :mod:`pcgau.synthetic`: ``z``), so :func:`upright_axis` chooses one of the
six directions ``x, y, z, -x, -y, -z``. The rule is about standing figures, humans and animals:

- **the axis: the legs.** Slice the mesh into slabs across an axis, from each end. Legs stand
  side by side, so the slabs above the ground cut the mesh into two (a human) or four (a
  quadruped) separate parts, over the legs' whole length. The axis chosen is the one along which
  such a run of slabs in several parts, starting at one end (or a little above it: a foot
  lifted), is the longest (in units of ``sqrt(area)``). A human's longest extent is head to
  feet, but a quadruped's is head to tail; neither the longest extent nor the principal axes
  tell them apart, the legs do.
- **the sign: the heavy body on top of thin legs.** Along the axis, the upper third of the
  extent holds more of the area than the lower third (torso and head above the legs). When the
  two differ by less than :data:`MASS_MARGIN` of the area (a rearing animal, a galloping one),
  the end where the legs' run starts is the bottom instead.

For several meshes (the shapes of a dataset, drawn side by side) the scores are summed, so the
figures of a dataset share one frame and one odd pose does not turn it.

The camera then looks along the remaining axis across which the shapes are thinnest, by the
spread of their area (:func:`view_depth`): a human from the front, an animal from the side (a
centaur with its arms spread too, which its extent would show from behind).

Limits (measured on the real meshes of the tests, ``tests/test_plots.py``): per shape, the rule
finds the stored up of 18 of the 19 FAUST, remeshed FAUST, TOSCA wolf and centaur, cat and lion
shapes, and of the 5 default synthetic ones. A jumping centaur (TOSCA ``centaur3``: front legs
in the air, arms spread) is drawn on its side, as its arms and raised legs make a longer run
than its two hind legs; summed over the six centaurs the axis is right. The centaurs are near
the rule's margin: with 40 slabs instead of 30, the galloping ``centaur5`` fails instead. A
figure lying down is drawn lying; shapes that are not standing figures (a face, a hand, an
object) get an arbitrary but deterministic axis; a shape whose stored frame has no coordinate
axis near its vertical is not turned upright (the rule only chooses among the coordinate axes:
principal axes would tilt every posed body, by 35 degrees on ``centaur0``). An explicit
``up: y`` (``-z``, ...) in the dataset's config always wins.
"""

import numpy as np

SLABS = 30  # slabs across each axis
SKIP = 0.13  # a run may start this fraction of the slabs above the end (a lone foot lowest)
MASS_MARGIN = 0.05  # area fraction by which the upper third must outweigh the lower one
MIN_PART = 0.002  # a part of a slab counts when it holds this fraction of the vertices (and 3)

DIRECTIONS = ("x", "y", "z", "-x", "-y", "-z")


def _edges(F, n):
    """The unique undirected edges (m, 2) of the faces."""
    F = np.asarray(F, dtype=np.int64)
    e = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    key = np.unique(e[:, 0] * n + e[:, 1])
    return np.column_stack([key // n, key % n])


def _vertex_areas(V, F):
    """The lumped (one third of each triangle) area of each vertex."""
    a = 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1)
    return np.bincount(F.ravel(), np.repeat(a / 3.0, 3), len(V))


def slab_parts(V, F, axis, slabs=SLABS):
    """The number of separate parts in each of ``slabs`` slabs across coordinate ``axis``
    (0, 1, 2), from the lowest coordinate to the highest: (slabs,) int. A slab is as thick as its
    spacing, and at least 2.5 mean edge lengths (so that the ring a slab cuts from a limb stays
    one part); a part counts when it holds :data:`MIN_PART` of the vertices (and at least 3)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    V = np.asarray(V, dtype=np.float64)
    F = np.asarray(F, dtype=np.int64)
    n = len(V)
    edges = _edges(F, n)
    h = V[:, axis]
    lo, hi = h.min(), h.max()
    spacing = (hi - lo) / slabs
    half = 0.5 * max(spacing, 2.5 * np.linalg.norm(V[edges[:, 0]] - V[edges[:, 1]], axis=1).mean())
    # one graph holding a copy of each slab's vertices and edges: its parts are the slabs' parts;
    # vertex v is in the slabs first[v] .. last[v], its copy in slab s is node offset[v] + s - first[v]
    first = np.clip(np.ceil((h - half - lo) / spacing - 0.5).astype(int), 0, slabs - 1)
    last = np.clip(np.floor((h + half - lo) / spacing - 0.5).astype(int), first, slabs - 1)
    count = last - first + 1
    offset = np.concatenate([[0], np.cumsum(count)[:-1]])
    slab_of = np.repeat(first, count) + np.arange(count.sum()) - np.repeat(offset, count)  # of each copy
    # an edge is in the slabs that hold both its ends
    a, b = edges[:, 0], edges[:, 1]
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


def up_scores(V, F, slabs=SLABS):
    """The evidence of each coordinate axis, a dict axis name -> (legs_low, legs_high, mass):
    the length of the legs' run from the low end and from the high end (in units of
    ``sqrt(area)``) and the area fraction of the upper third of the extent minus that of the
    lower third (positive: the axis points up)."""
    V = np.asarray(V, dtype=np.float64)
    F = np.asarray(F, dtype=np.int64)
    a = _vertex_areas(V, F)
    scale = np.sqrt(a.sum())
    a = a / a.sum()
    out = {}
    for axis, name in enumerate("xyz"):
        h = V[:, axis]
        extent = h.max() - h.min()
        parts = slab_parts(V, F, axis, slabs)
        step = extent / slabs / scale
        t = (h - h.min()) / max(extent, 1e-300)
        out[name] = (
            legs_run(parts) * step,
            legs_run(parts[::-1]) * step,
            float(a[t > 2 / 3].sum() - a[t < 1 / 3].sum()),
        )
    return out


def upright_axis(meshes, slabs=SLABS):
    """The up direction (``"x"``, ``"-y"``, ...) of one mesh ``(V, F)`` or of a list of meshes
    drawn together (their scores summed), by the rule of this module's docstring."""
    if isinstance(meshes, tuple) and len(meshes) == 2 and np.ndim(meshes[1]) == 2 and np.ndim(meshes[0]) == 2:
        meshes = [meshes]
    scores = [up_scores(V, F, slabs) for V, F in meshes]
    legs = {ax: sum(max(s[ax][0], s[ax][1]) for s in scores) for ax in "xyz"}
    axis = max("xyz", key=lambda ax: (legs[ax], -"xyz".index(ax)))  # a tie: the first axis
    mass = float(np.mean([s[axis][2] for s in scores]))
    if abs(mass) >= MASS_MARGIN:
        up = mass > 0
    else:
        low, high = sum(s[axis][0] for s in scores), sum(s[axis][1] for s in scores)
        up = low >= high if low != high else mass >= 0  # the legs at the low end: the axis points up
    return axis if up else "-" + axis


def view_depth(meshes, up):
    """The axis the camera looks along (``"x"``, ``"y"`` or ``"z"``) for the meshes ``(V, F)``
    (one, or a list drawn together) standing along ``up``: of the two other axes, the one
    across which they are thinnest, by the area-weighted standard deviation of their vertices
    (summed over the meshes; thin limbs spread wide, as arms, weigh little)."""
    if isinstance(meshes, tuple) and len(meshes) == 2 and np.ndim(meshes[1]) == 2 and np.ndim(meshes[0]) == 2:
        meshes = [meshes]
    spread = np.zeros(3)
    for V, F in meshes:
        V = np.asarray(V, dtype=np.float64)
        a = _vertex_areas(V, np.asarray(F, dtype=np.int64))
        a = a / a.sum()
        spread += np.sqrt(a @ (V - a @ V) ** 2)
    u = "xyz".index(up.lstrip("-"))
    return min((k for k in "xyz" if k != "xyz"[u]), key=lambda k: (spread["xyz".index(k)], k))
