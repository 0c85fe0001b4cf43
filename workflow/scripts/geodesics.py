"""Stage 3 adapter: geodesic distances from the q centres, (n, q) float32 (the precision
pcgau.pc_gau_basis uses), with the backend ``params.geodesics`` (edges, heat, exact)."""

import numpy as np

from pcgau import geodesics_from
from pcgau.geometry.geodesics import basis_backend, require_finite
from pcgau.io.artifacts import read_shape
from pcgau.io.store import read_artifact, write_artifact
from pcgau.workflow.job import one_line_errors, provenance

with one_line_errors("geodesics", snakemake.log):
    shape = read_shape(snakemake.input.shape)
    centers = read_artifact(snakemake.input.fps, required=("centers",))[0]["centers"]
    method = basis_backend(snakemake.params.geodesics, shape.F)  # auto: heat on a mesh, edges on a cloud
    neighbours = snakemake.params.neighbours  # a point cloud's neighbour graph (edges)
    D = geodesics_from(
        shape.V, shape.F, centers, dtype=np.float32, workers=snakemake.threads, method=method, neighbours=neighbours
    )
    require_finite(D, shape.name)
    write_artifact(
        snakemake.output[0],
        {"D": D, "centers": centers},
        provenance(snakemake.wildcards, stage="geodesics", q=len(centers), geodesics=method),
        snakemake.input,
        compression="gzip",  # lossless: 23% smaller on a 5k-vertex TOSCA_r mesh
    )
