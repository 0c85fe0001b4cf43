"""Report adapter: the Markdown table of benchmarks/results.md (written by benchmarks/run.py) as HTML."""

from pcgau import tables
from pcgau.store import atomic_path
from pcgau.workflow.job import one_line_errors

with one_line_errors("benchmark_table", snakemake.log):
    with open(snakemake.input[0]) as fh:
        columns, rows, text = tables.markdown_table(fh.read())
    with atomic_path(snakemake.output[0]) as tmp, open(tmp, "w") as fh:
        fh.write(tables.to_html(rows, columns, "Benchmarks: pcgau against pyFM and scipy, side by side", text))
