"""Stages 6 and 7a adapter: functional map C (k, k) and point-wise map (target -> source) of a
pair, then (when the rule asks for ``metrics``) the geodesic error of the map at every
corresponded point, on the source at unit area, and its mean (AGE).

pcgau.pipeline.match with what the method declares (pcgau.registry): the ground truth
(``needs_gt``), the descriptors stored by the descriptor stage (``needs_descriptors``), and its
workflow parameters among k0, icp and upsample (ZoomOut under ``zoomout.upsample`` lb/auto: the
LB eigenpairs, and LB's second path, come from the basis stage's files). Metrics:
pcgau.pipeline.evaluate.
"""

from pcgau import pipeline, registry
from pcgau.artifacts import correspondence, evaluation_geodesics, read_basis, read_shape, with_lb
from pcgau.store import read_artifact, write_artifact
from pcgau.workflow.job import one_line_errors, provenance
from pcgau.workflow.paths import parse_basis_slug

with one_line_errors(snakemake.rule, snakemake.log):
    wc, p, inp, out = snakemake.wildcards, snakemake.params, snakemake.input, snakemake.output
    k = int(wc.k)
    M, N = read_shape(inp.source), read_shape(inp.target)
    PM, _, _ = read_basis(inp.basis_source, k)
    PN, _, _ = read_basis(inp.basis_target, k)
    corr = correspondence(p.correspondence, inp.corr, M.n, N.n)
    method = registry.method(wc.method)
    given = {name: getattr(p, name) for name in ("k0", "icp", "upsample") if getattr(p, name, None) is not None}  # what the method takes
    descriptors = None
    if method.needs_descriptors:
        d = read_artifact(inp.descriptors, required=("desc_M", "desc_N"))[0]
        descriptors = (d["desc_M"], d["desc_N"])
    if "eigen_source" in inp.keys():  # LB eigenpairs from the LB stage instead of a new solve
        with_lb(M, inp.eigen_source)
        with_lb(N, inp.eigen_target)
    alt = (read_basis(inp.alt_source, k)[0], read_basis(inp.alt_target, k)[0]) if "alt_source" in inp.keys() else None
    C, p2p = pipeline.match(M, N, PM, PN, wc.method, corr if method.needs_gt else None, k=k, descriptors=descriptors,
                            alt=alt, **given)
    kind, bparams = parse_basis_slug(wc.basis)
    params = provenance(wc, stage="fmap", basis=kind, slug=wc.basis, **bparams)
    params.update(given)
    map_inputs = [f for f in inp if "evalgeo" not in inp.keys() or f != inp.evalgeo]
    write_artifact(out.fmap, {"C": C, "p2p": p2p}, params, map_inputs)
    if "metrics" in out.keys():
        err, age = pipeline.evaluate(M, p2p, corr, evaluation_geodesics(inp.evalgeo, M))
        params.update(stage="pair_metrics", age=age, points=len(err))
        write_artifact(out.metrics, {"error": err, "corr_M": corr.corr_M, "corr_N": corr.corr_N}, params,
                       [out.fmap, inp.source, inp.target, inp.evalgeo, *inp.corr])
