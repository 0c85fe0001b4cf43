"""Point-wise maps from functional maps: nearest neighbours in the embedding space."""

import numpy as np

from .errors import InputError


def nearest_neighbors(X, Y, chunk_bytes=32 << 20):
    """For each row of ``Y``, the index of its nearest row of ``X`` (Euclidean).

    Exact up to float64 rounding: the squared distance minus the per-query constant
    ``|y|^2``, ``|x|^2 - 2 x.y``, is one matrix product of the augmented arrays
    ``[y, 1]`` and ``[-2x, |x|^2]`` (BLAS), over blocks of about 32 MB of distances (large
    enough for BLAS threads to pay off, small enough to bound memory); in the 20-200 dimensions of spectral
    embeddings this beats a KD-tree by far. Ties go to the lowest index.

    Parameters
    ----------
    X : (m, d) points searched; Y : (n, d) queries

    Returns
    -------
    (n,) int64
    """
    X = np.asarray(X, dtype=np.float64)
    Y = np.asarray(Y, dtype=np.float64)
    Xa = np.ascontiguousarray(np.hstack([-2.0 * X, np.einsum("ij,ij->i", X, X)[:, None]]).T)
    Ya = np.hstack([Y, np.ones((Y.shape[0], 1))])
    out = np.empty(Y.shape[0], np.int64)
    rows = int(np.clip(chunk_bytes // (8 * max(1, X.shape[0])), 16, 4096))
    for s in range(0, Y.shape[0], rows):
        out[s:s + rows] = np.argmin(Ya[s:s + rows] @ Xa, axis=1)
    return out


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
        raise InputError("C", f"shape {C.shape} (k_N, k_M) needs at least {kM} atoms on M and {kN} on N; "
                              f"the bases have {Phi_M.shape[1]} and {Phi_N.shape[1]}")
    return nearest_neighbors(Phi_M[:, :kM] @ C.T, Phi_N[:, :kN])
