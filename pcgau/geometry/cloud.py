"""Point clouds: a shape given as points without faces, ``F`` of shape (0, 3).

PC-GAU needs only distances between points and an area weight per point, so a cloud goes
through the method as a mesh does; three operators take the place of the mesh's, and the
branch is taken once, inside each of them (nothing above them asks whether a shape is a cloud):

- the lumped mass and the stiffness (:func:`pcgau.geometry.laplacian.massmatrix`,
  :func:`~pcgau.geometry.laplacian.cotmatrix`): ``robust_laplacian.point_cloud_laplacian``
  (Sharp & Crane 2020, "A Laplacian for Nonmanifold Triangle Meshes": the intrinsic Delaunay
  Laplacian of a tufted cover of local triangulations), :func:`cloud_operators`;
- the geodesics (:func:`pcgau.geometry.geodesics.edge_graph`): shortest paths in the symmetric
  k-nearest-neighbour graph with Euclidean edge lengths, made connected (:func:`knn_graph`), for
  the FPS by geodesics, PC-GAU's Gaussians and the evaluation (AGE, EGDC, MGD); a cloud is one
  piece (:func:`pcgau.geometry.mesh.keep_body` drops nothing from it). The ``heat`` backend has
  the cloud's own solver (potpourri3d's ``PointCloudHeatSolver``,
  :func:`pcgau.geometry.surface_geodesics.heat_solver`). PC-GAU's ``cloud_neighbours`` sets the k
  of its Gaussians' graph; the evaluation's stays :data:`NEIGHBOURS`, one yardstick for every k;
- the area (:func:`pcgau.geometry.mesh.surface_area`, the unit-area normalization): the sum of
  the mass.

:func:`validate_cloud` refuses what the method cannot use (non-finite coordinates, two points at
one position: a zero-length neighbour edge and a singular Laplacian row). The ``exact``
geodesics and NO17's orientation term need faces and refuse a cloud.
"""

import numpy as np
import scipy.sparse as sp

from ..defaults import DEFAULTS
from ..errors import InputError, check_finite_coordinates, check_positive_int

NEIGHBOURS = DEFAULTS["cloud_neighbours"]
"""The default k of the k-nearest-neighbour graph of a cloud's geodesics (:func:`knn_graph`;
PC-GAU's parameter ``cloud_neighbours`` for its Gaussians, the evaluation's always): 10, a
little more than a mesh's 6 edges per vertex, so that the graph's paths zigzag less than a
mesh's edges while no neighbour jumps between two limbs that nearly touch (on clouds of the
FAUST_r and TOSCA_r meshes the GT errors of both bases are within a few % of the meshes' with
it: ``benchmarks/clouds.py``)."""

LAPLACIAN_NEIGHBOURS = DEFAULTS["laplacian_neighbours"]
"""The default number of neighbours of the local triangulations of a cloud's Laplacian and mass
(:func:`cloud_operators`; robust-laplacian's own default, 30)."""

NO_FACES = np.zeros((0, 3), np.int64)
"""The faces of a point cloud."""


def is_cloud(F):
    """Whether the faces ``F`` are those of a point cloud (no face at all)."""
    return np.shape(F)[0] == 0


def knn_graph(V, k=NEIGHBOURS):
    """The symmetric k-nearest-neighbour graph of the points ``V`` (n, 3), weighted by Euclidean
    length: an edge i-j when j is among the ``k`` nearest points of i or i among j's, made
    connected by :func:`_bridge`. (n, n) csr holding both directions, like
    :func:`pcgau.geometry.geodesics.edge_graph`. ``k`` below 1 is an :class:`InputError`
    (``cloud_neighbours``, the parameter that sets it)."""
    from scipy.spatial import cKDTree

    check_positive_int("cloud_neighbours", k)
    V = np.asarray(V, dtype=np.float64)
    check_distinct(V, "point cloud")  # a zero-length edge is no edge to scipy: two copies would be apart
    n = V.shape[0]
    k = min(int(k), n - 1)
    dist, idx = cKDTree(V).query(V, k=k + 1)
    rows = np.repeat(np.arange(n), k + 1)
    keep = idx.ravel() != rows  # each point's own entry (the first, as no two points coincide)
    G = sp.coo_matrix((dist.ravel()[keep], (rows[keep], idx.ravel()[keep])), shape=(n, n)).tocsr()
    return _bridge(V, G.maximum(G.T).tocsr())


def _bridge(V, G):
    """``G`` with each of its connected components but the largest joined to the other points by
    its shortest Euclidean edge, until it is connected. A cloud is taken as a sample of one
    surface: where the sampling is anisotropic (a thin ear or tail of a TOSCA_r dog), a group of
    points can have all its k nearest neighbours among themselves, and the surface is not cut there."""
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    count, labels = connected_components(G, directed=False)
    while count > 1:
        big = np.argmax(np.bincount(labels))
        ends = []
        for c in np.setdiff1d(np.arange(count), [big]):
            inside, outside = np.flatnonzero(labels == c), np.flatnonzero(labels != c)
            d, j = cKDTree(V[outside]).query(V[inside])
            ends.append((inside[np.argmin(d)], outside[j[np.argmin(d)]], d.min()))
        a, b, w = (np.array(x) for x in zip(*ends))
        G = (G + sp.coo_matrix((np.r_[w, w], (np.r_[a, b], np.r_[b, a])), shape=G.shape)).tocsr()
        count, labels = connected_components(G, directed=False)
    return G


def cloud_operators(V, neighbours=LAPLACIAN_NEIGHBOURS):
    """The lumped mass and the stiffness of the point cloud ``V`` (n, 3): ``(A, S)``, two (n, n)
    csr matrices, ``A`` diagonal, ``S`` positive semi-definite with rows summing to zero, from
    ``robust_laplacian.point_cloud_laplacian`` with local triangulations of ``neighbours`` points
    (``laplacian_neighbours``; its default, 30) and its mollification 1e-5."""
    import robust_laplacian

    neighbours = check_positive_int("laplacian_neighbours", neighbours)
    V = np.asarray(V, dtype=np.float64)
    check_distinct(V, "point cloud")  # two copies: a singular Laplacian row
    S, A = robust_laplacian.point_cloud_laplacian(V, n_neighbors=min(neighbours, len(V) - 1))
    return sp.csr_matrix(A), sp.csr_matrix(S)


def cloud_area(V, neighbours=LAPLACIAN_NEIGHBOURS):
    """The area of the point cloud ``V``: the sum of its lumped mass (:func:`cloud_operators`)."""
    return float(cloud_operators(V, neighbours)[0].sum())


def validate_cloud(V, label):
    """Raise :class:`InputError` naming ``label`` if the points ``V`` cannot be used: not an
    (n, 3) array of at least 4 points, non-finite coordinates, or points at one position (a
    zero-length neighbour edge, and two points that no basis can tell apart). Returns None."""
    V = np.asarray(V)
    if V.ndim != 2 or V.shape[1] != 3 or V.shape[0] < 4:
        raise InputError(label, f"a point cloud needs an (n, 3) array of at least 4 points, got shape {V.shape}")
    check_finite_coordinates(label, V)
    check_distinct(V, label)
    return None


def check_distinct(V, label):
    """Raise :class:`InputError` naming ``label`` if two of the points ``V`` (n, 3) are at one
    position (the message of :func:`validate_cloud`); :func:`knn_graph` and
    :func:`cloud_operators` check it too, for points that did not come through a loader."""
    _, position, shared = np.unique(V, axis=0, return_inverse=True, return_counts=True)
    position = position.ravel()
    dup = np.flatnonzero(shared[position] > 1)
    if dup.size:
        i = int(dup[0])
        j = int(dup[(position[dup] == position[i]) & (dup != i)][0])
        raise InputError(
            label,
            f"point cloud with duplicate points: {dup.size} points share a position with another "
            f"(e.g. {i} and {j}); remove the copies (and re-index the ground truth): the method "
            "cannot tell them apart and their neighbour edge has length 0",
        )
    return None
