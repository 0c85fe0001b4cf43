# Stage 4: the bases. PC-GAU from the stored n x q geodesics (one file per q, sigma,
# normalization, with the largest k of the config); LB eigenpairs (as many as the maps or
# the NO17 descriptors need).


rule basis_pcgau:
    input:
        shape="results/{dataset}/shapes/{shape}.h5",
        fps="results/{dataset}/fps/{shape}_q{q}.h5",
        geodesics="results/{dataset}/geodesics/{shape}_q{q}.h5",
    output:
        "results/{dataset}/bases/{shape}/pcgau_q{q}_s{sigma}_n{normalize}_k{kmax}.h5",
    benchmark:
        "results/benchmarks/basis_pcgau/{dataset}/{shape}_q{q}_s{sigma}_n{normalize}_k{kmax}.tsv"
    threads: 2
    resources:
        mem_mb=lambda wc: plan.mem_mb("pcgau", wc.dataset, wc.shape, int(wc.q)),
    script:
        "../scripts/basis_pcgau.py"


rule basis_lb:
    input:
        shape="results/{dataset}/shapes/{shape}.h5",
    output:
        "results/{dataset}/bases/{shape}/lb_k{kmax}.h5",
    benchmark:
        "results/benchmarks/basis_lb/{dataset}/{shape}_k{kmax}.tsv"
    threads: 1
    resources:
        mem_mb=lambda wc: plan.mem_mb("lb", wc.dataset, wc.shape),
    script:
        "../scripts/basis_lb.py"
