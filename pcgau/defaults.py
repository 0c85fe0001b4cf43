"""Every default of the package, and the few names the layers share: one table, imported by all.

A leaf module: it imports nothing of the package. The bases' and methods' parameters
(:class:`pcgau.registry.Param`) take their defaults from :data:`DEFAULTS`; so do the metrics,
the evaluation, the figures and the workflow's config schema (generated from the registry).
"""

# The paper's parameters: basis size k; PC-GAU's q Gaussians, normalized, centred by Euclidean
# farthest point sampling; NO17 from 200 LB eigenpairs with 5 ICP passes; ZoomOut from NO17 at
# k0=20. Some defaults are not the paper's (PRESETS["paper"] and BASIS_PRESETS["paper"] restore
# them; docs/benchmarks.md measures why): PC-GAU's Gaussians have amplitude 0.03 (the paper's
# 0.05) on heat-method distances (the paper's: along the edges); NO17 adds 5 fixed-size
# iterations after its ICP passes and runs from two starts (in the basis and in LB; the first
# also refined in LB and back), keeping the map of lowest spectral leak, and ZoomOut runs from
# two first maps along both upsampling paths, keeps the one of lowest spectral leak and polishes
# it beside as many LB eigenfunctions as the basis has atoms.
DEFAULTS = {
    "k": 60,
    "q": 1000,
    "sigma": 0.03,
    "normalize": True,
    "sampling": "euclidean",
    # the geodesic distances (pcgau.geometry.geodesics) of PC-GAU's Gaussians (and its variants'):
    # auto is the heat method on a mesh, the neighbour graph on a point cloud
    "geodesics": "auto",
    # those of the evaluation (the AGE, the locality metrics): along the edges, the paper's
    "evaluation_geodesics": "edges",
    # a point cloud's geodesics: shortest paths in its symmetric k-nearest-neighbour graph
    "cloud_neighbours": 10,
    # a point cloud's mass and stiffness: robust-laplacian's local triangulations of this many neighbours
    "laplacian_neighbours": 30,
    # the methods a run matches with when none are named (config/config.yaml's `methods`); the
    # partial method (pcgau.matching.partial) is for partial shapes and is named when wanted
    "methods": ("gt", "no17", "zoomout"),
    "k0": 20,
    "icp": 5,
    "fixed_iters": 5,
    "start": "auto",
    "n_lb": 200,
    "upsample": "auto",
    "final_iters": 10,
    "init": "auto",
    # ZoomOut's last fixed-size iterations stack the basis with this many LB eigenfunctions ("k":
    # as many as the basis has atoms; 0: none, the paper; 110 gives both bases lower errors but
    # narrows PC-GAU's lead, docs/benchmarks.md)
    "polish": "k",
    "area_ratio": 0.0,  # the partial method's slope; 0: the target's area over the source's
    "indicator": 0,  # the partial method's rounds of its overlap indicator on the source; 0: none
    # the weight of NO17's orientation-preserving term without landmarks (pcgau.matching.orientation)
    "orient": 10.0,
    # the basis of the command line and the library when none is named, and the basis that the
    # workflow's relative errors (RE, MRE) are computed against
    "basis": "pcgau",
    "reference": "lb",
    # the variants of pcgau.bases.variants: the multi-amplitude dictionary, the LB + PC-GAU hybrid
    "sigmas": (0.02, 0.05, 0.1),
    "k_lb": 30,
    # pcgau_auto (pcgau.bases.auto): the amplitudes it tries, geometric from sigma_min to sigma_max
    "sigma_min": 0.005,
    "sigma_max": 0.16,
    "steps": 11,
    # the paper's locality metrics (section 3.3): EGDC over the s nearest embeddings, MGD over t
    "s": 80,
    "t": 10,
    # the workflow's evaluation: above this vertex count no n x n geodesic matrix is stored
    "full_geodesics_max_n": 12000,
    # the figures: Figure 2's atoms (0 is the first), the files of each figure (the PNG always),
    # the PNGs' resolution, Figure 1's pairs per dataset (a number or "all")
    "atoms": (1, 2, 3, 5, 10, 20),
    "format": ("png", "pdf"),
    "dpi": 200,
    "pairs": 6,
}

PRESETS = {"paper": {"fixed_iters": 0, "start": "own", "upsample": "own", "init": "k0", "polish": 0}}
"""Named sets of the methods' parameters that differ from :data:`DEFAULTS`: ``paper`` is the
pipeline of the paper (Table 2: NO17 with ICP only, solved in the basis itself; ZoomOut from NO17
solved at k0, upsampled in the basis itself, no polish), with PC-GAU's of :data:`BASIS_PRESETS`. The library
takes them as keywords (``basis(S, **BASIS_PRESETS["paper"])``, ``match(..., **PRESETS["paper"])``),
the command line as ``--preset paper``, the workflow as ``--configfile config/presets/paper.yaml``."""

BASIS_PRESETS = {"paper": {"sigma": 0.05, "geodesics": "edges"}}
"""PC-GAU's parameters of each of :data:`PRESETS` (the paper's: amplitude 0.05, edge-graph
distances)."""

LB = "lb"
"""The Laplace-Beltrami basis: NO17's descriptors are built from its eigenpairs, and ZoomOut's
``upsample: lb`` path runs in it, whatever bases are compared."""

UPSAMPLE = ("own", LB, "auto")
"""ZoomOut's paths from k0 to k, and NO17's starts: in the basis itself (the paper), in LB, or
both (see :func:`pcgau.matching.zoomout.run_zoomout_sizes` and
:func:`~pcgau.matching.methods.run_no17`)."""

ZOOMOUT_INITS = ("k0", "no17", "auto")
"""ZoomOut's first maps: NO17 solved at k0 atoms (the paper), the map of the method ``no17`` at k
projected onto the first k0 atoms, or both (see :func:`pcgau.matching.zoomout.run_zoomout_sizes`)."""

SECOND_PATHS = ("upsample", "start")
"""The methods' parameters that choose among :data:`UPSAMPLE`: ZoomOut's, NO17's (ZoomOut's too,
unless it starts from NO17 solved at k0, ``init: k0``)."""


def acting(params):
    """A method's parameters ``{name: value}`` without those that do not act on its map: NO17's
    ``start`` in ZoomOut from NO17 solved at k0 (``init: k0``). The workflow's jobs get these, so
    that a parameter that cannot change a map does not rerun it."""
    return {n: v for n, v in params.items() if not (n == "start" and params.get("init") == "k0")}


def second_paths(params):
    """The paths of :data:`UPSAMPLE` that a method's parameters ``{name: value}`` ask for."""
    return {v for n, v in acting(params).items() if n in SECOND_PATHS}


def polish_size(polish, k):
    """The LB eigenfunctions ZoomOut's ``polish`` stacks beside a basis of k atoms: k for ``"k"``,
    else ``polish`` itself (0: none)."""
    return k if polish == "k" else polish


PLUGINS_ENV = "PCGAU_PLUGINS"
"""The environment variable naming the plug-in modules or files (see :mod:`pcgau.registry`)."""
