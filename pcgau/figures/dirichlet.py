"""Figure 4: the Dirichlet energy per atom of every basis of the run on the reference shape."""

from ..io.store import read_artifact
from ..registry import Figure, register
from .common import caption, reference_metrics


def inputs(plan, dataset):
    return reference_metrics(plan, dataset)


def draw(inp, out, f):
    from .. import plots

    energies = {
        b["label"]: read_artifact(inp[f"metrics_{b['name']}"], required=("dirichlet",))[0]["dirichlet"]
        for b in f["bases"]
    }
    title = f"Dirichlet energy of the atoms ({f['dataset']}, {f['reference']}, k={f['k']})"
    colors = {b["label"]: b.get("color") for b in f["bases"]}
    plots.plot_dirichlet(energies, out, title, colors=colors, dpi=f.get("dpi"))


register(Figure("fig4_dirichlet", "Figure 4: Dirichlet energy of the atoms", inputs, draw, caption("fig4_dirichlet")))
