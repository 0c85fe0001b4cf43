# Stage 1: a mesh scaled to unit area, with its lumped mass and cotangent stiffness. Unusable
# meshes stop the run, or under --keep-going are left out (mesh_input, in common.smk).

rule shape:
    input:
        mesh=mesh_input,
    output:
        PATHS["shape"],
    params:
        scale=lambda wc: plan.datasets[wc.dataset].scale,
        laplacian_neighbours=lambda wc: plan.datasets[wc.dataset].laplacian_neighbours,  # clouds only
    benchmark:
        benchmark_file("shape")
    log:
        log_file("shape"),
    threads: 1
    resources:
        mem_mb=lambda wc: plan.mem_mb("shape", wc.dataset, wc.shape),
    script:
        "../scripts/shape.py"


# Under --keep-going, one job per unusable mesh (requested by `rule all`): it fails with the
# mesh's one-line message, so that the run reports it and ends in error. Its output is never made.
rule unusable_mesh:
    input:
        mesh=mesh_input,
    output:
        PATHS["unusable"],
    params:
        message=lambda wc: plan.unusable_message(wc.dataset, wc.shape),
    log:
        log_file("unusable_mesh"),
    threads: 1
    resources:
        mem_mb=100,
    shell:
        "echo pcgau error: {params.message:q} | tee {log:q} >&2; exit 1"
