# Stage 5: NO17 descriptors of a pair (WKS and landmark heat-kernel maps). They depend on
# the LB eigenpairs and the landmarks only, never on PC-GAU.


rule descriptors:
    input:
        source=pattern("shape", shape="{source}"),
        target=pattern("shape", shape="{target}"),
        lb_source=lambda wc: plan.lb_file(wc.dataset, wc.source),
        lb_target=lambda wc: plan.lb_file(wc.dataset, wc.target),
        corr=lambda wc: plan.datasets[wc.dataset].corr_files(wc.source, wc.target),
    output:
        PATHS["descriptors"],
    params:
        n_lb=plan.n_lb,
        correspondence=lambda wc: plan.datasets[wc.dataset].correspondence,
        landmarks=lambda wc: plan.datasets[wc.dataset].landmark_spec(wc.source, wc.target),
    benchmark:
        benchmark_file("descriptors")
    log:
        log_file("descriptors"),
    threads: 1
    resources:
        mem_mb=lambda wc: plan.mem_mb("descriptors", wc.dataset, wc.source),
    script:
        "../scripts/descriptors.py"
