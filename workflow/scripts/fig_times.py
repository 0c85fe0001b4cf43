"""Time-per-stage adapter: wall-clock seconds of every job from the rules' benchmark files."""

from pcgau import plots, tables
from pcgau.store import atomic_paths
from pcgau.workflow.job import one_line_errors

with one_line_errors("fig_times", snakemake.log), atomic_paths(snakemake.output) as out:
    plots.plot_times(tables.benchmark_records(snakemake.params.benchmarks), out, dpi=snakemake.params.dpi)
