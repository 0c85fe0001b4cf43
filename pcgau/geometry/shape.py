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

from .laplacian import cotmatrix, lb_basis, massmatrix
from .load import load_mesh
from .mesh import check_connected, largest_component, normalize_area


@dataclass
class Shape:
    """A mesh scaled to unit area with its lumped mass and cotangent stiffness."""

    name: str
    V: np.ndarray
    F: np.ndarray
    mass: object = None
    stiffness: object = None
    kept: np.ndarray = None  # original vertex ids when only the largest component is kept
    eigen: dict = field(default_factory=dict, repr=False)  # LB eigenpairs known: {k: (evals, Phi)}

    @property
    def n(self):
        return self.V.shape[0]

    def lb(self, k):
        """LB eigenpairs (evals (k,), Phi (n, k)): the first k of the first solve known with at
        least k (:meth:`set_lb`, or an earlier call), else solved for now and kept."""
        for evals, Phi in self.eigen.values():
            if len(evals) >= k:
                return evals[:k], Phi[:, :k]
        return self.set_lb(*lb_basis(self.V, self.F, k, self.mass, self.stiffness))

    def set_lb(self, evals, Phi):
        """Keep LB eigenpairs computed elsewhere (the workflow's LB artifact), so that :meth:`lb`
        does not solve again for as many of them; returns them."""
        self.eigen.setdefault(len(evals), (evals, Phi))
        return self.eigen[len(evals)]


def load_shape(path, largest=False, warn=True):
    """Load, validate and scale a mesh to unit area; build its mass and stiffness.

    A disconnected mesh is an :class:`~pcgau.errors.InputError` unless ``largest`` keeps only its
    largest component (then ``Shape.kept`` maps new vertex ids to the file's). A mesh accepted
    with a :class:`~pcgau.errors.MeshWarning` (self-contact, non-manifold edges; see
    :func:`~pcgau.geometry.mesh.validate_mesh`) warns once, unless ``warn`` is false.
    """
    V, F = load_mesh(path, warn=warn)
    kept = None
    if largest:
        V, F, kept = largest_component(V, F)
    else:
        check_connected(V, F, path)
    V = normalize_area(V, F)
    name = os.path.splitext(os.path.basename(os.fspath(path)))[0]
    return Shape(name, V, F, massmatrix(V, F), cotmatrix(V, F), kept)
