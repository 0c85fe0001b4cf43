"""Memory estimates of the workflow's jobs, for the rules' ``mem_mb``.

A cluster executor (SLURM, Kubernetes) places a job by the memory its rule declares; each
estimate is a model of the job's largest arrays for a mesh of ``n`` vertices (a basis's model is
its registry entry's, :attr:`pcgau.registry.Basis.memory`). :meth:`pcgau.workflow.plan.Plan.mem_mb`
fills in a job's mesh size, q and k.
"""

from .. import registry
from ..defaults import DEFAULTS


def resources_mb(
    stage,
    n=None,
    q=DEFAULTS["q"],
    k=DEFAULTS["n_lb"],
    max_full=DEFAULTS["full_geodesics_max_n"],
    params=None,
    n_lb=0,
):
    """A memory estimate (MB) for one job of ``stage`` on a mesh of ``n`` vertices.

    ``q`` Gaussians, ``k`` atoms (or LB eigenpairs), evaluation matrices kept in full up to
    ``max_full`` vertices; ``params``, a basis job's parameters, go to its memory model; a pair
    job of a method with NO17's descriptors computes them from ``n_lb`` LB eigenpairs.
    Generous by design: Python with numpy, scipy and h5py takes about 300 MB before any data.
    Used as the rules' ``mem_mb`` so that a cluster executor (SLURM, Kubernetes) can place the
    jobs; an unknown ``n`` is taken as 20000.
    """
    n = int(n or 20000)
    full = n <= max_full
    MB = 1e-6 * 8  # one float64 in MB
    est = {
        "synthetic": 100,
        "shape": 60 * n * MB,
        "fps": 10 * n * MB,
        "geodesics": 1.5 * n * q * MB,  # the (n, q) float32 matrix, its shared-memory copy
        # the bases and ZoomOut's products; NO17's (k^2, k^2) operator (formed up to k = 80)
        "fmap": 6 * n * k * MB + (k * k) ** 2 * MB * (k <= 80),
        "evalgeo": (1.5 * n * n * 4e-6) if full else 20 * n * MB,  # the float32 matrix, with room
        # the embedding's nearest neighbours in blocks of 512 rows; then the stored matrix, or
        # the bounded searches (cells' Dijkstra rows, geodesic_pairs' ~200 MB blocks)
        "metrics": 6 * 512 * n * MB + ((n * n * 4e-6) if full else 400),
        "figure": 40 * n * MB,
    }
    # the descriptors (WKS, heat kernels of the landmarks at 200 times: one GEMM), the map, then
    # AGE: the full matrix, or exact bounded searches in ~200 MB blocks
    descriptors = 8 * n * n_lb * MB + 6 * n * 20 * n_lb * MB
    est["pair"] = est["fmap"] + descriptors + ((n * n * 4e-6) if full else 200 + 10 * n * MB)
    # a basis job: the basis's own memory model (pcgau.registry.Basis.memory)
    est = (
        registry.basis(stage).memory_mb(n, k, **{**(params or {}), "q": q})
        if stage in registry.basis_names()
        else est[stage]
    )
    return int(min(300 + est, 512000))


def view3d_mb(shape_ns, target_ns, n_maps):
    """A memory estimate (MB) for the 3D view of a dataset (``rule view3d``): its shapes of
    ``shape_ns`` vertices, pairs whose targets have ``target_ns`` vertices, ``n_maps`` maps per
    pair. The page (plotly's 4.8 MB bundle, then every mesh once and every map and error map as
    base64) is held about three times over (the data, its JSON, the page), beside one shape's
    arrays at a time."""
    page = 5e6 + 4 / 3 * (sum(39 * n for n in shape_ns) + n_maps * sum(8 * n for n in target_ns))
    return int(min(300 + 3 * page / 1e6 + 200 * max(shape_ns, default=0) / 1e6, 512000))


def figure1_mb(n, cells, dpi):
    """The memory (MB) Figure 1 adds to a dataset's figure job: ``cells`` panels of a mesh of ``n``
    vertices (its triangles' projected polygons, sorted, coloured: ~400 bytes a vertex) drawn on
    a canvas of ~2.4 x 2.4 inches a cell, titles and colour bars included, at ``dpi`` (the PNG's
    buffer, then the PDF's or SVG's raster pass and its copies: ~50 bytes a pixel, measured on the
    default synthetic run: 3 methods x 2 bases, 18 cells at 200 dpi, 240 MB above Python's own)."""
    return int(cells * (400 * n + 50 * 1.3 * 2.4**2 * dpi**2) / 1e6)
