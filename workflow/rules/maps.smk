# Stage 6: the functional map C of a pair, for one basis, method and k, with its point-wise
# map (target -> source).


def fmap_inputs(wc):
    ds = plan.datasets[wc.dataset]
    out = {
        "source": plan.path("shape", dataset=wc.dataset, shape=wc.source),
        "target": plan.path("shape", dataset=wc.dataset, shape=wc.target),
        "basis_source": plan.basis_file(wc.dataset, wc.source, wc.basis),
        "basis_target": plan.basis_file(wc.dataset, wc.target, wc.basis),
    }
    if wc.method == "gt":
        out["corr"] = ds.corr_files(wc.source, wc.target)
    else:
        out["descriptors"] = plan.descriptors_file(wc.dataset, wc.source, wc.target)
    return out


rule fmap:
    input:
        unpack(fmap_inputs),
    output:
        "results/{dataset}/maps/{source}__{target}/{basis}_{method}_k{k}.h5",
    params:  # only what the method uses, so that e.g. a new k0 reruns ZoomOut maps only
        correspondence=lambda wc: plan.datasets[wc.dataset].correspondence if wc.method == "gt" else None,
        k0=lambda wc: plan.k0 if wc.method == "zoomout" else None,
        icp=lambda wc: plan.icp if wc.method != "gt" else None,
    benchmark:
        "results/benchmarks/fmap/{dataset}/{source}__{target}/{basis}_{method}_k{k}.tsv"
    threads: 1
    resources:
        mem_mb=lambda wc: plan.mem_mb("fmap", wc.dataset, wc.source),
    script:
        "../scripts/fmap.py"
