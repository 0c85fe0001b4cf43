"""Relative-error figure adapter: the per-pair RE of every basis against the reference basis
(``snakemake.params.reference_basis``) on one dataset, from results/tables/pairs.csv, failed maps
marked (threshold: pcgau.evaluation.relative.FAIL_RATIO)."""

from pcgau import plots
from pcgau.evaluation import relative
from pcgau.io import tablefiles
from pcgau.io.atomic import atomic_paths
from pcgau.workflow.job import one_line_errors

with one_line_errors("fig_relative_error", snakemake.log), atomic_paths(snakemake.output) as out:
    dataset, reference = snakemake.wildcards.dataset, snakemake.params.reference_basis
    rows = [r for r in tablefiles.read_csv(snakemake.input.pairs) if r["dataset"] == dataset]
    comparisons = relative.pair_comparisons(rows, list(snakemake.params.bases))  # the reference last
    plots.plot_relative_errors(
        comparisons,
        out,
        f"Relative error against {plots.basis_label(reference)} per pair ({dataset})",
        relative.FAIL_RATIO,
        reference=reference,
        dpi=snakemake.params.dpi,
    )
