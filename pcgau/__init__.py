"""PC-GAU: a functional basis for non-rigid shape matching.

Three lines to a basis::

    import pcgau
    V, F = pcgau.load_mesh("shape.off", normalize=True)
    Phi = pcgau.pc_gau_basis(V, F, k=60)   # q=1000 Gaussians, sigma=0.03, heat-method distances

Conventions (as in the method): meshes are scaled to unit total area; the mass
matrix is the lumped (diagonal) vertex-area matrix ``A``; every basis is
orthonormal in it (``Phi.T @ A @ Phi = I``); a point-wise map ``p2p`` goes from a
target N to a source M (``p2p[i]`` is the source vertex matched to target vertex
``i``); a functional map ``C`` has shape ``(k_N, k_M)`` and maps coefficients on M
to coefficients on N.
"""

__version__ = "0.1.0"

# The names below are imported on first use (PEP 562), so that ``import pcgau`` is cheap:
# a workflow job pays only for the modules it touches (scipy.optimize, for instance, only
# where NO17 runs).
_EXPORTS = {
    "errors": ["InputError"],
    "geometry.load": ["load_mesh"],
    "geometry.mesh": ["normalize_area", "face_areas", "validate_mesh", "connected_components", "largest_component"],
    "geometry.laplacian": ["massmatrix", "cotmatrix", "lb_basis", "sign_convention"],
    "geometry.sampling": ["fps_euclidean", "fps_geodesic", "random_sample", "sample_vertices"],
    "geometry.geodesics": ["edge_graph", "geodesics_from", "geodesic_matrix", "geodesic_pairs"],
    "geometry.shape": ["Shape", "load_shape"],
    "geometry.correspondence": ["Correspondence", "read_vts", "read_map"],
    "bases.pcgau": ["pc_gau_basis", "pc_gau_from_geodesics"],
    "matching.p2p": ["p2p_from_fmap", "fmap_from_p2p", "nearest_neighbors"],
    "matching.fmaps": ["fmap_from_pairs", "zoomout", "no17", "icp_refine"],
    "matching.descriptors": ["wks", "heat_kernel_maps", "project"],
    "evaluation.metrics": ["geodesic_errors", "embedding_metrics"],
    "pipeline": ["basis", "match", "evaluate"],
}
_WHERE = {name: module for module, names in _EXPORTS.items() for name in names}
__all__ = [name for names in _EXPORTS.values() for name in names] + ["metrics", "registry"]


def __getattr__(name):
    import importlib

    if name in _WHERE:
        value = getattr(importlib.import_module(f".{_WHERE[name]}", __name__), name)
    elif name == "metrics":  # the paper's metrics, as pcgau.evaluation.metrics
        value = importlib.import_module(".evaluation.metrics", __name__)
    elif name == "registry":
        value = importlib.import_module(".registry", __name__)
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
