"""Stage 7 adapter: a basis's per-vertex Dis, EGDC, MGD, Dirichlet energies, orthonormality
and approximation error of test functions on one shape, at every k of the run (its first k
atoms); one artifact per k, the outputs named ``shape_metrics_k<k>``."""

import numpy as np

from pcgau import metrics
from pcgau.artifacts import evaluation_geodesics, read_basis, read_shape
from pcgau.store import write_artifact
from pcgau.workflow.job import one_line_errors, provenance
from pcgau.workflow.paths import parse_basis_slug, sizes_of

with one_line_errors("shape_metrics", snakemake.log):
    wc, out = snakemake.wildcards, snakemake.output
    ks = sizes_of(out, "shape_metrics")
    shape = read_shape(snakemake.input.shape)
    atoms, _, _ = read_basis(snakemake.input.basis, max(ks))
    D = evaluation_geodesics(snakemake.input.evalgeo, shape)  # None above full_geodesics_max_n
    funcs = metrics.test_functions(shape.V, shape.F)
    kind, bparams = parse_basis_slug(wc.basis)
    # without the stored matrix, bounded searches find the distances the metrics need, exactly
    per_k = metrics.embedding_metrics_sizes(atoms, ks, D, s=int(wc.s), t=int(wc.t), mesh=(shape.V, shape.F))
    for k, emb in zip(ks, per_k):
        Phi = atoms[:, :k]
        energy = metrics.dirichlet_energy(Phi, shape.stiffness, shape.mass)
        approx = metrics.approximation_error(Phi, shape.mass, funcs)
        params = provenance(wc, stage="shape_metrics", basis=kind, slug=wc.basis, k=k, **bparams)
        params.update({m: float(np.mean(v)) for m, v in emb.items()})
        params.update(
            orthonormality=metrics.orthonormality_error(Phi, shape.mass),
            approximation_error=float(np.mean(approx)),
            dirichlet_mean=float(np.mean(energy)),
        )
        write_artifact(
            out[f"shape_metrics_k{k}"], dict(emb, dirichlet=energy, approximation=approx), params, snakemake.input
        )
        print(f"{wc.shape}, {wc.basis} k={k}: " + ", ".join(f"{m} {params[m]:.4g}" for m in emb), flush=True)
