# Stage 4: the bases, one rule per registered basis (pcgau.registry; plug-ins too), each file
# named by the basis's slug (a name for its parameters, whose values the job gets as params) and
# the largest k of the config. A basis built from
# geodesics (PC-GAU) reads the stored n x q geodesics of its q; the LB file holds as many
# eigenpairs as the maps or the NO17 descriptors need.

from pcgau import registry

for _basis in registry.bases():

    rule:
        name:
            f"basis_{_basis.name}"
        input:
            unpack(lambda wc: plan.basis_inputs(wc.dataset, wc.shape, wc.slug)),
        output:
            PATHS["basis"],
        wildcard_constraints:
            slug=plan.slug_regex(_basis.name),
        benchmark:
            benchmark_file(f"basis_{_basis.name}", "basis")
        log:
            log_file(f"basis_{_basis.name}", "basis"),
        threads: _basis.threads
        params:
            job=lambda wc: plan.basis_job(wc.dataset, wc.slug),  # the basis, its parameters and k, as values
        resources:
            mem_mb=lambda wc: plan.basis_mem_mb(wc.dataset, wc.shape, wc.slug),
        script:
            "../scripts/basis.py"
