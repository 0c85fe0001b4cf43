# Stage 1: a mesh scaled to unit area, with its lumped mass and cotangent stiffness.


rule shape:
    input:
        mesh=lambda wc: plan.mesh_file(wc.dataset, wc.shape),
    output:
        "results/{dataset}/shapes/{shape}.h5",
    benchmark:
        "results/benchmarks/shape/{dataset}/{shape}.tsv"
    threads: 1
    resources:
        mem_mb=lambda wc: plan.mem_mb("shape", wc.dataset, wc.shape),
    script:
        "../scripts/shape.py"
