"""Geodesic distances: by default, as in the paper, shortest paths along mesh edges.

One function, :func:`geodesics_from`, computes them from sources with one of three backends
(:data:`METHODS`): ``edges`` (Dijkstra on the edge graph, the paper's), ``heat`` (the heat
method) and ``exact`` (exact polyhedral geodesics), the last two in
:mod:`pcgau.geometry.surface_geodesics`. The searches are split over forked worker processes
(scipy's Dijkstra and the backends hold the GIL, so threads would not help); each worker writes
its columns straight into a shared mapping.
"""

import mmap
import multiprocessing as mp
import os

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import dijkstra

from ..errors import InputError
from .cloud import NEIGHBOURS, is_cloud, knn_graph
from .mesh import boundary_edges, surface_area

METHODS = ("edges", "heat", "exact")
"""The geodesics backends: along the edges (the paper's), by the heat method, exact."""

BASIS_METHODS = ("auto", *METHODS)
"""The backends of PC-GAU's Gaussians: ``auto`` is ``heat`` on a mesh and ``edges`` (the
neighbour graph) on a point cloud (:func:`basis_backend`; docs/benchmarks.md, docs/pointclouds.md)."""


def basis_backend(method, F):
    """The backend :data:`BASIS_METHODS`' ``method`` stands for on a shape of faces ``F``."""
    if method not in BASIS_METHODS:
        raise InputError("geodesics", f"must be one of {', '.join(BASIS_METHODS)}, got {method!r}")
    if method != "auto":
        return method
    return "edges" if is_cloud(F) else "heat"


def check_method(method, key="geodesics"):
    """``method`` if it is one of :data:`METHODS`, else :class:`InputError` naming ``key``."""
    if method not in METHODS:
        raise InputError(key, f"must be one of {', '.join(METHODS)}, got {method!r}")
    return method


def boundary_distance(V, F):
    """(n,) distance along the mesh's edges from each vertex to its boundary (the rim of a cut
    or of holes, :func:`~pcgau.geometry.mesh.boundary_edges`); inf everywhere on a closed mesh or
    a point cloud."""
    rim = np.unique(boundary_edges(F))
    if not len(rim):
        return np.full(len(V), np.inf)
    return dijkstra(edge_graph(V, F), directed=True, indices=rim, min_only=True)


def edge_graph(V, F, neighbours=NEIGHBOURS):
    """Symmetric sparse graph of the mesh edges weighted by Euclidean length, (n, n) csr.

    It holds both directions of every edge, so the searches on it (and on its subgraphs) call
    scipy's Dijkstra with ``directed=True``: the same distances, without the undirected mode's
    second pass over the transpose (about 12% faster). A point cloud's (no faces): its symmetric
    ``neighbours``-nearest-neighbour graph (:func:`pcgau.geometry.cloud.knn_graph`; a mesh
    ignores ``neighbours``)."""
    if is_cloud(F):
        return knn_graph(V, neighbours)
    n = V.shape[0]
    E = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    E = np.sort(E, axis=1)
    keys = np.unique(E[:, 0] * n + E[:, 1])  # the edges in row order, as unique(axis=0), 10x faster
    E = np.column_stack([keys // n, keys % n])
    w = np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1)
    G = sp.coo_matrix((w, (E[:, 0], E[:, 1])), shape=(n, n)).tocsr()
    return (G + G.T).tocsr()


def default_workers():
    """Cores this process may use (respects CPU affinity and ``PCGAU_WORKERS``)."""
    env = os.environ.get("PCGAU_WORKERS")
    if env:
        return max(1, int(env))
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


_SHARED = None  # (fill function, output array): what the forked workers inherit


def _edge_filler(G):
    def fill(out, sources, col0, limit):
        for start in range(0, len(sources), 64):
            block = sources[start : start + 64]
            out[:, col0 + start : col0 + start + len(block)] = dijkstra(G, directed=True, indices=block, limit=limit).T

    return fill


def _worker(args):
    col0, sources, limit = args
    fill, out = _SHARED
    fill(out, sources, col0, limit)


def geodesics_from(
    V, F, sources, dtype=np.float64, workers=None, graph=None, limit=np.inf, method="edges", neighbours=NEIGHBOURS
):
    """Geodesic distance from each source to every vertex (along the edges by default).

    Parameters
    ----------
    V : (n, 3) float64, F : (m, 3) int64
    sources : (q,) int vertex ids
    dtype : float64 (default) or float32 (halves memory; used for stored evaluation matrices)
    workers : processes to use (default: the cores available)
    graph : the mesh's :func:`edge_graph`, if already built (``edges``: then V, F are not read)
    limit : stop each search at this distance (farther vertices get ``inf``)
    method : ``edges`` (Dijkstra on the edge graph), ``heat`` or ``exact`` (:data:`METHODS`)
    neighbours : a point cloud's k of its neighbour graph (``edges``; :func:`edge_graph`)

    Returns
    -------
    D : (n, q) array, ``D[i, j]`` = distance from vertex ``sources[j]`` to vertex ``i``.
        Unreachable vertices (disconnected mesh, or beyond ``limit``) are ``inf``.
    """
    global _SHARED
    sources = np.asarray(sources, dtype=np.int64)
    if check_method(method, "method") == "edges":
        G = edge_graph(V, F, neighbours) if graph is None else graph
        fill, n = _edge_filler(G), G.shape[0]
    else:
        from .surface_geodesics import row_filler

        fill, n = row_filler(V, F, method), len(V)
    q = len(sources)
    workers = min(workers or default_workers(), max(1, q // 32))
    if workers <= 1 or "fork" not in mp.get_all_start_methods():
        D = np.empty((n, q), dtype=dtype)
        fill(D, sources, 0, limit)
        return D
    # an anonymous shared mapping: the forked workers write their columns into it, and it is
    # the result (no copy; it is unmapped with the array)
    buf = mmap.mmap(-1, max(1, n * q * np.dtype(dtype).itemsize))
    D = np.frombuffer(buf, dtype=dtype, count=n * q).reshape(n, q)
    bounds = np.linspace(0, q, 4 * workers + 1).astype(int)
    tasks = [(int(a), sources[a:b], limit) for a, b in zip(bounds[:-1], bounds[1:]) if b > a]
    try:
        _SHARED = (fill, D)
        with mp.get_context("fork").Pool(workers) as pool:
            pool.map(_worker, tasks, chunksize=1)
    finally:
        _SHARED = None
    return D


def geodesic_matrix(V, F, dtype=np.float32, workers=None, method="edges"):
    """Full (n, n) matrix of geodesic distances (float32 by default; ``method`` as in
    :func:`geodesics_from`): ``D[i, j]`` from vertex j to vertex i."""
    return geodesics_from(V, F, np.arange(V.shape[0]), dtype=dtype, workers=workers, method=method)


def geodesic_pairs(V, F, a, b, workers=None, graph=None, method="edges"):
    """The distances ``d(a[i], b[i])`` without an n x n matrix (``method`` as in :func:`geodesics_from`;
    heat, exact: :func:`pcgau.geometry.surface_geodesics.pair_distances`). Along the edges: most
    pairs of an evaluation are close (a map's errors are small), so each pair is first searched by
    a Dijkstra bounded at a radius a little above its Euclidean distance (a lower bound of the
    geodesic one), on the small subgraph of the vertices within that radius of a cell of nearby
    sources. A path of length at most ``r`` never leaves that subgraph, so every distance found
    within its radius is exact. Pairs not found get twice the radius, and so on; once a radius
    nears the size of the mesh, the last pairs get unbounded searches on the whole graph. The
    cost follows the errors: about one small ball per pair.

    Returns (len(a),) float64 (``inf`` for pairs in different connected components).
    """
    a = np.asarray(a, dtype=np.int64)
    b = np.asarray(b, dtype=np.int64)
    if check_method(method, "method") != "edges":
        from .surface_geodesics import pair_distances

        return pair_distances(V, F, a, b, method)
    G = edge_graph(V, F) if graph is None else graph
    out = np.where(a == b, 0.0, np.inf)
    todo = np.flatnonzero(a != b)
    if len(todo) == 0:
        return out
    h = float(np.median(G.data))  # the unit of the radii: a typical edge
    extent = float(np.ptp(V, axis=0).max())
    # cells of sources at least as wide as the radius, and large enough that there are only
    # a few hundred of them (each costs one pass over V and one Dijkstra call)
    area = surface_area(V, F)
    cell = float(np.sqrt(area / 300.0))
    # radius of each pair: 1.5 times its Euclidean distance, rounded up to h * 2^j so that
    # pairs share searches (a pair not found within its radius gets the next level)
    need = 1.5 * np.linalg.norm(V[a[todo]] - V[b[todo]], axis=1)
    level = np.ceil(np.log2(np.maximum(need / h, 1.0))).astype(int)
    while len(todo):
        radius = h * 2.0**level
        if radius.min() >= extent / 3:
            break
        found = np.full(len(todo), np.inf)
        for j in np.unique(level[radius < extent / 3]):
            sel = np.flatnonzero(level == j)
            r = h * 2.0**j
            found[sel] = _bounded_local(V, G, a[todo[sel]], b[todo[sel]], r, max(r, cell))
        out[todo] = found
        left = ~np.isfinite(found)
        todo, level = todo[left], level[left] + 1
    if len(todo):
        out[todo] = _unbounded(V, F, G, a[todo], b[todo], workers)
    return out


def nearest_distances(V, F, sources, t, graph=None):
    """The ``t`` smallest edge-graph distances from each source (the source itself first, at
    0), exactly, without a full search: each source is searched by a Dijkstra bounded at a
    radius of two typical edges, on the subgraph within that radius of its cell of sources;
    sources with fewer than ``t`` vertices within it get twice the radius, and so on (a path
    of length at most ``r`` never leaves that subgraph, so every distance within ``r`` is exact).

    Returns (len(sources), t) float64, ascending along each row; ``inf`` where a source's
    connected component has fewer than ``t`` vertices.
    """
    sources = np.asarray(sources, dtype=np.int64)
    G = edge_graph(V, F) if graph is None else graph
    t = min(int(t), G.shape[0])
    out = np.full((len(sources), t), np.inf)
    h = float(np.median(G.data)) if G.nnz else 1.0
    extent = float(np.ptp(V, axis=0).max())
    cell = float(np.sqrt(surface_area(V, F) / 300.0))
    todo, radius = np.arange(len(sources)), 2.0 * h
    while len(todo) and radius < extent:
        rows = np.full((len(todo), t), np.inf)
        for sel, _, D in _local_searches(V, G, sources[todo], radius, max(radius, cell)):
            if D.shape[1] < t:
                D = np.pad(D, ((0, 0), (0, t - D.shape[1])), constant_values=np.inf)
            rows[sel] = np.sort(np.partition(D, t - 1, axis=1)[:, :t], axis=1)
        done = np.isfinite(rows[:, -1])
        out[todo[done]] = rows[done]
        todo, radius = todo[~done], 2.0 * radius
    if len(todo):  # sources whose t-th nearest vertex is farther than the mesh's extent
        D = dijkstra(G, directed=True, indices=sources[todo])
        out[todo] = np.sort(np.partition(D, t - 1, axis=1)[:, :t], axis=1)
    return out


class _Grid:
    """The vertices of ``V`` bucketed in cubes of ``side`` (from the lowest corner of ``V``), to
    find the vertices near a cube without a pass over all of them."""

    def __init__(self, V, side):
        self.V, self.side, self.lo = V, float(side), V.min(axis=0)
        cube = self.cube_of(V)
        self.dims = cube.max(axis=0) + 1
        key = self._key(cube)
        self.order = np.argsort(key, kind="stable")
        self.keys = key[self.order]

    def cube_of(self, points):
        return np.floor((points - self.lo) / self.side).astype(np.int64)

    def _key(self, cube):
        return (cube[..., 0] * self.dims[1] + cube[..., 1]) * self.dims[2] + cube[..., 2]

    def cells(self, a):
        """The positions of the vertex ids ``a`` grouped by the cube they lie in: a list of arrays."""
        key = self._key(self.cube_of(self.V[a]))
        order = np.argsort(key, kind="stable")
        return np.split(order, np.flatnonzero(np.diff(key[order])) + 1)

    def within(self, points, radius):
        """The vertex ids (ascending) inside the box of ``points`` grown by ``radius``: a
        superset of every vertex within Euclidean (so also geodesic) distance ``radius`` of one
        of them. Only the cubes the box overlaps are looked at (``cube_of`` is monotone, so a
        vertex in the box lies in a cube between those of the box's corners)."""
        box_lo, box_hi = points.min(axis=0) - radius, points.max(axis=0) + radius
        lo = np.maximum(self.cube_of(box_lo), 0)
        hi = np.minimum(self.cube_of(box_hi), self.dims - 1)
        xs, ys = np.arange(lo[0], hi[0] + 1), np.arange(lo[1], hi[1] + 1)
        rows = ((xs[:, None] * self.dims[1] + ys[None, :]) * self.dims[2]).ravel()
        runs = np.searchsorted(self.keys, rows[:, None] + [lo[2], hi[2] + 1])  # one z-run per (x, y)
        cand = np.concatenate([self.order[i:j] for i, j in runs] + [np.empty(0, np.int64)])
        P = self.V[cand]
        return np.sort(cand[np.all((P >= box_lo) & (P <= box_hi), axis=1)])


def _subgraph(G, sub, local):
    """``G[sub][:, sub]`` for ascending ``sub`` (``local`` maps ``sub`` to 0..len(sub)-1 and every
    other vertex to -1), without scipy's general fancy indexing: the same CSR arrays."""
    starts, counts = G.indptr[sub], np.diff(G.indptr)[sub]
    total = int(counts.sum())
    row = np.repeat(np.arange(len(sub)), counts)
    idx = np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts) + np.repeat(starts, counts)
    cols = local[G.indices[idx]]
    keep = cols >= 0
    indptr = np.zeros(len(sub) + 1, dtype=G.indptr.dtype)
    np.cumsum(np.bincount(row[keep], minlength=len(sub)), out=indptr[1:])
    return sp.csr_matrix((G.data[idx[keep]], cols[keep].astype(G.indices.dtype), indptr), shape=(len(sub), len(sub)))


def _local_searches(V, G, a, radius, side):
    """For each cell of the sources ``a`` (cubes of ``side``): ``(sel, local, D)``, the positions
    ``sel`` of its sources in ``a`` and their Dijkstra rows ``D`` bounded at the cell's radius,
    on the subgraph of the vertices within that radius of the cell; ``local`` maps a vertex id to
    its column of ``D`` (-1 outside the subgraph; valid until the next cell). ``radius``: a
    scalar, or one per source (a cell is searched to the largest of its sources')."""
    radius = np.broadcast_to(np.asarray(radius, dtype=np.float64), (len(a),))
    local = np.full(G.shape[0], -1, dtype=np.int64)
    grid = _Grid(V, side)
    for sel in grid.cells(a):
        r = float(radius[sel].max())
        sub = grid.within(V[a[sel]], r)
        local[sub] = np.arange(len(sub))
        Gs = _subgraph(G, sub, local)
        block = max(1, int(2e8 // (8 * len(sub))))
        for start in range(0, len(sel), block):
            part = sel[start : start + block]
            yield part, local, dijkstra(Gs, directed=True, indices=local[a[part]], limit=r)
        local[sub] = -1


def _bounded_local(V, G, a, b, radius, side):
    """``d(a[i], b[i])`` where it is at most ``radius`` (else ``inf``): the sources are grouped
    in cubes of ``side``, each searched on the subgraph within ``radius`` of its cube."""
    out = np.full(len(a), np.inf)
    local = np.full(G.shape[0], -1, dtype=np.int64)
    grid = _Grid(V, side)
    for sel in grid.cells(a):
        sub = grid.within(V[a[sel]], radius)
        local[sub] = np.arange(len(sub))
        Gs = _subgraph(G, sub, local)
        uniq, inv = np.unique(a[sel], return_inverse=True)
        inv = inv.ravel()
        lb = local[b[sel]]
        block = max(1, int(2e8 // (8 * len(sub))))
        for start in range(0, len(uniq), block):
            mine = np.flatnonzero((inv >= start) & (inv < start + block) & (lb >= 0))
            if len(mine) == 0:
                continue
            D = dijkstra(Gs, directed=True, indices=local[uniq[start : start + block]], limit=radius)
            out[sel[mine]] = D[inv[mine] - start, lb[mine]]
        local[sub] = -1
    out[out > radius] = np.inf
    return out


def _unbounded(V, F, G, a, b, workers):
    """``d(a[i], b[i])`` by full Dijkstra searches from the unique ``a``, in ~200 MB blocks."""
    out = np.empty(len(a))
    uniq, inv = np.unique(a, return_inverse=True)
    inv = inv.ravel()
    block = max(64, int(2e8 // (8 * G.shape[0])))
    for start in range(0, len(uniq), block):
        sel = np.flatnonzero((inv >= start) & (inv < start + block))
        D = geodesics_from(V, F, uniq[start : start + block], workers=workers, graph=G)
        out[sel] = D[b[sel], inv[sel] - start]
    return out


def require_finite(D, name="mesh"):
    """Raise :class:`InputError` if a distance matrix holds ``inf`` (disconnected mesh)."""
    if not np.isfinite(D).all():
        raise InputError(
            name,
            "mesh is disconnected: some vertices cannot be reached along edges; "
            "use its largest component (pcgau --largest-component, load_shape(largest=True))",
        )
