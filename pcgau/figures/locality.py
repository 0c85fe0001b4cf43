"""EGDC and MGD maps of every basis of the run on the reference shape, one column per basis."""

from ..io.artifacts import read_shape
from ..io.store import read_artifact
from ..registry import Figure, register
from .common import caption, reference_metrics


def inputs(plan, dataset):
    return reference_metrics(plan, dataset)


def draw(inp, out, f):
    from .. import plots

    shape = read_shape(inp["shape"])
    m = {b["label"]: read_artifact(inp[f"metrics_{b['name']}"], required=("egdc", "mgd"))[0] for b in f["bases"]}
    rows = [
        ("EGDC", {b: d["egdc"] for b, d in m.items()}, "magma", plots.METRIC_LABELS["egdc"]),  # low (dark) is worse
        ("MGD", {b: d["mgd"] for b, d in m.items()}, "magma_r", plots.METRIC_LABELS["mgd"]),  # high (dark) is worse
    ]
    title = f"Locality preservation on {f['reference']} ({f['dataset']}); darker is worse"
    plots.plot_metric_maps((shape.V, shape.F, f["up"], f.get("depth")), rows, out, title, dpi=f.get("dpi"))


register(Figure("locality", "Locality: EGDC and MGD maps", inputs, draw, caption("locality")))
