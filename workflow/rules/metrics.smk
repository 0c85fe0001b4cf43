# Stage 7b: metrics per shape and basis: per-vertex Dis, EGDC and MGD, the atoms' Dirichlet
# energies, orthonormality and function-approximation errors. (Per-pair metrics are made with
# the map, in maps.smk.)


rule shape_metrics:
    input:
        basis=lambda wc: plan.basis_file(wc.dataset, wc.shape, wc.basis),
        shape="results/{dataset}/shapes/{shape}.h5",
        evalgeo="results/{dataset}/evalgeo/{shape}.h5",
    output:
        "results/{dataset}/metrics/shapes/{shape}/{basis}_k{k}_s{s}_t{t}.h5",
    benchmark:
        "results/benchmarks/shape_metrics/{dataset}/{shape}/{basis}_k{k}_s{s}_t{t}.tsv"
    threads: 2
    resources:
        mem_mb=lambda wc: plan.mem_mb("metrics", wc.dataset, wc.shape),
    script:
        "../scripts/shape_metrics.py"
