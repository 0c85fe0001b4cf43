# Stage 7: metrics. Per pair: the geodesic error of the point-wise map at every corresponded
# point and its mean (AGE). Per shape and basis: per-vertex Dis, EGDC and MGD, the atoms'
# Dirichlet energies, orthonormality and function-approximation errors.


rule pair_metrics:
    input:
        fmap="results/{dataset}/maps/{source}__{target}/{basis}_{method}_k{k}.h5",
        source="results/{dataset}/shapes/{source}.h5",
        target="results/{dataset}/shapes/{target}.h5",
        evalgeo="results/{dataset}/evalgeo/{source}.h5",
        corr=lambda wc: plan.datasets[wc.dataset].corr_files(wc.source, wc.target),
    output:
        "results/{dataset}/metrics/pairs/{source}__{target}/{basis}_{method}_k{k}.h5",
    params:
        correspondence=lambda wc: plan.datasets[wc.dataset].correspondence,
    benchmark:
        "results/benchmarks/pair_metrics/{dataset}/{source}__{target}/{basis}_{method}_k{k}.tsv"
    threads: 1
    resources:
        mem_mb=lambda wc: plan.mem_mb("metrics", wc.dataset, wc.source),
    script:
        "../scripts/pair_metrics.py"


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
