# Stages 6 and 7a, batched: one job per pair, basis and method computes, at every k of the run,
# the functional map C with its point-wise map (target -> source) and then, on a dataset with
# ground truth, the geodesic error of that map at every corresponded point and its mean (AGE).
# One artifact per k, as before; one job reads the shapes and bases once for all of them,
# computes NO17's descriptors once (from the LB stage's eigenpairs: about 0.4 s for a pair of
# 5k-vertex shapes, against 9 MB a pair on disk when they were a stage of their own), searches
# the distances of its errors (no n x n matrix) and runs ZoomOut once to the largest k (the
# smaller ones are on its way: pcgau.pipeline.match_sizes). The Python start and the reads,
# repeated per k, were most of a map's time when hundreds of pairs were run. A new k reruns the
# pair's job.

PAIR_PARAMS = dict(  # the values the job computes with; only the method's own, so that a new k0 reruns ZoomOut maps only
    correspondence=lambda wc: plan.datasets[wc.dataset].correspondence,
    method=lambda wc: plan.method_params(wc.method),
    descriptors=lambda wc: plan.pair_descriptors(wc.method, wc.dataset, wc.source, wc.target),
    setting=lambda wc: plan.setting(wc.basis).as_job(),
    ks=plan.ks,
    pair_metrics=plan.metric_params("pair"),  # {metric: {param: value}} (with ground truth)
    geodesics=plan.evaluation_geodesics,  # the evaluation's backend, of the distances searched
)


# One rule per kind of dataset, from one definition: "pair" on the datasets with ground truth
# (the map and its metrics), "fmap" on the others (the map only).
for _name, _has_gt in (("pair", True), ("fmap", False)):

    rule:
        name:
            _name
        input:
            unpack(pair_inputs),
        output:  # named by k (fmap_k20, pair_metrics_k20, ...), the sizes of params.ks
            **per_size("fmap", plan.ks),
            **(per_size("pair_metrics", plan.ks) if _has_gt else {}),
        wildcard_constraints:
            dataset=plan.dataset_regex(has_gt=_has_gt),
        params:
            **PAIR_PARAMS,
        benchmark:
            benchmark_file(_name)
        log:
            log_file(_name),
        threads: 1
        resources:
            mem_mb=pair_mem_mb(_name),
        script:
            "../scripts/pair.py"
