"""Report adapter: this run's timings, per rule, from the benchmark files of the jobs of the
current config's DAG that have run (pcgau.workflow.report.run_benchmarks asks Snakemake's
--summary which they are, so leftovers of earlier runs are not counted), and each dataset's
parameters; benchmarks.csv (the per-rule table, which the time figure draws), .md and .html."""

import os

from pcgau.io import tablefiles
from pcgau.io.atomic import atomic_dir
from pcgau.workflow.job import one_line_errors
from pcgau.workflow.report import run_benchmarks

out = snakemake.output
with one_line_errors("benchmark_table", snakemake.log), atomic_dir(os.path.dirname(out.csv), "benchmarks") as tmp:
    snakefile = os.path.join(snakemake.scriptdir, "..", "..", "Snakefile")
    records = tablefiles.benchmark_records(run_benchmarks(snakefile, os.getcwd(), dict(snakemake.config)))
    rows = tablefiles.benchmark_rows(records)
    total = sum(r["s"] for r in records)
    tablefiles.write_table(
        rows,
        list(tablefiles.BENCHMARK_COLUMNS),
        os.path.join(tmp, "benchmarks"),
        "Benchmarks: this run's jobs, per rule",
        "Wall-clock seconds (total, median and largest over the rule's jobs) "
        "and the largest peak resident memory (MB) of "
        "the jobs of this config's run, from their Snakemake benchmark files; a job that an earlier run of the same "
        "config made and this one did not rerun counts with its time then. Not counted: this table's job and the time "
        "figure's, which run after it.",
        summary=f"{len(records)} jobs, {total:.1f} s of job wall-clock time in all.",
        extra=[
            ("Parameters of each dataset", list(snakemake.params.parameters), list(snakemake.params.parameter_columns))
        ],
    )
