"""Figure 1: the maps of one pair shown by colour transfer, one column per basis of the run, with
their error maps; drawn once per pair of ``figures.pairs`` (the figure's ``fig["pair"]``)."""

from ..io.artifacts import read_p2p, read_shape
from ..io.store import read_artifact
from ..registry import Figure, register
from .common import caption, map_files, shape_file


def inputs(plan, dataset, pair):
    a, t = pair
    out = {"source": shape_file(plan, dataset, a), "target": shape_file(plan, dataset, t)}
    out.update(map_files(plan, dataset, [(a, t)], single=True))
    return out


def _errors(inp, f, n_target):
    """Each basis's error map on the target (None where missing) and the stored AGEs, or (None, {})."""
    from .. import plots

    if not any(f"err_{b['name']}" in inp for b in f["bases"]):
        return None, {}
    errors, ages = {}, {}
    for b in f["bases"]:
        path = inp.get(f"err_{b['name']}")
        if path is None:
            errors[b["label"]] = None
            continue
        d, params = read_artifact(path, required=("error", "corr_N"))
        errors[b["label"]] = plots.on_vertices(d["error"], d["corr_N"], n_target)
        if "age" in params:  # the stored AGE, as the tables and the 3D view print it
            ages[b["label"]] = params["age"]
    return errors, ages


def draw(inp, out, f):
    from .. import plots

    M, N = read_shape(inp["source"]), read_shape(inp["target"])
    (a, t), method = f.get("pair") or f["pairs"][0], f["method"]
    if method is None:
        panel = {"V": M.V, "F": M.F, "rgb": plots.coordinate_colors(M.V), "title": a, "up": f["up"],
                 "depth": f.get("depth")}  # fmt: skip
        plots.mesh_figure(
            [panel, {"text": "no matching method ran\n(see the notes)"}], out, title=f"{a} -> {t}", dpi=f.get("dpi")
        )
        return
    p2p = {b["label"]: read_p2p(inp[f"map_{b['name']}"], M, N) for b in f["bases"]}
    errors, ages = _errors(inp, f, N.n)
    title = (
        f"{f['dataset']}: source {a}, target {t}, {method}, k={f['k']} "
        "(target vertices take the colour of their matched source vertex)"
    )
    plots.plot_transfer(
        (M.V, M.F), (N.V, N.F), p2p, errors, out, title, up=f["up"], dpi=f.get("dpi"), depth=f.get("depth"), ages=ages
    )


register(Figure("fig1_transfer", "Figure 1: colour transfer", inputs, draw, caption("fig1_transfer"), per_pair=True))
