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


def _worker(args):
    name, shape, dtype, col0, sources = args
    shm = shared_memory.SharedMemory(name=name)
    try:
        out = np.ndarray(shape, dtype=dtype, buffer=shm.buf)
        for start in range(0, len(sources), 64):
            block = sources[start:start + 64]
            out[:, col0 + start:col0 + start + len(block)] = dijkstra(_GRAPH, directed=False, indices=block).T
    finally:
        shm.close()
    return None


def geodesics_from(V, F, sources, dtype=np.float64, workers=None, graph=None):
    """Edge-graph geodesic distance from each source to every vertex.

    Parameters
    ----------
    V : (n, 3) float64, F : (m, 3) int64
    sources : (q,) int vertex ids
    dtype : float64 (default) or float32 (halves memory; used for stored evaluation matrices)
    workers : processes to use (default: the cores available)

    Returns
    -------
    D : (n, q) array, ``D[i, j]`` = distance from vertex ``sources[j]`` to vertex ``i``.
        Unreachable vertices (disconnected mesh) are ``inf``.
    """
    global _GRAPH
    sources = np.asarray(sources, dtype=np.int64)
    G = edge_graph(V, F) if graph is None else graph
    n, q = G.shape[0], len(sources)
    workers = min(workers or default_workers(), max(1, q // 32))
    if workers <= 1 or "fork" not in mp.get_all_start_methods():
        D = np.empty((n, q), dtype=dtype)
        for start in range(0, q, 64):
            block = sources[start:start + 64]
            D[:, start:start + len(block)] = dijkstra(G, directed=False, indices=block).T
        return D
    itemsize = np.dtype(dtype).itemsize
    shm = shared_memory.SharedMemory(create=True, size=max(1, n * q * itemsize))
    try:
        _GRAPH = G
        bounds = np.linspace(0, q, 4 * workers + 1).astype(int)
        tasks = [(shm.name, (n, q), np.dtype(dtype).str, int(a), sources[a:b]) for a, b in zip(bounds[:-1], bounds[1:]) if b > a]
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
    """Distances ``d(a[i], b[i])`` without an n x n matrix: Dijkstra from the unique ``a``.

    Memory is bounded by processing the unique sources in blocks. Returns (len(a),) float64.
    """
    a = np.asarray(a, dtype=np.int64)
    b = np.asarray(b, dtype=np.int64)
    G = edge_graph(V, F) if graph is None else graph
    uniq, inv = np.unique(a, return_inverse=True)
    out = np.empty(len(a))
    block = max(1, int(2e8 // (8 * G.shape[0])))  # about 200 MB of distances at a time
    order = np.argsort(inv, kind="stable")
    bounds = np.searchsorted(inv[order], np.arange(0, len(uniq) + block, block))
    for bi, start in enumerate(range(0, len(uniq), block)):
        D = geodesics_from(V, F, uniq[start:start + block], workers=workers, graph=G)  # (n, block)
        sel = order[bounds[bi]:bounds[bi + 1]]
        out[sel] = D[b[sel], inv[sel] - start]
    return out


def require_finite(D, name="mesh"):
    """Raise :class:`InputError` if a distance matrix holds ``inf`` (disconnected mesh)."""
    if not np.isfinite(D).all():
        raise InputError(name, "mesh is disconnected: some vertices cannot be reached along edges; "
                         "use its largest component (--largest-component / largest_component: true)")
