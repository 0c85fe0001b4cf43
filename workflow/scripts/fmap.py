"""Stage 6 adapter: functional map C (k, k) and point-wise map (target -> source) of a pair.

gt: pcgau.pipeline.match with the ground truth; no17/zoomout: pcgau.pipeline.match with the
descriptors stored by the descriptor stage.
"""

from pcgau import pipeline
from pcgau.artifacts import correspondence, one_line_errors, provenance, read_basis, read_shape
from pcgau.store import read_artifact, write_artifact
from pcgau.workflow_config import parse_basis_slug

with one_line_errors("fmap"):
    wc, p = snakemake.wildcards, snakemake.params
    k = int(wc.k)
    M, N = read_shape(snakemake.input.source), read_shape(snakemake.input.target)
    PM, _, _ = read_basis(snakemake.input.basis_source, k)
    PN, _, _ = read_basis(snakemake.input.basis_target, k)
    if wc.method == "gt":
        corr = correspondence(p.correspondence, snakemake.input.corr, M.n, N.n)
        C, p2p = pipeline.match(M, N, PM, PN, "gt", corr, k=k)
    else:
        d = read_artifact(snakemake.input.descriptors, required=("desc_M", "desc_N"))[0]
        k0 = p.k0 if wc.method == "zoomout" else k
        C, p2p = pipeline.match(M, N, PM, PN, wc.method, k=k, k0=k0, icp=p.icp, descriptors=(d["desc_M"], d["desc_N"]))
    kind, bparams = parse_basis_slug(wc.basis)
    params = provenance(wc, stage="fmap", basis=kind, slug=wc.basis, **bparams)
    if wc.method != "gt":
        params.update(icp=p.icp, **({"k0": k0} if wc.method == "zoomout" else {}))
    write_artifact(snakemake.output[0], {"C": C, "p2p": p2p}, params, snakemake.input)
