"""Stage 4 adapter: a basis of one shape, by the registry entry its slug names
(pcgau.registry): from the stored (n, q) geodesics when the basis is built from them (PC-GAU),
else from the shape itself."""

import inspect

from pcgau import registry
from pcgau.artifacts import read_shape, with_lb
from pcgau.store import read_artifact, write_artifact
from pcgau.workflow.job import one_line_errors, provenance
from pcgau.workflow.paths import parse_basis_slug

with one_line_errors(snakemake.rule, snakemake.log):
    wc, inp = snakemake.wildcards, snakemake.input
    name, params = parse_basis_slug(wc.slug)
    spec, k = registry.basis(name), int(wc.kmax)
    shape = read_shape(inp.shape)
    if spec.needs_lb:  # the LB eigenpairs from the LB stage, not a new solve
        with_lb(shape, inp.eigen)
    data = {}
    if spec.needs_geodesics:
        d = read_artifact(inp.geodesics, required=("D", "centers"))[0]
        data["Phi"] = spec.from_geodesics(shape, d["D"], d["centers"], k, **params)
        data["centers"] = d["centers"]
    else:
        workers = {"workers": snakemake.threads} if "workers" in inspect.signature(spec.compute).parameters else {}
        data["Phi"] = spec.compute(shape, k, **params, **workers)
    if spec.extras:
        data.update(spec.extras(shape, k))
    write_artifact(snakemake.output[0], data, provenance(wc, stage="basis", basis=name, **params), inp)
