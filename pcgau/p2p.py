"""Point-wise maps from functional maps: nearest neighbours in the embedding space."""

import numpy as np


def nearest_neighbors(X, Y, chunk_bytes=64 * 2**20):
    """For each row of ``Y``, the index of its nearest row of ``X`` (Euclidean).

    Exact up to float64 rounding: squared distances ``|x|^2 - 2 x.y`` (``|y|^2`` is constant
    per query) computed by blocked matrix products (BLAS), which beats a KD-tree in the
    20-200 dimensions of spectral embeddings. Ties go to the lowest index.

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
    out = np.empty(Y.shape[0], np.int64)
    step = max(1, int(chunk_bytes // (8 * max(1, X.shape[0]))))
    for s in range(0, Y.shape[0], step):
        d = Y[s:s + step] @ X.T
        d *= -2.0
        d += xx
        out[s:s + step] = np.argmin(d, axis=1)
    return out


def p2p_from_fmap(C, Phi_M, Phi_N):
    """Point-wise map N -> M from a functional map C (k_N, k_M).

    ``p2p[x]`` is the vertex y of M whose transferred embedding ``C @ Phi_M[y]`` is nearest
    to ``Phi_N[x]`` (Ovsjanikov et al. 2012). Uses the first k_M / k_N atoms of each basis.

    Returns (n_N,) int64 indices into M.
    """
    kN, kM = C.shape
    return nearest_neighbors(Phi_M[:, :kM] @ C.T, Phi_N[:, :kN])
