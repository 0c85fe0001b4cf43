"""Stage 4 adapter: Laplace-Beltrami eigenpairs (the LB basis, and NO17's descriptors)."""

from pcgau import lb_basis
from pcgau.artifacts import one_line_errors, provenance, read_shape
from pcgau.store import write_artifact

with one_line_errors("basis_lb"):
    shape = read_shape(snakemake.input.shape)
    evals, Phi = lb_basis(shape.V, shape.F, int(snakemake.wildcards.kmax), shape.mass, shape.stiffness)
    write_artifact(snakemake.output[0], {"Phi": Phi, "evals": evals},
                   provenance(snakemake.wildcards, stage="basis", basis="lb"), snakemake.input)
