"""LB, the Laplace-Beltrami basis: the k smallest eigenfunctions of the cotangent Laplacian
(:func:`pcgau.geometry.laplacian.lb_basis`), the standard basis the paper compares PC-GAU with.
The eigenvalues are stored beside the atoms (``evals``)."""

from ..defaults import LB
from ..registry import Basis, Built, register

MB = 8e-6  # one float64 in MB


def _lb(shape, k):
    evals, Phi = shape.lb(k)
    return Built(Phi, {"evals": evals})


register(Basis(LB, "LB", "tab:blue", _lb, memory=lambda n, k, **_: 30 * n * k * MB))  # shift-invert, Lanczos vectors
