"""Sweep plot adapter: mean AGE against one swept parameter (others at their first value)."""

from pcgau import plots, tables
from pcgau.artifacts import one_line_errors
from pcgau.store import atomic_path

with one_line_errors("fig_sweep"), atomic_path(snakemake.output[0]) as out:
    rows = tables.sweep_rows(tables.read_csv(snakemake.input.pairs), snakemake.wildcards.param, snakemake.params.reference)
    plots.plot_sweep(rows, snakemake.wildcards.param, out)
