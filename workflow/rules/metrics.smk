# Stage 7b: metrics per shape and basis: per-vertex Dis, EGDC and MGD, the atoms' Dirichlet
# energies, orthonormality and function-approximation errors. (Per-pair metrics are made with
# the map, in maps.smk.)


rule shape_metrics:
    input:
        basis=lambda wc: plan.basis_file(wc.dataset, wc.shape, wc.basis),
        shape=PATHS["shape"],
        evalgeo=PATHS["evalgeo"],
    output:
        PATHS["shape_metrics"],
    benchmark:
        benchmark_file("shape_metrics")
    log:
        log_file("shape_metrics"),
    threads: 1
    resources:
        mem_mb=lambda wc: plan.mem_mb("metrics", wc.dataset, wc.shape),
    script:
        "../scripts/shape_metrics.py"
