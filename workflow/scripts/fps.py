"""Stage 2 adapter: Euclidean farthest point sampling of the ``params.q`` centres."""

from pcgau import sample_vertices
from pcgau.io.artifacts import read_shape
from pcgau.io.store import write_artifact
from pcgau.workflow.job import one_line_errors, provenance

with one_line_errors("fps", snakemake.log):
    shape = read_shape(snakemake.input.shape)
    centers = sample_vertices(shape.V, shape.F, snakemake.params.q, "euclidean")
    write_artifact(
        snakemake.output[0],
        {"centers": centers},
        provenance(snakemake.wildcards, stage="fps", q=snakemake.params.q, sampling="euclidean"),
        snakemake.input,
    )
