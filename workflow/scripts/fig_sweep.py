"""Sweep plot adapter: mean AGE against one swept parameter (``snakemake.params.sweep``: the
swept basis, or None for k, the parameter, every basis's reference setting and the reference k)."""

from pcgau import plots
from pcgau.io import tablefiles
from pcgau.io.atomic import atomic_paths
from pcgau.workflow.job import one_line_errors

with one_line_errors("fig_sweep", snakemake.log), atomic_paths(snakemake.output) as out:
    sweep = snakemake.params.sweep
    plots.plot_sweep(
        plots.sweep_rows(tablefiles.read_csv(snakemake.input.pairs), sweep), sweep, out, dpi=snakemake.params.dpi
    )
