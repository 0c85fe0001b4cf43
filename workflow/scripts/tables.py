"""Stage 8 adapter: read the metrics artifacts' parameters, build and write the tables.

The files are written into a temporary folder and renamed into results/tables/ when all are
complete, so a killed job leaves no half-written table.
"""

import os

from pcgau import tables
from pcgau.artifacts import one_line_errors
from pcgau.store import atomic_dir, read_artifact

out = snakemake.output
folder = os.path.dirname(out.pairs_csv)  # every output of the rule is in results/tables/

with one_line_errors("tables"), atomic_dir(folder, "tables") as tmp:
    records = [read_artifact(f)[1] for f in snakemake.input]
    pairs = tables.pair_rows([r for r in records if r.get("stage") in ("pair_metrics", "fmap")])
    shapes = tables.shape_rows([r for r in records if r.get("stage") == "shape_metrics"])
    stem = lambda path: os.path.join(tmp, os.path.basename(path).rsplit(".", 1)[0])
    tables.write_table(pairs, tables.PAIR_COLUMNS, stem(out.pairs_csv), "Pairs: average geodesic error per pair, basis, method and parameters",
                       "AGE is the mean geodesic error on the source (unit area) at the ground-truth points; empty without ground truth.")
    tables.write_table(shapes, tables.SHAPE_COLUMNS, stem(out.shapes_csv), "Shapes: locality and discrimination metrics per shape and basis",
                       "Means over vertices of EGDC, MGD and Dis; max |Phi^T A Phi - I|; mean relative approximation error of the test functions; mean Dirichlet energy of the atoms.")
    tables.write_table(tables.table1(shapes), tables.TABLE1_COLUMNS, stem(out.table1_csv), "Table 1: EGDC and MGD averaged over the shapes of each dataset",
                       "Higher EGDC and lower MGD (1 is ideal) mean better locality preservation.")
    ratio = f"{tables.FAIL_RATIO:g}"
    tables.write_table(tables.table2(pairs), tables.TABLE2_COLUMNS, stem(out.table2_csv), "Table 2: mean AGE of PC-GAU and LB and mean relative error",
                       "mre = mean over pairs of RE = (AGE_pcgau - AGE_lb) / AGE_lb; negative means PC-GAU is better. "
                       "median_re, min_re, max_re: the distribution of RE over the pairs (max_re: PC-GAU's worst pair); "
                       f"failed_pcgau, failed_lb: pairs where that basis's AGE exceeds {ratio} x the other's (failed.csv names them).")
    tables.write_table(tables.failed_rows(pairs), tables.FAILED_COLUMNS, stem(out.failed_csv), "Failed maps: pairs where one basis's AGE far exceeds the other's",
                       f"One row per failed map: AGE of the failed basis > {ratio} x the other basis's, same dataset, method, k and setting. "
                       "re = (AGE_pcgau - AGE_lb) / AGE_lb; ratio = the worse AGE over the better one; failed = the basis whose map failed.",
                       summary=tables.failed_summary(pairs))
    tables.write_notes(list(snakemake.params.notes), stem(out.notes_md))
