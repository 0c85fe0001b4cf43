"""EGDC and MGD maps of PC-GAU and LB on the reference shape."""

from pcgau import plots
from pcgau.artifacts import one_line_errors, read_shape
from pcgau.store import atomic_path, read_artifact

with one_line_errors("fig_locality"), atomic_path(snakemake.output[0]) as out:
    f = snakemake.params.fig
    shape = read_shape(snakemake.input.shape)
    m = {label: read_artifact(path, required=("egdc", "mgd"))[0] for label, path in (("PC-GAU", snakemake.input.pcgau), ("LB", snakemake.input.lb))}
    rows = [("EGDC", {b: d["egdc"] for b, d in m.items()}, "magma"),  # low (dark) is worse
            ("MGD", {b: d["mgd"] for b, d in m.items()}, "magma_r")]  # high (dark) is worse
    plots.plot_metric_maps((shape.V, shape.F, f["up"]), rows, out,
                           f"Locality preservation on {f['reference']} ({f['dataset']}); darker is worse")
