"""Partial shapes: a mesh cut by a plane or holed by geodesic balls, with its partial ground truth.

SHREC'16-style partial data made from whole meshes: a *cut* removes everything beyond a plane of
random direction, *holes* remove geodesic balls around random centres, each until a given share
of the area is gone. The part keeps the vertices outside the removed region (re-indexed in
their order) and the faces among them, on its largest connected component; its ground truth is
the whole shape's ``.vts`` with 0 (written; -1 in memory, :data:`MISSING`) on the template
points that were removed. A part is written at the scale of its whole shape, the whole at unit
area, so that matching them with ``scale: file`` (the workflow) or ``--scale file`` (``pcgau
match``) keeps their area ratio::

    from pcgau.synthetic.partial import write_partial_dataset
    write_partial_dataset("out/partial_faust", {"a": ("a.off", "a.vts"), ...}, seed=0)

``python -m pcgau.synthetic.partial FOLDER SRC_FOLDER`` writes such a dataset of ``faust_r/`` or
``tosca_r/`` (see :func:`main`).
"""

import glob
import os
import re

import numpy as np

from ..errors import InputError, run_tool
from ..geometry.correspondence import MISSING
from ..geometry.geodesics import geodesics_from
from ..geometry.laplacian import mass_vector, massmatrix
from ..geometry.mesh import face_areas, largest_component, normalize_area
from .dataset import write_off

#: the share of the area a cut removes is drawn in this range
REMOVE_RANGE = (0.2, 0.6)
KINDS = ("cut", "holes")


def submesh(V, F, keep):
    """The part of a mesh on the vertices where ``keep`` (n,) bool is true: the faces whose three
    vertices are kept, on their largest connected component.

    Returns V (n', 3), F (m', 3) and ids (n',) int64, the whole mesh's id of each kept vertex
    (in increasing order).
    """
    inside = np.asarray(keep, bool)[F].all(axis=1)
    used = np.unique(F[inside])
    remap = -np.ones(len(V), np.int64)
    remap[used] = np.arange(len(used))
    V2, F2, kept = largest_component(V[used], remap[F[inside]])
    return V2, F2, used[kept]


def _cut_at(values, area, remove):
    """Keep the vertices whose ``values`` are below the level that leaves ``remove`` of the area
    (lumped ``area`` per vertex) above it: (n,) bool."""
    order = np.argsort(values)[::-1]
    gone = np.cumsum(area[order]) <= remove * area.sum()
    keep = np.ones(len(values), bool)
    keep[order[gone]] = False
    return keep


def plane_cut(V, F, remove, direction):
    """Keep the vertices below a plane normal to ``direction`` (3,), removing ``remove`` of the area
    beyond it: :func:`submesh`'s (V, F, ids)."""
    area = mass_vector(massmatrix(V, F))
    return submesh(V, F, _cut_at(V @ np.asarray(direction, float), area, remove))


def holes(V, F, remove, centres):
    """Remove geodesic balls (along the edges) of one radius around ``centres`` (vertex ids),
    together ``remove`` of the area: :func:`submesh`'s (V, F, ids)."""
    area = mass_vector(massmatrix(V, F))
    d = geodesics_from(V, F, np.asarray(centres)).min(axis=1)
    return submesh(V, F, _cut_at(-d, area, remove))


def make_cut(V, F, kind, rng, n_holes=3, tries=20):
    """A part of (V, F) by ``kind`` (``cut`` or ``holes``) that removes a share of the area drawn
    from :data:`REMOVE_RANGE` with ``rng`` (a ``numpy.random.Generator``); a draw whose largest
    piece falls outside the range (the plane cut the body in two) is drawn again.

    Returns V (n', 3), F (m', 3), ids (n',) the whole mesh's vertex of each, and the share of the
    area removed.
    """
    if kind not in KINDS:
        raise InputError("kind", f"unknown cut {kind!r}; choose one of {', '.join(KINDS)}")
    total = face_areas(V, F).sum()
    lo, hi = REMOVE_RANGE
    for _ in range(tries):
        remove = rng.uniform(lo + 0.05, hi - 0.05)
        if kind == "cut":
            direction = rng.normal(size=3)
            part = plane_cut(V, F, remove, direction / np.linalg.norm(direction))
        else:
            part = holes(V, F, remove, rng.choice(len(V), n_holes, replace=False))
        removed = 1 - face_areas(part[0], part[1]).sum() / total
        if lo <= removed <= hi:
            return (*part, float(removed))
    raise InputError("cut", f"no {kind} removing {lo:.0%}..{hi:.0%} of the area in {tries} draws")


def partial_vts(vts, ids, n):
    """The ground truth of a part: the whole shape's template rows ``vts`` (R,) (0-based vertex
    ids of the whole mesh of ``n`` vertices, :data:`MISSING` on a row the whole lacks) as the
    part's vertex ids, :data:`MISSING` where the vertex was removed or the row was missing."""
    new = np.full(n, MISSING, np.int64)
    new[ids] = np.arange(len(ids))
    vts = np.asarray(vts)
    return np.where(vts == MISSING, MISSING, new[vts])  # new[-1] would be the last vertex's id


def write_vts_partial(path, rows):
    """Write template rows (R,) as a ``.vts`` file: 1-based ids, 0 where a row is :data:`MISSING`."""
    with open(path, "w", newline="\n") as fh:
        fh.write("".join(f"{int(i) + 1}\n" for i in rows))


def partial_shapes(whole, seed=0, kinds=KINDS):
    """Parts of whole shapes, one per shape and kind.

    ``whole``: ``{name: (V, F, vts)}``, each at any scale with its template rows (0-based).
    Returns ``{name: (V, F, vts)}``: every whole shape at unit area (its own name), and its parts
    ``<name>-<kind>`` at the same scale with their partial rows; and ``{part: removed area share}``.
    """
    rng = np.random.default_rng(seed)
    out, removed = {}, {}
    for name, (V, F, vts) in whole.items():
        V = normalize_area(V, F)
        out[name] = (V, F, np.asarray(vts))
        for kind in kinds:
            V2, F2, ids, share = make_cut(V, F, kind, rng)
            out[f"{name}-{kind}"] = (V2, F2, partial_vts(vts, ids, len(V)))
            removed[f"{name}-{kind}"] = share
    return out, removed


#: a partial-to-partial pair needs this share of the target's template points on the source too
MIN_OVERLAP = 0.5


def _overlap(rows_a, rows_b):
    """The share of the template points on part b that are on part a too."""
    on_b = rows_b != MISSING
    return float(np.mean(rows_a[on_b] != MISSING))


def partial_pairs(names, rows, kinds=KINDS):
    """The pairs of a partial dataset of ``names`` (whole shapes, in order) and the template rows
    of every part (``rows``: ``{part: (R,) with -1}``): ``{"full": [(whole, part), ...],
    "partial": [(part, part), ...]}``. Partial-to-full: each part of a shape with the next
    shape's whole of its class (source whole, target part). Partial-to-partial: each part with
    the first part of the following shapes of its class (the other kind first) that shares at
    least :data:`MIN_OVERLAP` of its template points (two parts that barely overlap have no map
    to find). A shape's class is its name without the trailing digits (TOSCA's ``michael3``:
    ``michael``; the ``.vts`` rows of TOSCA_r correspond only within a class)."""
    groups = {}
    for a in names:
        groups.setdefault(re.sub(r"\d+$", "", a), []).append(a)
    after = {a: g[i + 1 :] + g[:i] for g in groups.values() for i, a in enumerate(g)}
    full = [(after[a][0] if after[a] else a, f"{a}-{k}") for a in names for k in kinds]
    part = []
    for a in names:
        for i, k in enumerate(kinds):
            order = [f"{b}-{kk}" for b in after[a] for kk in kinds[i + 1 :] + kinds[: i + 1]]
            src = f"{a}-{k}"
            found = next((t for t in order if _overlap(rows[src], rows[t]) >= MIN_OVERLAP), None)
            if found:
                part.append((src, found))
    return {"full": full, "partial": part}


def write_partial_dataset(folder, whole, seed=0, kinds=KINDS):
    """Write :func:`partial_shapes` of ``whole`` into ``folder`` (created): ``NAME.off`` and
    ``NAME.vts`` per shape, ``pairs_full.txt``, ``pairs_partial.txt`` (:func:`partial_pairs`,
    tab-separated source and target) and ``pairs_all.txt`` (both), and ``removed.txt`` (the area share each part lost).

    ``whole``: ``{name: (V, F, vts)}``. Returns the names of the shapes written.
    """
    shapes, removed = partial_shapes(whole, seed, kinds)
    os.makedirs(folder, exist_ok=True)
    for name, (V, F, rows) in shapes.items():
        write_off(os.path.join(folder, name + ".off"), V, F)
        write_vts_partial(os.path.join(folder, name + ".vts"), rows)
    cases = partial_pairs(list(whole), {n: r for n, (_, _, r) in shapes.items()}, kinds)
    for case, pairs in dict(cases, all=cases["full"] + cases["partial"]).items():
        with open(os.path.join(folder, f"pairs_{case}.txt"), "w", newline="\n") as fh:
            fh.write("".join(f"{a}\t{b}\n" for a, b in pairs))
    with open(os.path.join(folder, "removed.txt"), "w", newline="\n") as fh:
        fh.write("".join(f"{name}\t{share:.4f}\n" for name, share in removed.items()))
    return list(shapes)


def make_partial_dataset(seed=0, n_poses=3, resolution=1000):
    """A small synthetic partial dataset in memory: the quadruped's poses
    (:func:`pcgau.synthetic.make_dataset`) and their cuts and holes (:func:`partial_shapes`)."""
    from .dataset import make_dataset

    return partial_shapes(make_dataset(seed, n_poses, 0, resolution), seed)


def read_whole(src, pattern="*.off", count=None):
    """Whole shapes of a folder with ``NAME.vts`` beside each mesh: ``{name: (V, F, vts)}``, the
    first ``count`` in name order (all when None)."""
    from ..geometry.correspondence import read_vts
    from ..geometry.load import load_mesh

    paths = sorted(glob.glob(os.path.join(src, pattern)))[:count]
    if not paths:
        raise InputError(src, f"no mesh matches {pattern}")
    out = {}
    missing = [p for p in paths if not os.path.isfile(os.path.splitext(p)[0] + ".vts")]
    if missing:
        raise InputError(missing[0], f"no {os.path.basename(os.path.splitext(missing[0])[0])}.vts beside it")
    for p in paths:
        V, F = load_mesh(p)
        out[os.path.splitext(os.path.basename(p))[0]] = (V, F, read_vts(os.path.splitext(p)[0] + ".vts", len(V)))
    return out


def main(argv=None):
    """``python -m pcgau.synthetic.partial OUT SRC [--pattern GLOB] [--count N] [--seed S]``: a
    partial dataset of the meshes of SRC (each with its ``.vts``) written into OUT."""
    import argparse

    p = argparse.ArgumentParser(prog="python -m pcgau.synthetic.partial", description=main.__doc__)
    p.add_argument("out", help="folder to write (never inside the repository)")
    p.add_argument("src", help="folder of whole meshes NAME.off with NAME.vts (faust_r, tosca_r)")
    p.add_argument("--pattern", default="*.off", help="glob of the meshes in SRC (default: %(default)s)")
    p.add_argument("--count", type=int, default=None, help="the first N meshes only")
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)

    def body():
        names = write_partial_dataset(args.out, read_whole(args.src, args.pattern, args.count), args.seed)
        print(f"{len(names)} shapes written to {args.out}")

    return run_tool(p.prog, body)


if __name__ == "__main__":
    raise SystemExit(main())
