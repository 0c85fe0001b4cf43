# Stage 3: geodesic distances, each file named by its backend (auto, edges, heat or exact,
# pcgau.geometry.geodesics; auto: heat on a mesh, edges on a point cloud). From the q centres (n x q float32, shared by every sigma and
# normalization of PC-GAU; the backend is the basis's `geodesics`) and, for evaluation with the
# heat or exact backend (`evaluation.geodesics`) on a dataset with ground truth, between all
# vertices (n x n float32): a temporary file, computed once per shape for the pair and shape
# metrics that read it and removed when they are done (`--notemp` keeps it), so that the results
# hold no n x n matrix. Along the edges (the default) no such file exists: each job searches
# the distances it needs (pcgau.evaluation.metrics), the same values bit for bit.


rule geodesics:
    input:
        shape=PATHS["shape"],
        fps=PATHS["fps"],
    output:
        PATHS["geodesics"],
    params:
        q=lambda wc: plan.q_value(wc.q),
        geodesics=lambda wc: plan.geodesics_value(wc.geodesics),
        neighbours=lambda wc: plan.datasets[wc.dataset].cloud_neighbours,  # clouds only
    benchmark:
        benchmark_file("geodesics")
    log:
        log_file("geodesics"),
    threads: 2
    resources:
        mem_mb=lambda wc: plan.mem_mb("geodesics", wc.dataset, wc.shape, plan.q_value(wc.q)),
    script:
        "../scripts/geodesics.py"


rule evalgeo:
    input:
        shape=PATHS["shape"],
    output:
        temp(PATHS["evalgeo"]),
    params:
        max_n=plan.full_geodesics_max_n,
        geodesics=lambda wc: plan.geodesics_value(wc.geodesics),
    benchmark:
        benchmark_file("evalgeo")
    log:
        log_file("evalgeo"),
    threads: 2
    resources:
        mem_mb=lambda wc: plan.mem_mb("evalgeo", wc.dataset, wc.shape),
    script:
        "../scripts/evalgeo.py"
