# Stage 3: edge-graph geodesic distances. From the q centres (n x q float32, shared by every sigma
# and normalization of PC-GAU) and, for evaluation, between all vertices (n x n float32).


rule geodesics:
    input:
        shape="results/{dataset}/shapes/{shape}.h5",
        fps="results/{dataset}/fps/{shape}_q{q}.h5",
    output:
        "results/{dataset}/geodesics/{shape}_q{q}.h5",
    benchmark:
        "results/benchmarks/geodesics/{dataset}/{shape}_q{q}.tsv"
    threads: 2
    resources:
        mem_mb=lambda wc: plan.mem_mb("geodesics", wc.dataset, wc.shape, int(wc.q)),
    script:
        "../scripts/geodesics.py"


rule evalgeo:
    input:
        shape="results/{dataset}/shapes/{shape}.h5",
    output:
        "results/{dataset}/evalgeo/{shape}.h5",
    params:
        max_n=plan.full_geodesics_max_n,
    benchmark:
        "results/benchmarks/evalgeo/{dataset}/{shape}.tsv"
    threads: 2
    resources:
        mem_mb=lambda wc: plan.mem_mb("evalgeo", wc.dataset, wc.shape),
    script:
        "../scripts/evalgeo.py"
