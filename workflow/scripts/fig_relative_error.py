"""Relative-error figure adapter: the per-pair RE of every basis against the reference basis
(``snakemake.params.reference_basis``) on one dataset, from results/tables/pairs.csv, failed maps
marked (threshold: pcgau.tables.FAIL_RATIO)."""

from pcgau import plots, tables
from pcgau.store import atomic_paths
from pcgau.workflow.job import one_line_errors

with one_line_errors("fig_relative_error", snakemake.log), atomic_paths(snakemake.output) as out:
    dataset, reference = snakemake.wildcards.dataset, snakemake.params.reference_basis
    rows = [r for r in tables.read_csv(snakemake.input.pairs) if r["dataset"] == dataset]
    comparisons = tables.pair_comparisons(rows, list(snakemake.params.bases))  # the reference last
    plots.plot_relative_errors(
        comparisons,
        out,
        f"Relative error against {plots.basis_label(reference)} per pair ({dataset})",
        tables.FAIL_RATIO,
        reference=reference,
        dpi=snakemake.params.dpi,
    )
