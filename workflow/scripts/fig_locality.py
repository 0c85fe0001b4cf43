"""EGDC and MGD maps of every basis of the run on the reference shape, one column per basis."""

from pcgau import plots
from pcgau.artifacts import read_shape
from pcgau.store import atomic_path, read_artifact
from pcgau.workflow.job import one_line_errors

with one_line_errors("fig_locality", snakemake.log), atomic_path(snakemake.output[0]) as out:
    f, inp = snakemake.params.fig, snakemake.input
    shape = read_shape(inp.shape)
    m = {b["label"]: read_artifact(inp[f"metrics_{b['name']}"], required=("egdc", "mgd"))[0] for b in f["bases"]}
    rows = [("EGDC", {b: d["egdc"] for b, d in m.items()}, "magma"),  # low (dark) is worse
            ("MGD", {b: d["mgd"] for b, d in m.items()}, "magma_r")]  # high (dark) is worse
    plots.plot_metric_maps((shape.V, shape.F, f["up"]), rows, out,
                           f"Locality preservation on {f['reference']} ({f['dataset']}); darker is worse")
