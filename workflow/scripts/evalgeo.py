"""Stage 3 adapter: all-pairs geodesics for evaluation, (n, n) float32 (if n <= max_n), with the
backend ``params.geodesics`` (evaluation.geodesics: edges, heat, exact)."""

from pcgau.io.artifacts import read_shape, write_evalgeo
from pcgau.workflow.job import one_line_errors, provenance

with one_line_errors("evalgeo", snakemake.log):
    shape = read_shape(snakemake.input.shape)
    write_evalgeo(
        snakemake.output[0],
        shape,
        snakemake.params.max_n,
        workers=snakemake.threads,
        params=provenance(snakemake.wildcards, stage="evalgeo"),
        geodesics=snakemake.params.geodesics,
        inputs=snakemake.input,
    )
