"""EGDC and MGD maps of every basis of the run on the reference shape, one column per basis."""

from pcgau import plots
from pcgau.artifacts import read_shape
from pcgau.store import atomic_paths, read_artifact
from pcgau.workflow.job import one_line_errors

with one_line_errors("fig_locality", snakemake.log), atomic_paths(snakemake.output) as out:
    f, inp = snakemake.params.fig, snakemake.input
    shape = read_shape(inp.shape)
    m = {b["label"]: read_artifact(inp[f"metrics_{b['name']}"], required=("egdc", "mgd"))[0] for b in f["bases"]}
    rows = [
        ("EGDC", {b: d["egdc"] for b, d in m.items()}, "magma", plots.METRIC_LABELS["egdc"]),  # low (dark) is worse
        ("MGD", {b: d["mgd"] for b, d in m.items()}, "magma_r", plots.METRIC_LABELS["mgd"]),
    ]  # high (dark) is worse
    plots.plot_metric_maps(
        (shape.V, shape.F, f["up"], f.get("depth")),
        rows,
        out,
        f"Locality preservation on {f['reference']} ({f['dataset']}); darker is worse",
        dpi=f.get("dpi"),
    )
