"""Sweep plot adapter: mean AGE against one swept parameter (others at their first value)."""

from pcgau import plots, tables
from pcgau.artifacts import one_line_errors

with one_line_errors("fig_sweep"):
    rows = tables.sweep_rows(tables.read_csv(snakemake.input.pairs), snakemake.wildcards.param, snakemake.params.reference)
    plots.plot_sweep(rows, snakemake.wildcards.param, snakemake.output[0])
