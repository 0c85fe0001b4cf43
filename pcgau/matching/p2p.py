"""Conversions between point-wise and functional maps: a point-wise map from C by nearest
neighbours in the embedding space (:func:`p2p_from_fmap`), and C from a point-wise map by
projection (:func:`fmap_from_p2p`)."""

import numpy as np

from ..errors import InputError
from ..geometry.laplacian import mass_vector

#: up to this many (query, point) pairs the blocked product is used; above it, the pruned
#: search (on FAUST, 6890^2 pairs, the two take about the same time)
BRUTE_PAIRS = 100_000_000


def _brute(X, Y, chunk_bytes=8 << 20):
    """Exact nearest neighbours by blocked matrix products, in float32 with a float64 re-check.

    The squared distance minus the per-query constant ``|y|^2``, ``|x|^2 - 2 x.y``, is one
    float32 BLAS product of ``[y, 1]`` and ``[-2x, |x|^2]`` per block of about 8 MB of
    distances, written into one buffer (large enough for BLAS threads to pay off, small enough
    to stay in cache for the passes that follow).
    Its error is at most ``t = 1.1 (d + 5) u (2 max|x| |y| + max|x|^2)`` with ``u = 2^-24``
    (the rounding of the inputs and the float32 dot product of length d + 1), so a row whose
    second smallest value is above ``min + 2t`` has found the exact nearest point; the other rows
    (a few percent) are computed again in float64, and the rows still tied there go to
    :func:`_settle`.
    """
    xx = np.einsum("ij,ij->i", X, X)
    Xa = np.ascontiguousarray(np.hstack([-2.0 * X, xx[:, None]]).T)
    Ya = np.hstack([Y, np.ones((Y.shape[0], 1))])
    Xa32, Ya32 = Xa.astype(np.float32), Ya.astype(np.float32)
    tol = _tolerance(xx, Y, 2.0**-24)
    tol64 = tol * 2.0**-29  # the same bound at u = 2^-53
    out = np.empty(Y.shape[0], np.int64)
    rows = int(np.clip(chunk_bytes // (4 * max(1, X.shape[0])), 16, 8192))
    buf = np.empty((min(rows, Y.shape[0]), X.shape[0]), np.float32)  # reused: no page faults per block
    for s in range(0, Y.shape[0], rows):
        D = np.matmul(Ya32[s : s + rows], Xa32, out=buf[: min(rows, Y.shape[0] - s)])
        j, _, tie = _nearest_and_ties(D, tol[s : s + rows].astype(np.float32))  # near-ties: in float64
        if len(tie):
            j[tie] = _argmin_settled(X, Y, s + tie, Ya[s + tie] @ Xa, tol64[s + tie])
        out[s : s + rows] = j
    return out


def _tolerance(xx, Y, u):
    """Twice the rounding bound ``t`` of ``|x|^2 - 2 x.y`` at unit roundoff ``u`` for each query
    (see :func:`_brute`); ``xx`` holds the ``|x|^2`` of the points searched."""
    d, top = Y.shape[1], xx.max(initial=0.0)
    return 2.2 * (d + 5) * u * (2.0 * np.sqrt(top) * np.linalg.norm(Y, axis=1) + top)


def _nearest_and_ties(D, tol):
    """Row-wise argmin ``j`` and minimum ``v`` of ``D``, and the rows holding a second value
    within ``tol`` (per row) of their minimum (``D`` is left as it was)."""
    r = np.arange(len(D))
    j = np.argmin(D, axis=1)
    v = D[r, j]
    D[r, j] = np.inf
    tied = np.flatnonzero(D.min(axis=1) <= v + tol)
    D[r, j] = v
    return j, v, tied


def _argmin_settled(X, Y, q, D, tol):
    """Row-wise argmin of the float64 values ``D`` (queries ``q``, every point of ``X``), where
    a row's near-ties (values within ``tol`` of its minimum) are settled by :func:`_settle`."""
    j, v, tied = _nearest_and_ties(D, tol)
    if len(tied):
        rows, c = np.nonzero(D[tied] <= (v[tied] + tol[tied])[:, None])
        _, j[tied] = _settle(X, Y, q[tied[rows]], c)
    return j


def _settle(X, Y, q, j):
    """The nearest of candidate points ``j`` for queries ``q`` ((p,) each; a query may appear
    several times) by ``sum((x - y)^2)``, computed in the same order for every pair, so copies
    of one point get equal values and the lowest index wins.

    The product form ``|x|^2 - 2 x.y`` rounds differently at different places in a BLAS block,
    so two copies of a point can differ there by an ulp; its near-ties come here.

    Returns (queries, their nearest candidate), each query once, in ascending order.
    """
    diff = X[j] - Y[q]
    d2 = np.add.reduce(diff * diff, axis=1)
    o = np.lexsort((j, d2, q))
    first = np.r_[True, q[o][1:] != q[o][:-1]]
    return q[o][first], j[o][first]


def nearest_neighbors(X, Y):
    """For each row of ``Y``, the index of its nearest row of ``X`` (Euclidean).

    Exact (ties to the lowest index): the same answer as a float64 brute-force search (a float32
    value decides only where its proven error bound separates the best point). Up to
    ``BRUTE_PAIRS`` pairs it is one blocked matrix product (:func:`_brute`). Above, the search
    is pruned without approximation (:func:`_pruned`): ``X`` is cut into about ``2 sqrt(m)``
    clusters around sampled rows of ``X``; a query is compared first with the members of its
    nearest centre's cluster, which bounds its nearest distance ``u``, then only with the
    clusters whose ball (centre ``c``, radius ``r``) may hold a closer point,
    ``|y - c| - r <= u`` (with a margin for rounding). A spectral embedding of a surface is a
    two-dimensional sheet, so few clusters pass; if too many would (over 30% of the pairs), the
    blocked product is used instead. Points far out (squared norm above :data:`FAR` times the
    median point's and the largest query's) are left out of the first search, whose rounding
    bounds they would inflate; a query whose nearest point may be one of them is searched again
    among all.

    Parameters
    ----------
    X : (m, d) points searched; Y : (n, d) queries

    Returns
    -------
    (n,) int64
    """
    X = np.ascontiguousarray(X, dtype=np.float64)
    Y = np.ascontiguousarray(Y, dtype=np.float64)
    xx = np.einsum("ij,ij->i", X, X)
    far = xx > FAR * max(np.median(xx), np.einsum("ij,ij->i", Y, Y).max(initial=0.0), 1e-300)
    if not far.any():
        return _search(X, Y)
    # Points far out (a partial fit's C sends the rows of a whole's missing region there) would
    # set every query's rounding bound, and every point would tie: search the others first, then
    # again among all points only for the queries whose nearest may be a far one.
    near = np.flatnonzero(~far)
    out = near[_search(X[near], Y)]
    best = np.linalg.norm(X[out] - Y, axis=1)
    reach = np.sqrt(xx[far].min()) - np.linalg.norm(Y, axis=1)  # no far point is closer than this
    again = np.flatnonzero(best >= reach * (1 - 1e-9))
    if len(again):
        out[again] = _search(X, Y[again])
    return out


#: a point whose squared norm is above this multiple of the median point's and of the largest
#: query's is searched apart (:func:`nearest_neighbors`)
FAR = 100.0


def _search(X, Y):
    """The exact search of :func:`nearest_neighbors`: the blocked product or the pruned search."""
    m, n = X.shape[0], Y.shape[0]
    if m * n <= BRUTE_PAIRS or m < 64:
        return _brute(X, Y)
    return _pruned(X, Y)


def _pruned(X, Y, max_work=0.3):
    """Exact nearest neighbours by cluster pruning (see :func:`nearest_neighbors`)."""
    m, n = X.shape[0], Y.shape[0]
    C, order, start, radius = _clusters(X)
    Xs = X[order]
    xx = np.einsum("ij,ij->i", Xs, Xs)
    yy = np.einsum("ij,ij->i", Y, Y)
    best = np.full(n, np.inf)  # squared distance minus |y|^2
    arg = np.full(n, m, np.int64)
    tol = _tolerance(xx, Y, 2.0**-53)
    tied = np.zeros(n, bool)  # queries with a second point within tol of their best

    def distances(P, q):
        """``|x|^2 - 2 x.y`` of the queries ``q`` (rows) to the members of cluster ``P``, and
        where the cluster starts in ``order``."""
        a, b = start[P], start[P + 1]
        return xx[a:b][None, :] - 2.0 * (Y[q] @ Xs[a:b].T), a

    def scan(P, q):
        """Compare the queries ``q`` with the members of cluster ``P``; keep the nearest and
        mark the queries with a near-tie."""
        D, a = distances(P, q)
        j, v, close = _nearest_and_ties(D, tol[q])
        tied[q[close]] = True
        tied[q[np.abs(v - best[q]) <= tol[q]]] = True
        better = v < best[q]
        best[q[better]], arg[q[better]] = v[better], order[a + j[better]]

    def near(P, q):
        """The members of cluster ``P`` within tol of the best of each query ``q``, as pairs."""
        D, a = distances(P, q)
        r, c = np.nonzero(D <= (best[q] + tol[q])[:, None])
        return q[r], order[a + c]

    own = _brute(C, Y)
    for P, q in _groups(own, np.arange(n), len(C)):
        scan(P, q)
    u = np.sqrt(np.maximum(best + yy, 0.0))  # each query's nearest distance so far
    pairs = _candidate_pairs(Y, yy, u, C, radius, own, np.diff(start), max_work * m * n)
    if pairs is None:
        return _brute(X, Y)
    for P, q in _groups(pairs[1], pairs[0], len(C)):
        scan(P, q)
    if tied.any():  # settle the near-ties among every point of the clusters each query saw
        q, j = _settle_seen(X, Y, tied, own, pairs, near, len(C))
        arg[q] = j
    return arg


def _settle_seen(X, Y, tied, own, pairs, near, count):
    """The nearest points of the near-tied queries, decided by :func:`_settle` among the members
    of every cluster each saw (its own, ``own``, and its candidate ``pairs``) that lie within
    tol of its best (``near``: cluster, queries -> (query, point) pairs)."""
    keep = tied[pairs[0]]
    seen_q = np.concatenate([np.flatnonzero(tied), pairs[0][keep]])
    seen_P = np.concatenate([own[tied], pairs[1][keep]])
    found = [near(P, q) for P, q in _groups(seen_P, seen_q, count)]
    return _settle(X, Y, np.concatenate([f[0] for f in found]), np.concatenate([f[1] for f in found]))


def _clusters(X):
    """Cut the rows of ``X`` (m, d) into about ``2 sqrt(m)`` clusters around sampled rows.

    Returns the centres C (nc, d), the rows ordered by cluster (each cluster in index order)
    ``order`` (m,) with cluster P at ``order[start[P]:start[P + 1]]``, ``start`` (nc + 1,), and
    each cluster's radius (nc,).
    """
    m = X.shape[0]
    nc = int(np.clip(2 * np.sqrt(m), 32, 4096))
    centres = np.sort(np.random.default_rng(0).choice(m, nc, replace=False))
    C = X[centres]
    label = _brute(C, X)
    label[centres] = np.arange(nc)  # a centre is in its own cluster (ties among duplicates)
    order = np.argsort(label, kind="stable")  # members by cluster, each in index order
    start = np.searchsorted(label[order], np.arange(nc + 1))
    r2 = np.zeros(nc)
    off = X - C[label]
    np.maximum.at(r2, label, np.einsum("ij,ij->i", off, off))
    return C, order, start, np.sqrt(r2)


def _groups(labels, items, count):
    """For each label P in ``0..count-1`` that occurs, ``(P, items with label P)`` (int64, in their
    order), P ascending."""
    by = np.argsort(labels, kind="stable")
    labels, items = labels[by], items[by]
    bounds = np.searchsorted(labels, np.arange(count + 1))
    for P in np.flatnonzero(np.diff(bounds)):
        yield P, items[bounds[P] : bounds[P + 1]].astype(np.int64)


def _candidate_pairs(Y, yy, u, C, radius, own, sizes, max_work):
    """The (query, cluster) pairs a query must still be compared with, besides its own cluster
    ``own``: the clusters whose ball (centre ``C``, ``radius``) may hold a point closer than its
    distance ``u`` so far, ``|y - c|^2 <= (u + r)^2`` (with a margin that covers rounding).

    Returns (queries, clusters), two (p,) int32 arrays; None when the clusters hold more than
    ``max_work`` points in all (``sizes``: the points per cluster), where pruning does not pay.
    """
    nc = len(C)
    cc = np.einsum("ij,ij->i", C, C)
    pairs_q, pairs_P, work = [], [], 0
    rows = int(np.clip((32 << 20) // (8 * nc), 16, 4096))
    for s in range(0, len(Y), rows):
        Yb = Y[s : s + rows]
        d2 = yy[s : s + rows, None] - 2.0 * (Yb @ C.T) + cc[None, :]
        lim = (u[s : s + rows, None] + radius[None, :]) ** 2
        lim += 1e-9 * (yy[s : s + rows, None] + cc[None, :]) + 1e-12
        keep = d2 <= lim
        keep[np.arange(len(Yb)), own[s : s + rows]] = False
        qi, Pi = np.nonzero(keep)
        work += int(sizes[Pi].sum())
        if work > max_work:
            return None
        pairs_q.append((qi + s).astype(np.int32))
        pairs_P.append(Pi.astype(np.int32))
    return np.concatenate(pairs_q), np.concatenate(pairs_P)


def p2p_from_fmap(C, Phi_M, Phi_N):
    """Point-wise map N -> M from a functional map C (k_N, k_M).

    ``p2p[x]`` is the vertex y of M whose transferred embedding ``C @ Phi_M[y]`` is nearest
    to ``Phi_N[x]`` (Ovsjanikov et al. 2012). Uses the first k_M / k_N atoms of each basis.

    Returns (n_N,) int64 indices into M.
    """
    C, Phi_M, Phi_N = (np.asarray(x, dtype=np.float64) for x in (C, Phi_M, Phi_N))
    for name, x in (("C", C), ("Phi_M", Phi_M), ("Phi_N", Phi_N)):
        if x.ndim != 2:
            raise InputError(name, f"must be a 2-D array, got shape {x.shape}")
        if not np.isfinite(x).all():
            raise InputError(name, "holds NaN or infinite values")
    kN, kM = C.shape
    if kM > Phi_M.shape[1] or kN > Phi_N.shape[1]:
        raise InputError(
            "C",
            f"shape {C.shape} (k_N, k_M) needs at least {kM} atoms on M and {kN} on N; "
            f"the bases have {Phi_M.shape[1]} and {Phi_N.shape[1]}",
        )
    return nearest_neighbors(Phi_M[:, :kM] @ C.T, Phi_N[:, :kN])


def fmap_from_p2p(p2p, Phi_M, Phi_N, mass_N):
    """C from a full point-wise map N -> M by projection: ``C = Phi_N.T A_N Phi_M[p2p]``.

    Parameters
    ----------
    p2p : (n_N,) int, source vertex for every target vertex
    Phi_M : (n_M, k_M), Phi_N : (n_N, k_N), mass_N : lumped mass of N

    Returns (k_N, k_M) float64.
    """
    a = mass_vector(mass_N)
    return Phi_N.T @ (a[:, None] * Phi_M[np.asarray(p2p)])
