"""Time-per-stage adapter: wall-clock seconds of every job from the rules' benchmark files."""

from pcgau import plots, tables
from pcgau.artifacts import one_line_errors
from pcgau.store import atomic_path

with one_line_errors("fig_times"), atomic_path(snakemake.output[0]) as out:
    plots.plot_times(tables.benchmark_records(snakemake.params.benchmarks), out)
