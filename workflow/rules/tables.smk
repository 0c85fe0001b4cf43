# Stage 8: the tables (CSV, Markdown and an HTML copy for the report), from the metrics.


from pcgau.tables import FAIL_RATIO

TABLE_CAPTIONS = os.path.join(workflow.basedir, "reports", "captions")


def table_report(name, title):
    return report(f"results/tables/{name}.html", caption=os.path.join(TABLE_CAPTIONS, f"{name}.rst"),
                  category="Tables", labels={"table": title})


rule tables:
    input:
        plan.table_inputs(),
    output:
        pairs_csv="results/tables/pairs.csv",
        pairs_md="results/tables/pairs.md",
        pairs_html=table_report("pairs", "pairs.csv"),
        shapes_csv="results/tables/shapes.csv",
        shapes_md="results/tables/shapes.md",
        shapes_html=table_report("shapes", "shapes.csv"),
        table1_csv="results/tables/table1.csv",
        table1_md="results/tables/table1.md",
        table1_html=table_report("table1", "Table 1"),
        table2_csv="results/tables/table2.csv",
        table2_md="results/tables/table2.md",
        table2_html=table_report("table2", "Table 2"),
        failed_csv="results/tables/failed.csv",
        failed_md="results/tables/failed.md",
        failed_html=table_report("failed", "failed maps"),
        notes_md="results/tables/notes.md",
        notes_html=table_report("notes", "notes"),
    params:
        notes=plan.notes(),
        bases=plan.display_order,  # the column groups of Tables 1 and 2, the reference last
        reference=plan.reference_basis,  # also for the captions
        fail_ratio=FAIL_RATIO,  # for the captions: the threshold lives in pcgau.tables
    benchmark:
        "results/benchmarks/tables/tables.tsv"
    threads: 1
    resources:
        mem_mb=1000,
    script:
        "../scripts/tables.py"


rule benchmark_table:  # the committed side-by-side benchmarks (benchmarks/results.md), for the report
    input:
        os.path.join(workflow.basedir, "benchmarks", "results.md"),
    output:
        table_report("benchmarks", "benchmarks"),
    threads: 1
    resources:
        mem_mb=300,
    script:
        "../scripts/benchmark_table.py"
