"""Stage 7 adapter: a basis's per-vertex Dis, EGDC, MGD, Dirichlet energies, orthonormality
and approximation error of test functions on one shape."""

import numpy as np

from pcgau import metrics
from pcgau.artifacts import evaluation_geodesics, read_basis, read_shape
from pcgau.store import write_artifact
from pcgau.workflow.job import one_line_errors, provenance
from pcgau.workflow.paths import parse_basis_slug

with one_line_errors("shape_metrics", snakemake.log):
    wc = snakemake.wildcards
    shape = read_shape(snakemake.input.shape)
    Phi, _, _ = read_basis(snakemake.input.basis, int(wc.k))
    D = evaluation_geodesics(snakemake.input.evalgeo, shape)  # None above full_geodesics_max_n
    # without the stored matrix, bounded searches find the distances the metrics need, exactly
    emb = metrics.embedding_metrics(Phi, D, s=int(wc.s), t=int(wc.t), mesh=(shape.V, shape.F))
    energy = metrics.dirichlet_energy(Phi, shape.stiffness, shape.mass)
    funcs = metrics.test_functions(shape.V, shape.F)
    approx = metrics.approximation_error(Phi, shape.mass, funcs)
    kind, bparams = parse_basis_slug(wc.basis)
    params = provenance(wc, stage="shape_metrics", basis=kind, slug=wc.basis, **bparams)
    params.update({m: float(np.mean(v)) for m, v in emb.items()})
    params.update(orthonormality=metrics.orthonormality_error(Phi, shape.mass),
                  approximation_error=float(np.mean(approx)), dirichlet_mean=float(np.mean(energy)))
    write_artifact(snakemake.output[0], dict(emb, dirichlet=energy, approximation=approx), params, snakemake.input)
