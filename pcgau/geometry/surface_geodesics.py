"""Geodesic distances across the surface, not along the edges: the heat method and exact ones.

Two backends of :func:`pcgau.geometry.geodesics.geodesics_from` (``method="heat"``, ``"exact"``):

- ``heat``: the heat method of Crane et al. (2013), potpourri3d's
  ``MeshHeatMethodDistanceSolver`` (the intrinsic Delaunay "robust" Laplacian, the time step
  its default, the mean edge length squared). The solver is factored once per mesh; a source
  then costs a few back-substitutions (about 2 ms at 5k vertices). An approximation: on a
  5k-vertex FAUST_r mesh its distances are 1.8% off the exact ones on average, the edge
  graph's 5.2% (benchmarks/results.md). A point cloud's (no faces): potpourri3d's
  ``PointCloudHeatSolver`` (Sharp & Crane 2020, the heat method on the tufted Laplacian of the
  points' local triangulations, its 30 neighbours and time step its defaults), factored once too;
  on the cloud of the 5k vertices of FAUST_r's tr_reg_080 its distances from vertex 0 are 0.5%
  off the mesh's heat ones on average, the 10-nearest-neighbour graph's 1.1%.
- ``exact``: the exact polyhedral geodesics of Mitchell, Mount and Papadimitriou (1987) in
  Surazhsky et al.'s implementation, through ``gdist`` (PyPI ``tvb-gdist``), about 75 ms a
  source at 5k vertices; a search given targets stops once they are reached.

Neither holds the GIL-free parallelism of a thread pool, so the rows are split over forked
processes exactly as the edge-graph searches are (:func:`pcgau.geometry.geodesics.geodesics_from`).
"""

import numpy as np

from ..errors import InputError
from .cloud import is_cloud

HEAT, EXACT = "heat", "exact"


def _need_faces(F, method):
    """Refuse a point cloud (:class:`InputError`) for the ``exact`` backend: it works across
    triangles (the heat method has a point cloud's own solver, :func:`heat_solver`)."""
    if method == EXACT and is_cloud(F):
        raise InputError(
            "geodesics",
            f"{method!r} needs triangles; a point cloud's geodesics are 'edges' (its neighbour graph) or 'heat'",
        )


def row_filler(V, F, method):
    """``fill(out, sources, col0, limit)``: writes the distances from ``sources[j]`` into the
    column ``col0 + j`` of ``out`` (n, q), ``inf`` beyond ``limit``; the solver of ``method``
    is made here, once, before any process is forked."""
    _need_faces(F, method)
    V = np.ascontiguousarray(V, dtype=np.float64)
    if method == HEAT:
        solver = heat_solver(V, F)

        def row(s, limit):
            return np.maximum(solver.compute_distance(int(s)), 0.0)

    elif method == EXACT:
        import gdist

        F32 = np.ascontiguousarray(F, dtype=np.int32)

        def row(s, limit):
            return _exact(gdist, V, F32, s, None, limit)

    else:
        raise ValueError(f"unknown geodesics backend {method!r}")

    def fill(out, sources, col0, limit):
        for j, s in enumerate(sources):
            d = row(s, limit)
            d[d > limit] = np.inf
            out[:, col0 + j] = d

    return fill


def heat_solver(V, F):
    """potpourri3d's heat-method solver of the mesh (robust intrinsic Laplacian) or of the point
    cloud (no faces: its tufted Laplacian), factored: its ``compute_distance(s)`` gives the (n,)
    distances from vertex ``s``."""
    import potpourri3d as pp3d

    V = np.ascontiguousarray(V, np.float64)
    if not is_cloud(F):
        return pp3d.MeshHeatMethodDistanceSolver(V, np.ascontiguousarray(F, np.int64))
    solver = pp3d.PointCloudHeatSolver(V)
    solver.compute_distance(0)  # it factors on its first search: here, once, not in every forked worker
    return solver


def _exact(gdist, V, F32, s, targets, limit):
    """The exact distances (gdist) from vertex ``s`` (to ``targets``, or every vertex), float64;
    vertices it did not reach (beyond ``limit``, another component) are ``inf``."""
    kwargs = {} if not np.isfinite(limit) else {"max_distance": float(limit)}
    if targets is not None:
        kwargs["target_indices"] = np.asarray(targets, dtype=np.int32)
    d = gdist.compute_gdist(V, F32, source_indices=np.array([s], dtype=np.int32), **kwargs)
    d = np.asarray(d, dtype=np.float64)
    d[d >= 1e100] = np.inf  # gdist's "infinity" (GDIST_INF = numpy's max float)
    return d


def pair_distances(V, F, a, b, method):
    """``d(a[i], b[i])`` with the ``heat`` or ``exact`` backend, without an n x n matrix: one
    search per distinct source (the exact one stops at that source's targets).

    Returns (len(a),) float64."""
    _need_faces(F, method)
    a, b = np.asarray(a, dtype=np.int64), np.asarray(b, dtype=np.int64)
    out = np.zeros(len(a))
    uniq, inv = np.unique(a, return_inverse=True)
    inv = inv.ravel()
    order = np.argsort(inv, kind="stable")
    groups = np.split(order, np.cumsum(np.bincount(inv, minlength=len(uniq)))[:-1])
    V = np.ascontiguousarray(V, dtype=np.float64)
    if method == HEAT:
        solver = heat_solver(V, F)
        for s, sel in zip(uniq, groups):
            out[sel] = np.maximum(solver.compute_distance(int(s))[b[sel]], 0.0)
        return out
    import gdist

    F32 = np.ascontiguousarray(F, dtype=np.int32)
    for s, sel in zip(uniq, groups):
        targets, where = np.unique(b[sel], return_inverse=True)
        out[sel] = _exact(gdist, V, F32, s, targets, np.inf)[where.ravel()]
    return out
