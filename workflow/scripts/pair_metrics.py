"""Stage 7 adapter: geodesic error (on the source, unit area) of a point-wise map, and AGE."""

from pcgau import pipeline
from pcgau.artifacts import correspondence, evaluation_geodesics, one_line_errors, read_shape
from pcgau.store import read_artifact, write_artifact

with one_line_errors("pair_metrics"):
    M, N = read_shape(snakemake.input.source), read_shape(snakemake.input.target)
    d, params = read_artifact(snakemake.input.fmap, required=("p2p",))
    corr = correspondence(snakemake.params.correspondence, snakemake.input.corr, M.n, N.n)
    D = evaluation_geodesics(snakemake.input.evalgeo, M)
    err, age = pipeline.evaluate(M, d["p2p"], corr, D)
    params.update(stage="pair_metrics", age=age, points=len(err))
    write_artifact(snakemake.output[0], {"error": err, "corr_M": corr.corr_M, "corr_N": corr.corr_N}, params, snakemake.input)
