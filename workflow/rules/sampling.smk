# Stage 2: the q centres of the Gaussians, by Euclidean farthest point sampling.


rule fps:
    input:
        shape=PATHS["shape"],
    output:
        PATHS["fps"],
    params:
        q=lambda wc: plan.q_value(wc.q),
    benchmark:
        benchmark_file("fps")
    log:
        log_file("fps"),
    threads: 1
    resources:
        mem_mb=lambda wc: plan.mem_mb("fps", wc.dataset, wc.shape, plan.q_value(wc.q)),
    script:
        "../scripts/fps.py"
