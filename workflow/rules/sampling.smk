# Stage 2: the q centres of the Gaussians, by Euclidean farthest point sampling.


rule fps:
    input:
        shape="results/{dataset}/shapes/{shape}.h5",
    output:
        "results/{dataset}/fps/{shape}_q{q}.h5",
    benchmark:
        "results/benchmarks/fps/{dataset}/{shape}_q{q}.tsv"
    threads: 1
    resources:
        mem_mb=lambda wc: plan.mem_mb("fps", wc.dataset, wc.shape, int(wc.q)),
    script:
        "../scripts/fps.py"
