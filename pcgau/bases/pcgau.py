"""PC-GAU: the PCA of Gaussians scattered evenly over a mesh (the method, section 3.1).

The atoms ``Phi`` (n, k) float64 are orthonormal in the lumped mass ``A``
(``Phi.T @ A @ Phi = I``), ordered by decreasing explained energy (about increasing frequency),
with the deterministic sign of :func:`pcgau.geometry.laplacian.sign_convention`. The registry
entry ``pcgau`` is at the bottom.
"""

import numpy as np
import scipy.linalg as la

from ..defaults import DEFAULTS as _D
from ..errors import InputError, check_positive_int
from ..geometry.geodesics import BASIS_METHODS, basis_backend
from ..geometry.laplacian import mass_vector, massmatrix, reorthonormalize, sign_convention
from ..geometry.mesh import validate_mesh
from ..geometry.sampling import METHODS as SAMPLINGS
from ..params import Param, positive_finite, positive_int
from ..registry import Basis, register

MB = 8e-6  # one float64 in MB


def check_sigma(sigma, n, q):
    """Validate sigma: a positive scalar, or one positive value per vertex (n,) or per centre (q,)."""
    s = np.asarray(sigma, dtype=np.float64)
    if s.ndim > 1 or (s.ndim == 1 and len(s) not in (n, q)):
        raise InputError("sigma", f"must be a scalar or one value per vertex ({n}), got shape {s.shape}")
    if not np.isfinite(s).all() or (s <= 0).any():
        raise InputError(
            "sigma", f"must be positive and finite, got {sigma if s.ndim == 0 else f'an array with min {s.min():g}'}"
        )
    return s


def pc_gau_from_geodesics(D, mass, sigma=_D["sigma"], k=_D["k"], normalize=_D["normalize"], centers=None):
    """PC-GAU atoms from the geodesic distances to the q centres.

    Gaussians ``G[i, j] = exp(-D[i, j]**2 / sigma)``, optionally normalized in the mesh
    inner product, then uncentered PCA of ``G.T`` with the vertices (variables) weighted by
    their area: the atoms are ``A^{-1/2} U`` where ``A^{1/2} G = U S W.T``.

    Parameters
    ----------
    D : (n, q) geodesic distances (``D[i, j]`` from centre j to vertex i)
    mass : lumped mass, (n, n) sparse diagonal or (n,) vector
    sigma : float, or (n,) one value per vertex (the centre's value is used), or (q,)
    k : number of atoms, 1 <= k <= q
    normalize : divide each Gaussian by its norm ``sqrt(g.T A g)`` first (the paper: yes)
    centers : (q,) vertex ids of the centres; needed when sigma is per vertex

    Returns
    -------
    Phi : (n, k) float64, ``Phi.T @ A @ Phi = I``, by decreasing explained energy.
    """
    D = np.asarray(D)
    n, q = D.shape
    k = check_positive_int("k", k, q, "q, the number of Gaussians")
    s = check_sigma(sigma, n, q)
    if s.ndim == 1 and len(s) == n and n != q:
        if centers is None:
            raise InputError("sigma", "a per-vertex sigma needs the centres' vertex ids")
        s = s[np.asarray(centers)]
    a = mass_vector(mass)
    return principal_atoms(weighted_gaussians(D, a, s, normalize), a, k)


def weighted_gaussians(D, mass, sigma, normalize=True):
    """``A^{1/2} G`` (n, q) float64: the Gaussians ``G[i, j] = exp(-D[i, j]**2 / sigma)`` of the
    geodesic distances ``D`` (n, q), each divided by its norm ``sqrt(g.T A g)`` when
    ``normalize``, then weighted by the square root of the vertex areas, so that the plain
    inner product of two columns is their mesh inner product. ``sigma``: a scalar or (q,).
    Built in place: one (n, q) float64 array is the peak memory."""
    if not np.isfinite(D).all():
        raise InputError("geodesics", "infinite distances: the mesh is disconnected")
    a = mass_vector(mass)
    X = np.asarray(D).astype(np.float64)
    X **= 2
    X /= -np.asarray(sigma, dtype=np.float64)
    np.exp(X, out=X)
    if normalize:
        X /= np.sqrt(np.einsum("i,ij,ij->j", a, X, X))  # no (n, q) temporary
    X *= np.sqrt(a)[:, None]
    return X


def principal_atoms(X, mass, k):
    """The ``k`` leading principal directions of the columns of ``X = A^{1/2} G`` (uncentered,
    by decreasing explained energy), as atoms ``A^{-1/2} U`` orthonormal in ``A``, with the
    sign convention. ``X`` is consumed (overwritten)."""
    a = mass_vector(mass)
    q = X.shape[1]
    # Gram route: X^T X = W S^2 W^T, atoms A^{-1/2} X W S^-1: one GEMM and a q x q eigh
    evals, W = la.eigh(X.T @ X, subset_by_index=[q - k, q - 1])
    evals, W = evals[::-1], W[:, ::-1]
    if evals[-1] > 1e-9 * evals[0]:
        Phi = X @ (W / np.sqrt(evals))
    else:  # near the numerical rank the Gram matrix loses accuracy: use the SVD
        Phi = la.svd(X, full_matrices=False)[0][:, :k]
    del X
    Phi /= np.sqrt(a)[:, None]
    Phi = reorthonormalize(Phi, a)
    return sign_convention(Phi, a)


def pc_gau_basis(
    V,
    F,
    mass=None,
    q=_D["q"],
    sigma=_D["sigma"],
    k=_D["k"],
    normalize=_D["normalize"],
    sampling=_D["sampling"],
    seed=0,
    workers=None,
    return_centers=False,
    geodesics=_D["geodesics"],
    cloud_neighbours=_D["cloud_neighbours"],
):
    """The PC-GAU basis of a mesh (defaults: q=1000, sigma=0.03 at unit area, normalized, k=60,
    heat-method distances; the paper's: sigma=0.05 along the edges, ``BASIS_PRESETS["paper"]``).

    Parameters
    ----------
    V : (n, 3) float64, F : (m, 3) int64
    mass : lumped mass (default: :func:`pcgau.massmatrix`)
    q : number of Gaussians (centres), 1 <= q <= n
    sigma : amplitude, scalar or (n,) per vertex
    k : number of atoms, 1 <= k <= q
    normalize : normalize each Gaussian in the mesh inner product
    sampling : ``euclidean`` (farthest point, the paper), ``geodesic`` or ``random``
    seed : used by ``random`` sampling
    workers : processes for the q geodesic searches
    geodesics : the distances of the Gaussians: ``auto`` (the default: ``heat``, the heat
        method, on a mesh; ``edges`` on a point cloud), ``heat``, ``edges`` (Dijkstra on the edge
        graph, the paper's) or ``exact`` (:mod:`pcgau.geometry.geodesics`)
    cloud_neighbours : a point cloud's k of its neighbour graph (``edges``, ``geodesic`` sampling); a mesh ignores it

    Returns
    -------
    Phi : (n, k) float64; with ``return_centers`` also centres (q,) int64.
    """
    validate_mesh(V, F)
    V, F = np.asarray(V, dtype=np.float64), np.asarray(F, dtype=np.int64)
    q = check_positive_int("q", q, len(V), "the number of vertices")
    check_positive_int("k", k, q, "q, the number of Gaussians")
    check_sigma(sigma, len(V), q)
    basis_backend(geodesics, F)
    check_positive_int("cloud_neighbours", cloud_neighbours)
    mass = massmatrix(V, F) if mass is None else mass
    D, centers = centre_geodesics(V, F, q, sampling, seed, workers, geodesics, cloud_neighbours)
    Phi = pc_gau_from_geodesics(D, mass, sigma, k, normalize, centers)
    return (Phi, centers) if return_centers else Phi


def centre_geodesics(
    V, F, q, sampling=_D["sampling"], seed=0, workers=None, geodesics=_D["geodesics"], neighbours=_D["cloud_neighbours"]
):
    """``(D, centers)``: q centres sampled on the mesh (``sampling``, see
    :func:`pcgau.geometry.sampling.sample_vertices`) and the (n, q) float32 geodesic distances from them
    (``geodesics``: ``auto`` or a backend of :func:`pcgau.geometry.geodesics.geodesics_from`; ``neighbours``: a
    point cloud's neighbour graph's k), the input of PC-GAU and of the bases built on it."""
    from ..geometry.geodesics import geodesics_from
    from ..geometry.sampling import sample_vertices

    q = check_positive_int("q", q, len(V), "the number of vertices")
    centers = sample_vertices(V, F, q, sampling, seed, neighbours)
    method = basis_backend(geodesics, F)  # auto: heat on a mesh, the neighbour graph on a point cloud
    D = geodesics_from(V, F, centers, dtype=np.float32, workers=workers, method=method, neighbours=neighbours)
    return D, centers


# ----- the registry entry -----------------------------------------------------------------------


def _pcgau(
    shape,
    k,
    q=_D["q"],
    sigma=_D["sigma"],
    normalize=_D["normalize"],
    geodesics=_D["geodesics"],
    sampling=_D["sampling"],
    cloud_neighbours=_D["cloud_neighbours"],
    workers=None,
):
    return pc_gau_basis(
        shape.V, shape.F, shape.mass, q=q, sigma=sigma, k=k, normalize=normalize, sampling=sampling, workers=workers,
        geodesics=geodesics, cloud_neighbours=cloud_neighbours,
    )  # fmt: skip


def _from_geodesics(shape, D, centers, k, q=_D["q"], sigma=_D["sigma"], normalize=_D["normalize"], **_):
    return pc_gau_from_geodesics(D, shape.mass, sigma, k, normalize, centers)


def _check(shape, k, path, q=_D["q"], sigma=_D["sigma"], cloud_neighbours=_D["cloud_neighbours"], **_):
    check_positive_int("cloud_neighbours", cloud_neighbours)
    check_positive_int("q", q, shape.n, f"the number of vertices of {path}")
    check_positive_int("k", k, q, "q, the number of Gaussians")
    check_sigma(sigma, shape.n, q)


def gaussian_memory(n, k, q=_D["q"], **_):
    """MB of a basis job built from the (n, q) geodesics: the float32 D, the float64 Gaussians,
    the Gram matrix."""
    return 2 * n * q * MB + 3 * q * q * MB


register(
    Basis(
        "pcgau",
        "PC-GAU",
        "tab:red",
        _pcgau,
        params=(
            Param("q", _D["q"], "number of Gaussians, 1 <= k <= q <= n", ("bases", "pcgau", "q"), check=positive_int,
                  slug="_q"),
            Param("sigma", _D["sigma"], "Gaussian amplitude, > 0, for unit area", ("bases", "pcgau", "sigma"),
                  check=positive_finite, slug="_s"),
            Param("normalize", _D["normalize"], "normalize the Gaussians in the mesh inner product",
                  ("bases", "pcgau", "normalize"), slug="_n"),
            Param("geodesics", _D["geodesics"], "the Gaussians' distances: auto (heat on a mesh, edges on a "
                  "point cloud), heat, edges (the paper's) or exact",
                  ("bases", "pcgau", "geodesics"), BASIS_METHODS, slug="_g", slug_default=False),
            Param("sampling", _D["sampling"], "how the q centres are chosen", None, SAMPLINGS),
            # not in the workflow's config (as sampling): a grid parameter is a column of every table
            Param("cloud_neighbours", _D["cloud_neighbours"], "a point cloud's k of its k-nearest-neighbour "
                  "graph, the graph of its edges geodesics (a mesh ignores it)", None, check=positive_int),
        ),
        check=_check,
        needs_geodesics=True,
        from_geodesics=_from_geodesics,
        summary=("q", "sigma"),
        k_limit=lambda p: (p["q"], f"q={p['q']}: a PC-GAU basis has at most q atoms"),
        n_limit=lambda k, p: ("q", p["q"]),
        threads=2,
        memory=gaussian_memory,
    )
)  # fmt: skip
