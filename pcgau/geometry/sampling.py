"""Choice of the q vertices that centre the Gaussians: farthest point sampling or random."""

import numpy as np

from ..errors import InputError, check_positive_int
from .cloud import NEIGHBOURS

METHODS = ("euclidean", "geodesic", "random")


def fps_euclidean(V, q, start=0):
    """Farthest point sampling with Euclidean distance (the paper's choice).

    Starts at vertex ``start`` and adds, one at a time, the vertex farthest from those
    already chosen (ties: lowest index). Deterministic. Returns (q,) int64 vertex ids.
    """
    V = np.asarray(V, dtype=np.float64)
    q = check_positive_int("q", q, V.shape[0], "the number of vertices")
    X, Y, Z = (np.ascontiguousarray(V[:, i]) for i in range(3))  # one contiguous column each
    chosen = np.empty(q, np.int64)
    chosen[0] = start
    dist, d, t = np.empty(len(V)), np.empty(len(V)), np.empty(len(V))

    def squared_distances_to(c, out):  # (x - x_c)^2 + (y - y_c)^2 + (z - z_c)^2, in place
        np.subtract(X, X[c], out=out)
        np.multiply(out, out, out=out)
        for C in (Y, Z):
            np.subtract(C, C[c], out=t)
            np.multiply(t, t, out=t)
            out += t
        return out

    squared_distances_to(start, dist)
    for i in range(1, q):
        chosen[i] = int(np.argmax(dist))
        np.minimum(dist, squared_distances_to(chosen[i], d), out=dist)
    return chosen


def fps_geodesic(V, F, q, start=0, neighbours=NEIGHBOURS):
    """Farthest point sampling with the edge-graph geodesic distance (a point cloud's: its
    ``neighbours``-nearest-neighbour graph). Returns (q,) int64."""
    from scipy.sparse.csgraph import dijkstra

    from .geodesics import edge_graph

    q = check_positive_int("q", q, V.shape[0], "the number of vertices")
    G = edge_graph(V, F, neighbours)
    chosen = np.empty(q, np.int64)
    chosen[0] = start
    dist = dijkstra(G, directed=True, indices=start)
    for i in range(1, q):
        chosen[i] = int(np.argmax(dist))
        np.minimum(dist, dijkstra(G, directed=True, indices=chosen[i]), out=dist)
    return chosen


def random_sample(n, q, seed=0):
    """``q`` distinct vertex ids drawn uniformly with a seeded generator. Returns (q,) int64."""
    q = check_positive_int("q", q, n, "the number of vertices")
    return np.random.default_rng(seed).choice(n, size=q, replace=False).astype(np.int64)


def sample_vertices(V, F, q, method="euclidean", seed=0, neighbours=NEIGHBOURS):
    """Dispatch to one of :data:`METHODS` (``euclidean``, ``geodesic``, ``random``; ``neighbours``:
    a point cloud's neighbour graph's k, of ``geodesic``)."""
    if method == "euclidean":
        return fps_euclidean(V, q)
    if method == "geodesic":
        return fps_geodesic(V, F, q, neighbours=neighbours)
    if method == "random":
        return random_sample(len(V), q, seed)
    raise InputError("sampling", f"unknown method {method!r}; choose one of {', '.join(METHODS)}")
