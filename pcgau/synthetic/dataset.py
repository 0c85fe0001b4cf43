"""The synthetic dataset: the template (:func:`make_template`), its poses and its remeshed
poses with their ground truth (:func:`make_dataset`), written as ``NAME.off`` and ``NAME.vts``
files (:func:`write_dataset`).
"""

import os

import numpy as np

from ..errors import InputError, check_positive_int
from ..geometry.mesh import validate_mesh
from .body import make_body
from .meshing import grid_spacing, implicit_mesh, remesh_to_count
from .poses import deform, draw_pose

DEFAULT_RESOLUTION = 3000  # vertices of the template (approximately)
REMESH_RATIOS = (0.75, 1.25, 0.6, 1.35)  # vertex count of remesh j relative to the template
MIN_RESOLUTION = 1000


def _check_resolution(resolution):
    resolution = check_positive_int("resolution", resolution)
    if resolution < MIN_RESOLUTION:
        raise InputError(
            "resolution", f"must be at least {MIN_RESOLUTION} vertices to resolve the thin limbs, got {resolution}"
        )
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
        V2, F2 = remesh_to_count(
            deform(V0, body, angles, p, seed), F0, round(REMESH_RATIOS[j % len(REMESH_RATIOS)] * V.shape[0])
        )
        validate_mesh(V2, F2, f"remesh{j}")
        shapes[f"remesh{j}"] = (V2, F2, nearest_vertices(X, V2))
    return shapes


def off_text(V, F):
    """An OFF file's text with fixed formatting (``%.9g``), so equal arrays give equal bytes."""
    lines = ["OFF", f"{len(V)} {len(F)} 0"]
    lines += [f"{x:.9g} {y:.9g} {z:.9g}" for x, y, z in np.asarray(V, np.float64)]
    lines += [f"3 {a:d} {b:d} {c:d}" for a, b, c in np.asarray(F, np.int64)]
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
