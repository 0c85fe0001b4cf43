"""Stage 5 adapter: NO17 descriptors of a pair from LB eigenpairs and landmarks."""

from pcgau.artifacts import correspondence, landmark_pairs, read_basis, read_shape
from pcgau.descriptors import no17_descriptors
from pcgau.store import write_artifact
from pcgau.workflow.job import one_line_errors, provenance

with one_line_errors("descriptors", snakemake.log):
    nlb = int(snakemake.wildcards.nlb)
    M, N = read_shape(snakemake.input.source), read_shape(snakemake.input.target)
    Phi_M, ev_M, _ = read_basis(snakemake.input.lb_source, nlb)
    Phi_N, ev_N, _ = read_basis(snakemake.input.lb_target, nlb)
    corr = correspondence(snakemake.params.correspondence, snakemake.input.corr, M.n, N.n)
    lm_M, lm_N = landmark_pairs(snakemake.params.landmarks, corr, M)
    desc_M, desc_N = no17_descriptors((ev_M, Phi_M), (ev_N, Phi_N), M.mass, lm_M, lm_N)
    write_artifact(
        snakemake.output[0],
        {"desc_M": desc_M, "desc_N": desc_N, "landmarks_M": lm_M, "landmarks_N": lm_N},
        provenance(snakemake.wildcards, stage="descriptors"),
        snakemake.input,
    )
