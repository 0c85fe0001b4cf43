# Stage 0: generated datasets. One rule per synthetic dataset of the config (its outputs,
# one mesh and one .vts per shape, depend on that dataset's shape count).

for _name, _ds in plan.datasets.items():
    if _ds.kind != "synthetic":
        continue

    rule:
        name: f"synthetic_{_name}"
        output:
            meshes=[_ds.meshes[s] for s in _ds.shapes],
            vts=[_ds.vts(s) for s in _ds.shapes],
        params:
            **_ds.generate,
            outdir=lambda wc, output: os.path.dirname(output.meshes[0]),
        benchmark:
            benchmark_file("synthetic", dataset=_name)
        log:
            log_file("synthetic", dataset=_name),
        threads: 1
        resources:
            mem_mb=resources_mb("synthetic"),
        script:
            "../scripts/synthetic.py"
