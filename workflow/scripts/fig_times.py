"""Time-per-stage adapter: the wall-clock seconds of each rule's jobs, from the run's benchmarks table."""

from pcgau import plots
from pcgau.io import tablefiles
from pcgau.io.atomic import atomic_paths
from pcgau.workflow.job import one_line_errors

with one_line_errors("fig_times", snakemake.log), atomic_paths(snakemake.output) as out:
    plots.plot_times(tablefiles.read_csv(snakemake.input[0]), out, dpi=snakemake.params.dpi)
