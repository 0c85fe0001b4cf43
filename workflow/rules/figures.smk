# Stage 9: the figures (PNG), each in the report with its caption (reports/captions/).
# Per dataset, drawn on its first shape with the first value of every parameter list, by one
# job (workflow/scripts/fig_dataset.py runs each figure's adapter, fig_<name>.py); and the
# dataset's interactive 3D view (HTML, workflow/scripts/view3d.py).

from pcgau.tables import FAIL_RATIO

CAPTIONS = os.path.join(workflow.basedir, "reports", "captions")


def figure_rule_output(name):
    return report(pattern("figure", figure=name), caption=os.path.join(CAPTIONS, f"{name}.rst"),
                  category="Figures", subcategory="{dataset}", labels={"dataset": "{dataset}", "figure": name})


rule fig_dataset:  # the five figures of a dataset in one job: one Python and matplotlib start, not five
    input:
        unpack(lambda wc: plan.dataset_figure_inputs(wc.dataset)),
    output:
        **{name: figure_rule_output(name) for name in FIGURES},
    params:
        fig=lambda wc: plan.figure_params(wc.dataset),
    benchmark:
        benchmark_file("fig_dataset")
    log:
        log_file("fig_dataset"),
    threads: 1
    resources:
        mem_mb=lambda wc: plan.mem_mb("figure", wc.dataset, plan.reference_shape(wc.dataset)),
    script:
        "../scripts/fig_dataset.py"


rule view3d:  # the interactive 3D view of a dataset: Figure 1's panels for every pair, in one HTML file
    input:
        unpack(lambda wc: plan.view3d_inputs(wc.dataset)),
    output:
        report(pattern("view3d"), caption=os.path.join(CAPTIONS, "view3d.rst"), category="Figures",
               subcategory="{dataset}", labels={"dataset": "{dataset}", "figure": "view3d (interactive)"}),
    params:
        view=lambda wc: plan.view3d_params(wc.dataset),
    benchmark:
        benchmark_file("view3d")
    log:
        log_file("view3d"),
    threads: 1
    resources:
        mem_mb=lambda wc: plan.view3d_mem_mb(wc.dataset),
    script:
        "../scripts/view3d.py"


rule fig_relative_error:  # per-pair RE of each basis against the reference, failed maps marked; from the pairs table
    input:
        pairs=PATHS["table"].format(table="pairs", ext="csv"),
    output:
        figure_rule_output("relative_error"),
    params:
        fail_ratio=FAIL_RATIO,  # for the caption (pcgau.tables.FAIL_RATIO, which the script uses)
        reference_basis=plan.reference_basis,
        bases=plan.display_order,  # the columns' order, the reference last
    benchmark:
        benchmark_file("fig_relative_error")
    log:
        log_file("fig_relative_error"),
    threads: 1
    resources:
        mem_mb=1000,
    script:
        "../scripts/fig_relative_error.py"


rule fig_sweep:
    input:
        pairs=PATHS["table"].format(table="pairs", ext="csv"),
    output:
        report(PATHS["sweep_figure"], caption=os.path.join(CAPTIONS, "sweep.rst"),
               category="Figures", subcategory="sweeps", labels={"figure": "sweep", "parameter": "{param}"}),
    params:
        sweep=lambda wc: plan.sweep_params(wc.param),
    benchmark:
        benchmark_file("fig_sweep")
    log:
        log_file("fig_sweep"),
    threads: 1
    resources:
        mem_mb=1000,
    script:
        "../scripts/fig_sweep.py"


rule fig_times:
    input:
        [f for f in plan.targets() if f != PATHS["times_figure"]],
    output:
        report(PATHS["times_figure"], caption=os.path.join(CAPTIONS, "times.rst"),
               category="Figures", subcategory="time per stage", labels={"figure": "times"}),
    params:
        benchmarks=PATHS["benchmarks"],
    benchmark:
        benchmark_file("fig_times")
    log:
        log_file("fig_times"),
    threads: 1
    resources:
        mem_mb=1000,
    script:
        "../scripts/fig_times.py"
