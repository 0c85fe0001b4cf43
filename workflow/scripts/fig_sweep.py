"""Sweep plot adapter: mean AGE against one swept parameter (``snakemake.params.sweep``: the
swept basis, or None for k, the parameter, every basis's reference setting and the reference k)."""

from pcgau import plots, tables
from pcgau.artifacts import one_line_errors
from pcgau.store import atomic_path

with one_line_errors("fig_sweep"), atomic_path(snakemake.output[0]) as out:
    sweep = snakemake.params.sweep
    plots.plot_sweep(plots.sweep_rows(tables.read_csv(snakemake.input.pairs), sweep), sweep, out)
