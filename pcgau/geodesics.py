"""Geodesic distances approximated, as in the paper, by shortest paths along mesh edges.

The q Dijkstra runs are split over worker processes (scipy's Dijkstra holds the GIL, so
threads would not help); each worker writes its columns straight into shared memory.
"""

import multiprocessing as mp
import os
from multiprocessing import shared_memory

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import dijkstra

from .errors import InputError


def edge_graph(V, F):
    """Symmetric sparse graph of the mesh edges weighted by Euclidean length, (n, n) csr."""
    n = V.shape[0]
    E = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    E = np.unique(np.sort(E, axis=1), axis=0)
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


_GRAPH = None


def _fill(out, G, sources, col0, limit):
    for start in range(0, len(sources), 64):
        block = sources[start:start + 64]
        out[:, col0 + start:col0 + start + len(block)] = dijkstra(G, directed=False, indices=block, limit=limit).T


def _worker(args):
    name, shape, dtype, col0, sources, limit = args
    shm = shared_memory.SharedMemory(name=name)
    try:
        _fill(np.ndarray(shape, dtype=dtype, buffer=shm.buf), _GRAPH, sources, col0, limit)
    finally:
        shm.close()
    return None


def geodesics_from(V, F, sources, dtype=np.float64, workers=None, graph=None, limit=np.inf):
    """Edge-graph geodesic distance from each source to every vertex.

    Parameters
    ----------
    V : (n, 3) float64, F : (m, 3) int64
    sources : (q,) int vertex ids
    dtype : float64 (default) or float32 (halves memory; used for stored evaluation matrices)
    workers : processes to use (default: the cores available)
    graph : the mesh's :func:`edge_graph`, if already built (then V, F are not read)
    limit : stop each search at this distance (farther vertices get ``inf``)

    Returns
    -------
    D : (n, q) array, ``D[i, j]`` = distance from vertex ``sources[j]`` to vertex ``i``.
        Unreachable vertices (disconnected mesh, or beyond ``limit``) are ``inf``.
    """
    global _GRAPH
    sources = np.asarray(sources, dtype=np.int64)
    G = edge_graph(V, F) if graph is None else graph
    n, q = G.shape[0], len(sources)
    workers = min(workers or default_workers(), max(1, q // 32))
    if workers <= 1 or "fork" not in mp.get_all_start_methods():
        D = np.empty((n, q), dtype=dtype)
        _fill(D, G, sources, 0, limit)
        return D
    itemsize = np.dtype(dtype).itemsize
    shm = shared_memory.SharedMemory(create=True, size=max(1, n * q * itemsize))
    try:
        _GRAPH = G
        bounds = np.linspace(0, q, 4 * workers + 1).astype(int)
        tasks = [(shm.name, (n, q), np.dtype(dtype).str, int(a), sources[a:b], limit) for a, b in zip(bounds[:-1], bounds[1:]) if b > a]
        with mp.get_context("fork").Pool(workers) as pool:
            pool.map(_worker, tasks, chunksize=1)
        D = np.ndarray((n, q), dtype=dtype, buffer=shm.buf).copy()
    finally:
        _GRAPH = None
        shm.close()
        shm.unlink()
    return D


def geodesic_matrix(V, F, dtype=np.float32, workers=None):
    """Full (n, n) matrix of edge-graph geodesic distances (float32 by default)."""
    return geodesics_from(V, F, np.arange(V.shape[0]), dtype=dtype, workers=workers)


def geodesic_pairs(V, F, a, b, workers=None, graph=None):
    """Exact distances ``d(a[i], b[i])`` without an n x n matrix.

    Most pairs of an evaluation are close (a map's errors are small), so a first pass runs a
    Dijkstra bounded at twice the 95th percentile of the pairs' Euclidean distances (a lower
    bound of the geodesic one) from each unique ``a``; the few pairs found beyond that bound
    get an unbounded Dijkstra. Sources are processed in blocks of about 200 MB.
    Returns (len(a),) float64.
    """
    a = np.asarray(a, dtype=np.int64)
    b = np.asarray(b, dtype=np.int64)
    G = edge_graph(V, F) if graph is None else graph
    out = np.full(len(a), np.inf)
    if len(a) == 0:
        return out
    euclid = np.linalg.norm(V[a] - V[b], axis=1)
    limit = 2.0 * np.quantile(euclid, 0.95) + 2.0 * G.data.max()
    for bound in (limit, np.inf):
        todo = np.flatnonzero(~np.isfinite(out))
        if len(todo) == 0:
            break
        uniq, inv = np.unique(a[todo], return_inverse=True)
        block = max(64, int(2e8 // (8 * G.shape[0])))
        for start in range(0, len(uniq), block):
            sel = todo[(inv >= start) & (inv < start + block)]
            cols = np.searchsorted(uniq, a[sel]) - start
            D = geodesics_from(V, F, uniq[start:start + block], workers=workers, graph=G, limit=bound)
            out[sel] = D[b[sel], cols]
    return out


def require_finite(D, name="mesh"):
    """Raise :class:`InputError` if a distance matrix holds ``inf`` (disconnected mesh)."""
    if not np.isfinite(D).all():
        raise InputError(name, "mesh is disconnected: some vertices cannot be reached along edges; "
                         "use its largest component (--largest-component / largest_component: true)")
