# Stage 8: the tables (CSV, Markdown and an HTML copy for the report), from the metrics.


from pcgau.evaluation.relative import FAIL_RATIO
from pcgau.evaluation.tables import shapes_caption


rule tables:
    input:
        plan.table_inputs(),
    output:
        **{f"{name}_{ext}": table_output(name, ext) for name, ext in TABLE_FILES},  # pairs_csv, pairs_md, pairs_html, ...
    params:
        notes=plan.notes(),
        bases=plan.display_order,  # the column groups of Tables 1 and 2, the reference last
        reference=plan.reference_basis,  # also for the captions
        fail_ratio=FAIL_RATIO,  # for the captions: the threshold lives in pcgau.evaluation.relative
        shapes_caption=shapes_caption(),  # what the shape metrics' columns are (the registry's captions)
        per_pair=plan.per_pair(),  # every pair with its Figure 1 file, for the per-pair table
        first_settings={b: st.slug for b, st in plan.first_settings().items()},  # the figures' parameters
        k=plan.ks[0],
    benchmark:
        benchmark_file("tables")
    log:
        log_file("tables"),
    threads: 1
    resources:
        mem_mb=1000,
    script:
        "../scripts/tables.py"


BENCHMARKS = {ext: PATHS["table"].format(table="benchmarks", ext=ext) for ext in ("csv", "md", "html")}


rule benchmark_table:  # this run's timings per rule, from the benchmark files of the current DAG's jobs, and its parameters
    input:  # everything but itself and the time figure (which draws its CSV): it runs last
        [f for f in plan.targets() if f not in list(BENCHMARKS.values()) + format_files(PATHS["times_figure"], plan.figure_formats)],
    output:
        **{ext: table_output("benchmarks", ext) for ext in BENCHMARKS},
    params:
        parameters=plan.run_parameters(),
        parameter_columns=plan.run_parameter_columns(),
    benchmark:
        benchmark_file("benchmark_table")
    log:
        log_file("benchmark_table"),
    threads: 1
    resources:
        mem_mb=1000,
    script:
        "../scripts/benchmark_table.py"
