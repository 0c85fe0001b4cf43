"""Stage 1 adapter: load a mesh, scale it to unit area (or keep its file's scale: ``scale: file``),
store it with mass and stiffness."""

from pcgau.geometry.shape import load_shape
from pcgau.io.artifacts import write_shape
from pcgau.workflow.job import one_line_errors, provenance

with one_line_errors("shape", snakemake.log):
    # warn=False: the plan printed this mesh's MeshWarning, if any, once when the workflow started
    p = snakemake.params
    shape = load_shape(snakemake.input.mesh, warn=False, scale=p.scale, laplacian_neighbours=p.laplacian_neighbours)
    shape.name = snakemake.wildcards.shape
    write_shape(snakemake.output[0], shape, provenance(snakemake.wildcards, stage="shape"), [snakemake.input.mesh])
