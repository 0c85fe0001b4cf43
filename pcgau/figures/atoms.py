"""Figure 2: the first atoms of every basis of the run on the reference shape, one row per basis."""

from ..io.artifacts import read_basis, read_shape
from ..registry import Figure, register
from .common import caption, per_basis, shape_file


def inputs(plan, dataset):
    ref = plan.reference_shape(dataset)
    out = {"shape": shape_file(plan, dataset, ref)}
    out.update(per_basis(plan, "basis", lambda st: plan.basis_file(dataset, ref, st.slug)))
    return out


def draw(inp, out, f):
    from .. import plots

    shape = read_shape(inp["shape"])
    bases = {b["label"]: read_basis(inp[f"basis_{b['name']}"])[0] for b in f["bases"]}
    plots.plot_atoms(shape.V, shape.F, bases, f["atoms"], out, up=f["up"], dpi=f.get("dpi"), depth=f.get("depth"))


register(Figure("fig2_atoms", "Figure 2: the first atoms of each basis", inputs, draw, caption("fig2_atoms")))
