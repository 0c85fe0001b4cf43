"""Choice of the q vertices that centre the Gaussians: farthest point sampling or random."""

import numpy as np

from .errors import InputError, check_positive_int

METHODS = ("euclidean", "geodesic", "random")


def fps_euclidean(V, q, start=0):
    """Farthest point sampling with Euclidean distance (the paper's choice).

    Starts at vertex ``start`` and adds, one at a time, the vertex farthest from those
    already chosen (ties: lowest index). Deterministic. Returns (q,) int64 vertex ids.
    """
    V = np.asarray(V, dtype=np.float64)
    q = check_positive_int("q", q, V.shape[0], "the number of vertices")
    chosen = np.empty(q, np.int64)
    chosen[0] = start
    dist = np.sum((V - V[start]) ** 2, axis=1)
    for i in range(1, q):
        chosen[i] = int(np.argmax(dist))
        np.minimum(dist, np.sum((V - V[chosen[i]]) ** 2, axis=1), out=dist)
    return chosen


def fps_geodesic(V, F, q, start=0):
    """Farthest point sampling with the edge-graph geodesic distance. Returns (q,) int64."""
    from scipy.sparse.csgraph import dijkstra

    from .geodesics import edge_graph

    q = check_positive_int("q", q, V.shape[0], "the number of vertices")
    G = edge_graph(V, F)
    chosen = np.empty(q, np.int64)
    chosen[0] = start
    dist = dijkstra(G, directed=False, indices=start)
    for i in range(1, q):
        chosen[i] = int(np.argmax(dist))
        np.minimum(dist, dijkstra(G, directed=False, indices=chosen[i]), out=dist)
    return chosen


def random_sample(n, q, seed=0):
    """``q`` distinct vertex ids drawn uniformly with a seeded generator. Returns (q,) int64."""
    q = check_positive_int("q", q, n, "the number of vertices")
    return np.random.default_rng(seed).choice(n, size=q, replace=False).astype(np.int64)


def sample_vertices(V, F, q, method="euclidean", seed=0):
    """Dispatch to one of :data:`METHODS` (``euclidean``, ``geodesic``, ``random``)."""
    if method == "euclidean":
        return fps_euclidean(V, q)
    if method == "geodesic":
        return fps_geodesic(V, F, q)
    if method == "random":
        return random_sample(len(V), q, seed)
    raise InputError("sampling", f"unknown method {method!r}; choose one of {', '.join(METHODS)}")
