"""Time-per-stage adapter: wall-clock seconds of every job from the rules' benchmark files."""

from pcgau import plots, tables
from pcgau.artifacts import one_line_errors

with one_line_errors("fig_times"):
    plots.plot_times(tables.benchmark_records(snakemake.params.benchmarks), snakemake.output[0])
