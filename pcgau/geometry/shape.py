"""A mesh ready for the method: scaled to unit area, with its lumped mass and cotangent stiffness.

    from pcgau.geometry.shape import load_shape
    M = load_shape("tr_reg_000.off")     # M.V (n, 3), M.F (m, 3), M.mass, M.stiffness
    evals, Phi = M.lb(60)                # LB eigenpairs, computed once per k

Every basis (:func:`pcgau.pipeline.basis`) and matching method (:func:`pcgau.pipeline.match`)
takes a :class:`Shape`; the workflow stores one per mesh (:func:`pcgau.io.artifacts.write_shape`).
"""

import os
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, check_positive_int, warn_mesh
from .cloud import LAPLACIAN_NEIGHBOURS, cloud_area, cloud_operators, is_cloud
from .laplacian import cotmatrix, lb_basis, lb_solve_size, massmatrix
from .load import load_mesh
from .mesh import check_connected, keep_body, normalize_area


@dataclass
class Shape:
    """A mesh scaled to unit area with its lumped mass and cotangent stiffness."""

    name: str
    V: np.ndarray
    F: np.ndarray
    mass: object = None
    stiffness: object = None
    kept: np.ndarray = None  # (n,) the file's id of each vertex, when stray pieces were dropped (else None)
    eigen: dict = field(default_factory=dict, repr=False)  # LB eigenpairs known: {k: (evals, Phi)}
    file_vertices: int = None  # the file's vertex count, when stray pieces were dropped (else None)

    @property
    def n(self):
        return self.V.shape[0]

    @property
    def n_file(self):
        """The vertex count of the mesh's file (``n`` unless stray pieces were dropped)."""
        return self.file_vertices or self.n

    def file_ids(self, ids):
        """Vertex ids of this shape as the file's ids (``kept[ids]``; the same ids when whole)."""
        ids = np.asarray(ids, np.int64)
        return ids if self.kept is None else self.kept[ids]

    def from_file(self):
        """(n_file,) int64: this shape's id of each vertex of the file, -1 where it was dropped."""
        if self.kept is None:
            return np.arange(self.n)
        out = -np.ones(self.n_file, np.int64)
        out[self.kept] = np.arange(self.n)
        return out

    def lb(self, k):
        """LB eigenpairs (evals (k,), Phi (n, k)): the first k of the first solve known with at
        least k (:meth:`set_lb`, or an earlier call), else solved for now and kept."""
        for evals, Phi in self.eigen.values():
            if len(evals) >= k:
                return evals[:k], Phi[:, :k]
        evals, Phi = self.set_lb(*lb_basis(self.V, self.F, lb_solve_size(k, self.n), self.mass, self.stiffness))
        return evals[:k], Phi[:, :k]

    def set_lb(self, evals, Phi):
        """Keep LB eigenpairs computed elsewhere (the workflow's LB artifact), so that :meth:`lb`
        does not solve again for as many of them; returns them."""
        self.eigen.setdefault(len(evals), (evals, Phi))
        return self.eigen[len(evals)]


#: how a mesh is scaled when loaded: to unit area (the method's), or as in its file
SCALES = ("unit_area", "file")


def load_shape(path, largest=None, warn=True, scale="unit_area", laplacian_neighbours=LAPLACIAN_NEIGHBOURS):
    """Load, validate and scale a mesh to unit area; build its mass and stiffness.

    ``scale="file"`` keeps the file's scale instead: for partial shapes written at the scale of
    their full shape (:mod:`pcgau.synthetic.partial`), whose area ratio to it is then kept (a part
    scaled to unit area on its own would be larger than the body it was cut from).

    A mesh in several connected components is kept on its largest one when the others are
    stray pieces (together at most 2% of the vertices and of the area,
    :func:`~pcgau.geometry.mesh.keep_body`), with one :class:`~pcgau.errors.MeshWarning`;
    comparable components (two bodies) are an :class:`~pcgau.errors.InputError`. ``largest``
    True keeps the largest component whatever the others; False refuses any disconnected mesh.
    When vertices were dropped, ``Shape.kept`` (n,) maps the shape's vertex ids to the file's
    and ``Shape.n_file`` the file's vertex count (ground truth and landmarks read from files
    are restricted to them: :meth:`~pcgau.geometry.correspondence.Correspondence.on`). A mesh
    accepted with a warning (self-contact, non-manifold edges, stray pieces; see
    :func:`~pcgau.geometry.mesh.validate_mesh`) warns once, unless ``warn`` is false.
    A point cloud's mass and stiffness (and so its area) are robust-laplacian's on local
    triangulations of ``laplacian_neighbours`` points (:func:`~pcgau.geometry.cloud.cloud_operators`);
    a mesh ignores it.
    """
    laplacian_neighbours = check_positive_int("laplacian_neighbours", laplacian_neighbours)
    V, F = load_mesh(path, warn=warn)
    n_file, kept = V.shape[0], None
    if largest is False:
        check_connected(V, F, path)
    else:
        V, F, kept, note = keep_body(V, F, path, force=bool(largest))
        if note and warn:
            warn_mesh(path, note)
    if scale not in SCALES:
        raise InputError("scale", f"unknown {scale!r}; choose one of {', '.join(SCALES)}")
    name = os.path.splitext(os.path.basename(os.fspath(path)))[0]
    if is_cloud(F):  # its area is its mass's: one solve at the file's scale, one at unit area
        if scale == "unit_area":
            V = np.asarray(V, dtype=np.float64) / np.sqrt(cloud_area(V, laplacian_neighbours))
        mass, stiffness = cloud_operators(V, laplacian_neighbours)
    else:
        if scale == "unit_area":
            V = normalize_area(V, F)
        mass, stiffness = massmatrix(V, F), cotmatrix(V, F)
    return Shape(name, V, F, mass, stiffness, kept, file_vertices=None if kept is None else n_file)


#: what a map in the files' vertex ids gives a target vertex dropped with a stray piece
DROPPED = -1


def map_to_file(p2p, M, N):
    """A point-wise map N -> M in the shapes' vertex ids as the files' ids: (n_file_N,) int64, the
    file's source vertex of each vertex of the target's file, :data:`DROPPED` (-1) for a target
    vertex dropped with a stray piece. The map itself when neither shape lost any."""
    p2p = M.file_ids(p2p)
    if N.kept is None:
        return p2p
    out = np.full(N.n_file, DROPPED, np.int64)
    out[N.kept] = p2p
    return out


def map_from_file(p2p, M, N):
    """The inverse of :func:`map_to_file`: a map in the files' ids as the shapes' ids, (n_N,) int64."""
    p2p = np.asarray(p2p, np.int64)
    if N.kept is not None:
        p2p = p2p[N.kept]
    return p2p if M.kept is None else M.from_file()[p2p]
