# Stage 9: the figures (PNG), each in the report with its caption (reports/captions/).
# Per dataset, drawn on its first shape with the first value of every parameter list.

from pcgau.tables import FAIL_RATIO

CAPTIONS = os.path.join(workflow.basedir, "reports", "captions")


def figure_rule_output(name):
    return report(f"results/figures/{{dataset}}/{name}.png", caption=os.path.join(CAPTIONS, f"{name}.rst"),
                  category="Figures", subcategory="{dataset}", labels={"dataset": "{dataset}", "figure": name})


rule fig_transfer:
    input:
        unpack(lambda wc: plan.figure_inputs("fig1_transfer", wc.dataset)),
    output:
        figure_rule_output("fig1_transfer"),
    params:
        fig=lambda wc: plan.figure_params(wc.dataset),
    benchmark:
        "results/benchmarks/fig_transfer/{dataset}.tsv"
    threads: 1
    resources:
        mem_mb=lambda wc: plan.mem_mb("figure", wc.dataset, plan.reference_shape(wc.dataset)),
    script:
        "../scripts/fig_transfer.py"


rule fig_atoms:
    input:
        unpack(lambda wc: plan.figure_inputs("fig2_atoms", wc.dataset)),
    output:
        figure_rule_output("fig2_atoms"),
    params:
        fig=lambda wc: plan.figure_params(wc.dataset),
    benchmark:
        "results/benchmarks/fig_atoms/{dataset}.tsv"
    threads: 1
    resources:
        mem_mb=lambda wc: plan.mem_mb("figure", wc.dataset, plan.reference_shape(wc.dataset)),
    script:
        "../scripts/fig_atoms.py"


rule fig_dirichlet:
    input:
        unpack(lambda wc: plan.figure_inputs("fig4_dirichlet", wc.dataset)),
    output:
        figure_rule_output("fig4_dirichlet"),
    params:
        fig=lambda wc: plan.figure_params(wc.dataset),
    benchmark:
        "results/benchmarks/fig_dirichlet/{dataset}.tsv"
    threads: 1
    resources:
        mem_mb=1000,
    script:
        "../scripts/fig_dirichlet.py"


rule fig_spatial:
    input:
        unpack(lambda wc: plan.figure_inputs("fig5_spatial", wc.dataset)),
    output:
        figure_rule_output("fig5_spatial"),
    params:
        fig=lambda wc: plan.figure_params(wc.dataset),
    benchmark:
        "results/benchmarks/fig_spatial/{dataset}.tsv"
    threads: 1
    resources:
        mem_mb=lambda wc: plan.mem_mb("figure", wc.dataset, plan.reference_shape(wc.dataset)),
    script:
        "../scripts/fig_spatial.py"


rule fig_locality:
    input:
        unpack(lambda wc: plan.figure_inputs("locality", wc.dataset)),
    output:
        figure_rule_output("locality"),
    params:
        fig=lambda wc: plan.figure_params(wc.dataset),
    benchmark:
        "results/benchmarks/fig_locality/{dataset}.tsv"
    threads: 1
    resources:
        mem_mb=lambda wc: plan.mem_mb("figure", wc.dataset, plan.reference_shape(wc.dataset)),
    script:
        "../scripts/fig_locality.py"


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
