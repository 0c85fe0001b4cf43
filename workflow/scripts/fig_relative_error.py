"""Relative-error figure adapter: the per-pair RE of PC-GAU against LB of one dataset, from
results/tables/pairs.csv, failed maps marked (threshold: pcgau.tables.FAIL_RATIO)."""

from pcgau import plots, tables
from pcgau.artifacts import one_line_errors
from pcgau.store import atomic_path

with one_line_errors("fig_relative_error"), atomic_path(snakemake.output[0]) as out:
    dataset = snakemake.wildcards.dataset
    rows = [r for r in tables.read_csv(snakemake.input.pairs) if r["dataset"] == dataset]
    plots.plot_relative_errors(tables.pair_comparisons(rows), out, f"Relative error of PC-GAU against LB per pair ({dataset})",
                               tables.FAIL_RATIO)
