"""PC-GAU: a functional basis for non-rigid shape matching.

Three lines to a basis::

    import pcgau
    V, F = pcgau.load_mesh("shape.off", normalize=True)
    Phi = pcgau.pc_gau_basis(V, F, q=1000, sigma=0.05, k=60)

Conventions (as in the method): meshes are scaled to unit total area; the mass
matrix is the lumped (diagonal) vertex-area matrix ``A``; every basis is
orthonormal in it (``Phi.T @ A @ Phi = I``); a point-wise map ``p2p`` goes from a
target N to a source M (``p2p[i]`` is the source vertex matched to target vertex
``i``); a functional map ``C`` has shape ``(k_N, k_M)`` and maps coefficients on M
to coefficients on N.
"""

__version__ = "0.1.0"

from .errors import InputError
from .mesh import (
    load_mesh,
    normalize_area,
    massmatrix,
    cotmatrix,
    face_areas,
    validate_mesh,
    connected_components,
    largest_component,
)
from .sampling import fps_euclidean, fps_geodesic, random_sample, sample_vertices
from .geodesics import edge_graph, geodesics_from, geodesic_matrix, geodesic_pairs
from .bases import pc_gau_basis, pc_gau_from_geodesics, lb_basis, sign_convention
from .p2p import p2p_from_fmap, nearest_neighbors
from .fmaps import fmap_from_p2p, fmap_from_pairs, zoomout, no17, icp_refine
from .descriptors import wks, heat_kernel_maps, project
from .correspondence import Correspondence, read_vts, read_map
from . import metrics

__all__ = [
    "InputError", "load_mesh", "normalize_area", "massmatrix", "cotmatrix", "face_areas",
    "validate_mesh", "connected_components", "largest_component", "fps_euclidean",
    "fps_geodesic", "random_sample", "sample_vertices", "edge_graph", "geodesics_from",
    "geodesic_matrix", "geodesic_pairs", "pc_gau_basis", "pc_gau_from_geodesics", "lb_basis",
    "sign_convention", "p2p_from_fmap", "nearest_neighbors", "fmap_from_p2p",
    "fmap_from_pairs", "zoomout", "no17", "icp_refine", "wks", "heat_kernel_maps", "project",
    "Correspondence", "read_vts", "read_map", "metrics",
]
