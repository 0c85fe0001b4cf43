# Stage 3: geodesic distances, each file named by its backend (edges, heat or exact,
# pcgau.geometry.geodesics). From the q centres (n x q float32, shared by every sigma and
# normalization of PC-GAU; the backend is the basis's `geodesics`) and, for evaluation, between
# all vertices (n x n float32; the backend is `evaluation.geodesics`, so that changing it reruns
# these files and the metrics read from them, not the bases).


rule geodesics:
    input:
        shape=PATHS["shape"],
        fps=PATHS["fps"],
    output:
        PATHS["geodesics"],
    params:
        q=lambda wc: plan.q_value(wc.q),
        geodesics=lambda wc: plan.geodesics_value(wc.geodesics),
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
        PATHS["evalgeo"],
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
