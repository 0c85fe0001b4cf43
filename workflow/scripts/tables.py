"""Stage 8 adapter: read the metrics artifacts' parameters, build and write the tables.

The files are written into a temporary folder and renamed into results/tables/ when all are
complete, so a killed job leaves no half-written table.
"""

import os

from pcgau import registry
from pcgau.evaluation import relative, tables
from pcgau.io import tablefiles
from pcgau.io.atomic import atomic_dir
from pcgau.io.store import read_artifact
from pcgau.workflow.job import one_line_errors

out = snakemake.output
folder = os.path.dirname(out.pairs_csv)  # every output of the rule is in results/tables/

with one_line_errors("tables", snakemake.log), atomic_dir(folder, "tables") as tmp:
    bases, ref = list(snakemake.params.bases), snakemake.params.reference
    records = [read_artifact(f)[1] for f in snakemake.input]
    pairs = tables.pair_rows([r for r in records if r.get("stage") in ("pair_metrics", "fmap")], bases)
    shapes = tables.shape_rows([r for r in records if r.get("stage") == "shape_metrics"], bases)

    def stem(path):
        return os.path.join(tmp, os.path.basename(path).rsplit(".", 1)[0])

    label = {b: registry.basis(b).label for b in bases}
    compared = ", ".join(label[b] for b in bases[:-1]) or "no other basis"
    tablefiles.write_table(
        pairs,
        tables.pair_columns(bases),
        stem(out.pairs_csv),
        "Pairs: average geodesic error per pair, basis, method and parameters",
        f"{tables.pairs_caption()}; empty without ground truth. setting: the basis and its parameters, as in the "
        "file names.",
    )
    tablefiles.write_table(
        shapes,
        tables.shape_columns(bases),
        stem(out.shapes_csv),
        "Shapes: locality and discrimination metrics per shape and basis",
        tables.shapes_caption(),
    )
    tablefiles.write_table(
        tables.table1(shapes, bases),
        tables.table1_columns(bases),
        stem(out.table1_csv),
        "Table 1: EGDC and MGD averaged over the shapes of each dataset",
        "Higher EGDC and lower MGD (1 is ideal) mean better locality preservation.",
    )
    ratio = f"{relative.FAIL_RATIO:g}"
    symmetry = tables.has_symmetry(pairs)  # a dataset with a mirrored ground truth (symmetry:)
    tablefiles.write_table(
        tables.table2(pairs, bases),
        tables.table2_columns(bases, symmetry, tables.has_partial(pairs)),
        stem(out.table2_csv),
        f"Table 2: mean AGE of {', '.join(label.values())} and mean relative error against {label[ref]}",
        f"mre = mean over pairs of RE = (AGE - AGE_{ref}) / AGE_{ref} for {compared}; "
        f"negative means better than {label[ref]}. "
        "median_re, min_re, max_re: the distribution of RE over the pairs (max_re: the basis's worst pair); "
        "suffixed by the basis "
        f"when several are compared. failed_<basis>: pairs where that basis's AGE exceeds {ratio} x the reference's "
        f"(for {label[ref]}: {ratio} x the best other basis's); failed.csv names them."
        + (
            " age_up_to_sym_<basis>: the mean AGE up to symmetry, min(AGE, AGE against the mirrored ground truth), "
            "as the literature reports it (empty for a dataset without symmetry:); mirrored_<basis>: the maps "
            "nearer the mirror image than the ground truth."
            if symmetry
            else ""
        )
        + (
            " coverage: the mean share of the target's ground-truth points with a counterpart on the source "
            "(partial shapes; the AGE averages over those points)."
            if tables.has_partial(pairs)
            else ""
        ),
    )
    tablefiles.write_table(
        relative.failed_rows(pairs, bases),
        relative.comparison_columns(bases),
        stem(out.failed_csv),
        "Failed maps: pairs where one basis's AGE far exceeds the other's",
        f"One row per failed map: the AGE of the failed basis > {ratio} x the other's "
        f"(a basis against {label[ref]}), same dataset, method and k. "
        f"re = (AGE - AGE_{ref}) / AGE_{ref}; ratio = the worse AGE over the better one; "
        "failed = the basis whose map failed.",
        summary=relative.failed_summary(pairs, bases),
    )
    p = snakemake.params
    per_pair, columns = tables.per_pair_rows(pairs, [tuple(r) for r in p.per_pair], dict(p.first_settings), p.k)
    tablefiles.write_table(
        per_pair,
        columns,
        stem(out.per_pair_csv),
        "Per pair: the AGE of each basis and method, and the pair's Figure 1",
        f"One row per pair of each dataset, in the order of its pairs: age_<basis>_<method> at k={p.k} "
        "and each basis's "
        "first setting (Figure 1's parameters; pairs.csv has every setting and k), empty without ground truth; "
        "figure1: the pair's Figure 1 file (empty for a pair past figures.pairs), a link from results/tables/.",
        links={"figure1": lambda path: os.path.relpath(path, folder)},
    )
    tablefiles.write_notes(list(snakemake.params.notes), stem(out.notes_md))
