# Stage 9: the figures (PNG), each in the report with its caption (reports/captions/).
# Per dataset, drawn on its first shape with the first value of every parameter list, by one
# job (workflow/scripts/fig_dataset.py runs each figure's adapter, fig_<name>.py).

from pcgau.tables import FAIL_RATIO

CAPTIONS = os.path.join(workflow.basedir, "reports", "captions")


def figure_rule_output(name):
    return report(f"results/figures/{{dataset}}/{name}.png", caption=os.path.join(CAPTIONS, f"{name}.rst"),
                  category="Figures", subcategory="{dataset}", labels={"dataset": "{dataset}", "figure": name})


rule fig_dataset:  # the five figures of a dataset in one job: one Python and matplotlib start, not five
    input:
        unpack(lambda wc: plan.dataset_figure_inputs(wc.dataset)),
    output:
        **{name: figure_rule_output(name) for name in FIGURES},
    params:
        fig=lambda wc: plan.figure_params(wc.dataset),
    benchmark:
        "results/benchmarks/fig_dataset/{dataset}.tsv"
    threads: 1
    resources:
        mem_mb=lambda wc: plan.mem_mb("figure", wc.dataset, plan.reference_shape(wc.dataset)),
    script:
        "../scripts/fig_dataset.py"


rule fig_relative_error:  # per-pair RE of each basis against the reference, failed maps marked; from the pairs table
    input:
        pairs="results/tables/pairs.csv",
    output:
        figure_rule_output("relative_error"),
    params:
        fail_ratio=FAIL_RATIO,  # for the caption (pcgau.tables.FAIL_RATIO, which the script uses)
        reference_basis=plan.reference_basis,
        bases=plan.display_order,  # the columns' order, the reference last
    benchmark:
        "results/benchmarks/fig_relative_error/{dataset}.tsv"
    threads: 1
    resources:
        mem_mb=1000,
    script:
        "../scripts/fig_relative_error.py"


rule fig_sweep:
    input:
        pairs="results/tables/pairs.csv",
    output:
        report("results/figures/sweep_{param}.png", caption=os.path.join(CAPTIONS, "sweep.rst"),
               category="Figures", subcategory="sweeps", labels={"figure": "sweep", "parameter": "{param}"}),
    params:
        sweep=lambda wc: plan.sweep_params(wc.param),
    benchmark:
        "results/benchmarks/fig_sweep/{param}.tsv"
    threads: 1
    resources:
        mem_mb=1000,
    script:
        "../scripts/fig_sweep.py"


rule fig_times:
    input:
        [f for f in plan.targets() if not f.endswith("times.png")],
    output:
        report("results/figures/times.png", caption=os.path.join(CAPTIONS, "times.rst"),
               category="Figures", subcategory="time per stage", labels={"figure": "times"}),
    params:
        benchmarks="results/benchmarks",
    benchmark:
        "results/benchmarks/fig_times/times.tsv"
    threads: 1
    resources:
        mem_mb=1000,
    script:
        "../scripts/fig_times.py"
