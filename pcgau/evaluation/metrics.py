"""The paper's metrics: geodesic error and AGE, relative error, Dis, EGDC, MGD, Dirichlet
energy, orthonormality and function-approximation error.

Geodesic distances are edge-graph shortest paths on a unit-area mesh (the reference code's
``dijkstra`` evaluation). Without a full (n, n) matrix, the distances the metrics need are
searched (or computed by a function that returns rows of it, see :func:`embedding_metrics`).

The evaluation's distances are float32 values, those of a stored float32 matrix
(:func:`pcgau.geometry.geodesics.geodesic_matrix`): a searched distance is rounded to float32
(:func:`evaluation_distance`), so the errors and the locality metrics are the same bit for bit
with the matrix and without it (float32's relative 6e-8 is far below any digit a table reports).
"""

import numpy as np

from ..defaults import DEFAULTS as _D
from ..geometry.laplacian import mass_vector


def geodesic_errors(p2p, corr_M, corr_N, D_M=None, V=None, F=None, geodesics=_D["evaluation_geodesics"]):
    """Per-point geodesic error ``e = d_M(p2p[corr_N[r]], corr_M[r])`` (equation 1).

    Parameters
    ----------
    p2p : (n_N,) int, the estimated map N -> M
    corr_M, corr_N : (R,) int, ground-truth pairs (M[corr_M[r]] corresponds to N[corr_N[r]]);
        for a full correspondence ``corr_N = arange(n_N)``
    D_M : (n_M, n_M) geodesic matrix of M (or a :class:`SearchedDistances`), or None to
        compute only the needed distances from ``V, F`` (the mesh M) with bounded memory
    geodesics : the backend of those distances (``edges``, ``heat``, ``exact``:
        :func:`pcgau.geometry.geodesics.geodesics_from`); ``D_M``'s, when given, is the caller's

    Returns (R,) float64 holding float32 values (:func:`evaluation_distance`). ``D_M[i, j]`` is
    the distance from j to i, so the searches start at the ground-truth points, as the matrix's
    columns do: the two give the same errors bit for bit (a path summed from its other end may
    differ in the last bit, and the heat method's distances are not quite symmetric).
    """
    p2p = np.asarray(p2p)
    est = p2p[np.asarray(corr_N)]
    gt = np.asarray(corr_M)
    if D_M is not None:
        return evaluation_distance(D_M[est, gt])
    from ..geometry.geodesics import check_method, geodesic_pairs

    return evaluation_distance(geodesic_pairs(V, F, gt, est, method=check_method(geodesics)))


class SearchedDistances:
    """Geodesic distances of a set of vertex pairs, indexed as the n x n matrix they stand in
    for: ``D[i, j]`` is the distance from j to i, searched from j (as the matrix's column j,
    :func:`pcgau.geometry.geodesics.geodesic_pairs`) when first asked for, then kept.

    :meth:`search` many pairs at once (the errors of every k of a pair job): a source vertex is
    then searched once for all of them; :func:`geodesic_errors` takes one as its ``D_M``."""

    def __init__(self, V, F, geodesics=_D["evaluation_geodesics"]):
        self.V, self.F, self.geodesics, self.n = V, F, geodesics, len(V)
        self.keys, self.values = np.empty(0, dtype=np.int64), np.empty(0)

    def search(self, to, frm):
        """Find the distances from ``frm[r]`` to ``to[r]`` not known yet; returns ``self``."""
        keys = np.unique(np.asarray(frm, dtype=np.int64) * self.n + np.asarray(to, dtype=np.int64))
        new = np.setdiff1d(keys, self.keys, assume_unique=True)
        if len(new):
            from ..geometry.geodesics import geodesic_pairs

            found = geodesic_pairs(self.V, self.F, new // self.n, new % self.n, method=self.geodesics)
            keys, values = np.concatenate([self.keys, new]), np.concatenate([self.values, found])
            order = np.argsort(keys, kind="stable")
            self.keys, self.values = keys[order], values[order]
        return self

    def __getitem__(self, index):
        to, frm = (np.asarray(i, dtype=np.int64) for i in index)
        self.search(to.ravel(), frm.ravel())
        return self.values[np.searchsorted(self.keys, frm * self.n + to)]


def error_distances(V, F, corr_M, corr_N, p2ps, geodesics=_D["evaluation_geodesics"]):
    """The distances the errors of every map of ``p2ps`` need (:func:`geodesic_errors`), searched
    at once: a :class:`SearchedDistances` to give as its ``D_M``, the same errors bit for bit."""
    est = np.concatenate([np.asarray(p2p)[np.asarray(corr_N)] for p2p in p2ps])
    return SearchedDistances(V, F, geodesics).search(est, np.tile(np.asarray(corr_M), len(p2ps)))


def evaluation_distance(d):
    """Distances as the evaluation holds them: float32 values (a stored matrix's), as float64."""
    return np.asarray(d, dtype=np.float32).astype(np.float64)


def age(errors):
    """Average geodesic error."""
    return float(np.mean(errors))


def distance_distortion(p2p, sources_M, sources_N, V_M, F_M, V_N, F_N):
    """Mean ``|d_N(t_i, v) - d_M(s_i, p2p[v])|`` over the source pairs ``(s_i, t_i)`` and every
    vertex v of N: how far the map N -> M is from preserving the distances to corresponding
    points. Needs no ground truth: with the user's landmarks as ``(s_i, t_i)`` a flipped or
    part-wise swapped map moves the distances to them. ``benchmarks/zoomout_paths.py`` compares
    it with :func:`spectral_leak` as a criterion for choosing between ZoomOut paths.
    """
    from ..geometry.geodesics import geodesics_from

    p2p = np.asarray(p2p)
    d_M = geodesics_from(V_M, F_M, np.asarray(sources_M), workers=1)  # (n_M, p)
    d_N = geodesics_from(V_N, F_N, np.asarray(sources_N), workers=1)  # (n_N, p)
    return float(np.mean(np.abs(d_N - d_M[p2p])))


def spectral_leak(p2p, Psi_M, Psi_N, mass_N):
    """Share of the functions ``Psi_M`` (n_M, k_M), pulled back through the map N -> M, that lies
    outside the span of ``Psi_N`` (n_N, k_N), in the mass norm of N: ``1 - |Psi_N^T A_N F|^2 /
    |F|^2_A`` with ``F = Psi_M[p2p]``. With the first LB eigenfunctions on both sides (k_N > k_M)
    it measures how far the map is from sending low frequencies to low frequencies: a map that
    tears the surface or swaps parts puts the pulled-back functions' energy into high
    frequencies. Needs no ground truth; ``upsample="auto"`` of :func:`pcgau.pipeline.match`
    ranks its candidate maps by it (docs/remeshed.md). In [0, 1].
    """
    a = mass_vector(mass_N)
    F = np.asarray(Psi_M)[np.asarray(p2p)]
    coef = np.asarray(Psi_N).T @ (a[:, None] * F)
    return float(1.0 - np.sum(coef**2) / np.sum(a[:, None] * F**2))


def relative_error(age_ours, age_lb):
    """RE = (AGE_ours - AGE_LB) / AGE_LB; negative means PC-GAU is better."""
    return (age_ours - age_lb) / age_lb


def embedding_metrics(Phi, geodesics=None, s=_D["s"], t=_D["t"], chunk=512, vertices=None, mesh=None):
    """Per-vertex Dis, EGDC and MGD of the embedding ``Emb(x) = Phi[x]`` (section 3.3).

    As in the reference code, the neighbour lists include x itself (embedding and geodesic
    distance 0):

    - ``Dis(x) = |Emb(x) - Emb(y)| / d(x, y)``, y the vertex (other than x) with the nearest
      embedding;
    - ``EGDC(x)``: Pearson correlation between the embedding distances of the s nearest
      embeddings and their geodesic distances from x;
    - ``MGD(x)``: mean geodesic distance of the t nearest embeddings divided by the mean of
      the t smallest geodesic distances from x.

    Parameters
    ----------
    Phi : (n, k) basis
    geodesics : (n, n) geodesic matrix ``D`` (``D[i, j]`` from j to i, as
        :func:`pcgau.geometry.geodesics.geodesic_matrix`; the distances from x are its column x),
        or a callable ``idx -> (len(idx), n)``, the distances from each x of ``idx``, or None
        with ``mesh``; all three give the same values bit for bit (float32 distances,
        :func:`evaluation_distance`; the searches, too, start at x)
    mesh : ``(V, F)``, when ``geodesics`` is None: the distances the metrics need (x to its s
        nearest embeddings, and x's t nearest vertices) are found by bounded searches
        (:func:`pcgau.geometry.geodesics.geodesic_pairs`, :func:`pcgau.geometry.geodesics.nearest_distances`),
        exactly, without a row of n distances; the cost follows the neighbourhoods, not n
    s, t : neighbourhood sizes (the paper: 80 and 10)
    vertices : (v,) vertex ids x to evaluate (default: every vertex); ``geodesics`` is then
        called with these ids

    Returns dict of (n,) (or (v,)) float64 arrays ``dis``, ``egdc``, ``mgd``.
    """
    return _embedding_metrics(Phi, geodesics, s, t, chunk, vertices, mesh, {})


def embedding_metrics_sizes(atoms, ks, geodesics=None, s=_D["s"], t=_D["t"], chunk=512, vertices=None, mesh=None):
    """:func:`embedding_metrics` of the first k atoms for each k of ``ks``: a list of its dicts,
    the values of :func:`embedding_metrics` at each k bit for bit.

    A workflow job computes every k of a shape: with the geodesic matrix (or rows of it), the t
    smallest distances from each vertex, which do not depend on the basis, are found once.
    """
    closest = {}
    return [
        _embedding_metrics(np.asarray(atoms)[:, : int(k)], geodesics, s, t, chunk, vertices, mesh, closest) for k in ks
    ]


def _embedding_metrics(Phi, geodesics, s, t, chunk, vertices, mesh, closest_of):
    """:func:`embedding_metrics`; ``closest_of``: a dict, chunk start -> the t smallest geodesic
    distances of its vertices, filled and reused (only with ``geodesics``)."""
    if geodesics is None and mesh is None:
        raise TypeError("embedding_metrics needs the geodesics or the mesh (V, F)")
    Phi = np.ascontiguousarray(Phi, dtype=np.float64)
    n = Phi.shape[0]
    xs = np.arange(n) if vertices is None else np.asarray(vertices, dtype=np.int64)
    s, t = min(s, n), min(t, n)
    m = max(s, t, 2)
    sq = np.einsum("ij,ij->i", Phi, Phi)
    out = {name: np.empty(len(xs)) for name in ("dis", "egdc", "mgd")}
    if geodesics is None:
        from ..geometry.geodesics import edge_graph

        V, F = mesh
        graph = edge_graph(V, F)
    step = chunk if geodesics is not None else 16 * chunk  # the searches: fewer, larger calls
    for start in range(0, len(xs), step):
        pos = np.arange(start, min(start + step, len(xs)))
        idx = xs[pos]
        nn, emb = _embedding_neighbours(Phi, sq, idx, m, chunk)
        if geodesics is None:
            geo, closest = (evaluation_distance(d) for d in _local_geodesics(V, F, graph, idx, nn, t))
        elif isinstance(geodesics, np.ndarray) and start in closest_of:  # only the entries needed
            geo, closest = evaluation_distance(geodesics[nn, idx[:, None]]), closest_of[start]
        else:
            G = evaluation_distance(_rows(geodesics, idx))  # (c, n): the distances from each x
            geo = np.take_along_axis(G, nn, axis=1)
            if start not in closest_of:  # ascending, as the searches' (the same sums)
                closest_of[start] = np.sort(np.partition(G, t - 1, axis=1)[:, :t], axis=1)
            closest = closest_of[start]
        out["dis"][pos] = emb[:, 1] / geo[:, 1]
        e, g = emb[:, :s] - emb[:, :s].mean(1, keepdims=True), geo[:, :s] - geo[:, :s].mean(1, keepdims=True)
        out["egdc"][pos] = (e * g).sum(1) / np.sqrt((e * e).sum(1) * (g * g).sum(1))
        out["mgd"][pos] = geo[:, :t].mean(1) / closest.mean(1)
    return out


def _local_geodesics(V, F, graph, idx, nn, t):
    """``(geo, closest)``: the distances from each x of ``idx`` to its neighbours ``nn`` (c, m)
    and its ``t`` smallest distances, exactly, from one Dijkstra per x bounded at 1.5 times the
    Euclidean distance of its farthest neighbour (capped at twice the median of that radius
    over ``idx``), on the subgraph within that radius of x's cell; what a bounded search did
    not reach is finished by :func:`pcgau.geometry.geodesics.geodesic_pairs` and
    :func:`pcgau.geometry.geodesics.nearest_distances`."""
    from ..geometry.geodesics import _local_searches, geodesic_pairs, nearest_distances, surface_area

    c, m = nn.shape
    geo, closest = np.full((c, m), np.inf), np.full((c, t), np.inf)
    need = 1.5 * np.linalg.norm(V[nn] - V[idx][:, None, :], axis=2).max(axis=1)
    radius = np.minimum(need, 2.0 * np.median(need))
    side = float(np.sqrt(surface_area(V, F) / 300.0))
    for sel, local, D in _local_searches(V, graph, idx, radius, side):
        ln = local[nn[sel]]
        geo[sel] = np.where(ln >= 0, np.take_along_axis(D, np.maximum(ln, 0), axis=1), np.inf)
        if D.shape[1] >= t:
            closest[sel] = np.sort(np.partition(D, t - 1, axis=1)[:, :t], axis=1)
    left = ~np.isfinite(geo)
    if left.any():
        rows, cols = np.nonzero(left)
        geo[rows, cols] = geodesic_pairs(V, F, idx[rows], nn[rows, cols], graph=graph)
    short = ~np.isfinite(closest[:, -1])
    if short.any():
        closest[short] = nearest_distances(V, F, idx[short], t, graph=graph)
    return geo, closest


def _rows(geodesics, idx):
    """The distances from each vertex of ``idx`` to every vertex: (len(idx), n)."""
    if callable(geodesics):
        return np.asarray(geodesics(idx))
    return np.asarray(geodesics[:, idx]).T  # a matrix's columns: D[i, j] is from j to i


def _embedding_neighbours(Phi, sq, idx, m, chunk):
    """The ``m`` nearest embeddings of each vertex of ``idx`` (itself first), by increasing
    embedding distance: ids (len(idx), m) int64 and distances (len(idx), m), exact float64
    (``sq``: the squared norms of the rows of ``Phi``)."""
    nn = np.empty((len(idx), m), dtype=np.int64)
    emb = np.empty((len(idx), m))
    for start in range(0, len(idx), chunk):
        rows = idx[start : start + chunk]
        d2 = sq[rows, None] + sq[None, :] - 2.0 * Phi[rows] @ Phi.T
        d2[np.arange(len(rows)), rows] = -1.0  # x itself comes first
        part = np.argpartition(d2, m - 1, axis=1)[:, :m]
        order = np.take_along_axis(d2, part, axis=1).argsort(axis=1, kind="stable")
        part = np.take_along_axis(part, order, axis=1)
        e = np.sqrt(np.maximum(np.take_along_axis(d2, part, axis=1), 0.0))
        e[:, 0] = 0.0
        nn[start : start + len(rows)], emb[start : start + len(rows)] = part, e
    return nn, emb


def dirichlet_energy(Phi, stiffness, mass):
    """Dirichlet energy ``phi.T S phi / phi.T A phi`` of each atom (its frequency); (k,)."""
    a = mass_vector(mass)
    return np.einsum("ij,ij->j", Phi, stiffness @ Phi) / (a @ Phi**2)


def orthonormality_error(Phi, mass):
    """``max |Phi.T A Phi - I|``."""
    a = mass_vector(mass)
    return float(np.abs(Phi.T @ (a[:, None] * Phi) - np.eye(Phi.shape[1])).max())


def approximation_error(Phi, mass, funcs):
    """Relative L2(A) error of projecting each function onto the basis; (f,) float64.

    ``|f - Phi Phi.T A f|_A / |f|_A`` for each column f of ``funcs`` (n, f).
    """
    a = mass_vector(mass)
    funcs = np.asarray(funcs, dtype=np.float64).reshape(len(a), -1)
    rec = Phi @ (Phi.T @ (a[:, None] * funcs))
    return np.sqrt(a @ (funcs - rec) ** 2) / np.sqrt(a @ funcs**2)


def test_functions(V, F, D_rows=None, count=5, radius=0.2, seed=0):
    """Test functions for :func:`approximation_error`, neither spectral nor Gaussian:
    the three coordinates, and for ``count`` random vertices p the geodesic distance
    ``d(., p)`` and the indicator of the geodesic ball of ``radius`` around p.

    ``D_rows``: (count, n) geodesic rows from the chosen vertices, computed if None.
    Returns (n, 3 + 2 * count) float64.
    """
    from ..geometry.geodesics import geodesics_from

    rng = np.random.default_rng(seed)
    p = rng.choice(V.shape[0], size=count, replace=False)
    Dp = geodesics_from(V, F, p).T if D_rows is None else np.asarray(D_rows)
    return np.column_stack([V - V.mean(0), Dp.T, (Dp.T < radius).astype(float)])
