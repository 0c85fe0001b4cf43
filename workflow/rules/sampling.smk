# Stage 2: the q centres of the Gaussians, by Euclidean farthest point sampling.


rule fps:
    input:
        shape=PATHS["shape"],
    output:
        PATHS["fps"],
    benchmark:
        benchmark_file("fps")
    log:
        log_file("fps"),
    threads: 1
    resources:
        mem_mb=lambda wc: plan.mem_mb("fps", wc.dataset, wc.shape, int(wc.q)),
    script:
        "../scripts/fps.py"
