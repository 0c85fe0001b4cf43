"""Stage 4 adapter: PC-GAU atoms from the stored (n, q) geodesics."""

from pcgau import pc_gau_from_geodesics
from pcgau.artifacts import one_line_errors, provenance, read_shape
from pcgau.store import read_artifact, write_artifact

with one_line_errors("basis_pcgau"):
    wc = snakemake.wildcards
    shape = read_shape(snakemake.input.shape)
    d = read_artifact(snakemake.input.geodesics, required=("D", "centers"))[0]
    Phi = pc_gau_from_geodesics(d["D"], shape.mass, float(wc.sigma), int(wc.kmax), wc.normalize == "1", d["centers"])
    write_artifact(snakemake.output[0], {"Phi": Phi, "centers": d["centers"]},
                   provenance(wc, stage="basis", basis="pcgau"), snakemake.input)
