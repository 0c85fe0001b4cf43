"""Figure 5: Dis averaged over the shapes and the geodesic error averaged over the pairs, on the
reference shape (for shapes that share a template: identity or vts), one column per basis."""

import numpy as np

from ..geometry.correspondence import read_vts
from ..io.artifacts import read_shape
from ..io.store import read_artifact
from ..registry import Figure, register
from .common import as_list, caption, map_files, reference_metrics, shape_file


def inputs(plan, dataset):
    ds = plan.datasets[dataset]
    out = reference_metrics(plan, dataset, ds.paired_shapes)
    out["templates"] = ds.template_files()
    if ds.dropped:  # some meshes lost stray pieces: their template points there are left out
        out["shapes"] = [shape_file(plan, dataset, s) for s in ds.paired_shapes]
    if ds.has_gt and plan.figure_method(dataset):
        out.update({k: v for k, v in map_files(plan, dataset, ds.pairs).items() if k.startswith("err_")})
        out["target"] = shape_file(plan, dataset, ds.pairs[0][1])
    return out


def _shared(inp, f, ref, dis, errs):
    """The maps of shapes that share a template: averaged per template point, on the reference."""
    from .. import plots

    first = next(iter(dis.values()))
    files = [read_vts(p) for p in as_list(inp["templates"])] if f["correspondence"] == "vts" else None
    if "shapes" in inp or (files is not None and any((r < 0).any() for r in files)):  # strays, partial shapes
        dis_maps, err_maps = _shared_with_strays(inp, f, ref, dis, errs, files)
    else:
        rows = files or [np.arange(len(d)) for d in first]  # rows[i][r]: the vertex of template point r on shape i
        dis_maps = {b: plots.template_to_vertices(plots.template_mean(v, rows), rows[0], ref.V) for b, v in dis.items()}
        err_maps = {
            b: plots.template_to_vertices(np.mean([d["error"] for d in v], axis=0), rows[0], ref.V)
            for b, v in errs.items()
        }
    ns, npairs = len(f["shapes"]), len(f["pairs"])
    where = f"averaged over {ns} shape{'s' * (ns != 1)} and {npairs} pair{'s' * (npairs != 1)} ({f['method']})"
    return dis_maps, err_maps, (ref.V, ref.F, f["up"], f.get("depth")), where


def _shared_with_strays(inp, f, ref, dis, errs, files):
    """:func:`_shared`'s maps when some shapes lost stray pieces or are partial (``.vts`` rows
    ``files``, -1 for a template point not on the shape; None for identity): each template point
    averaged over the shapes and pairs that have it."""
    from .. import plots

    own = [read_shape(p).from_file() for p in as_list(inp["shapes"])] if "shapes" in inp else None  # -1: dropped
    files = files if files is not None else [np.arange(len(o)) for o in own]
    # rows[i][r]: the vertex of template point r on shape i, or -1
    rows = files if own is None else [np.where(r >= 0, o[np.maximum(r, 0)], -1) for o, r in zip(own, files)]
    R, ok = len(rows[0]), rows[0] >= 0

    def at(values, r):
        out = np.asarray(values, np.float64)[np.maximum(r, 0)]
        out[r < 0] = np.nan
        return out

    def on_ref(values_R):
        return plots.template_to_vertices(values_R[ok], rows[0][ok], ref.V)

    def errors(d):
        out = np.full(R, np.nan)
        out[d["rows"] if "rows" in d else np.arange(len(d["error"]))] = d["error"]
        return out

    dis_maps = {b: on_ref(np.nanmean([at(x, r) for x, r in zip(v, rows)], axis=0)) for b, v in dis.items()}
    err_maps = {b: on_ref(np.nanmean([errors(d) for d in v], axis=0)) for b, v in errs.items()}
    return dis_maps, err_maps


def _apart(inp, f, ref, dis, errs):
    """No common template: the reference's Dis, and the first pair's error on its target."""
    from .. import plots

    dis_maps = {b: v[0] for b, v in dis.items()}
    meshes = {"Dis": (ref.V, ref.F, f["up"], f.get("depth"))}
    err_maps = {}
    if errs:
        tgt = read_shape(inp["target"])
        err_maps = {b: plots.on_vertices(v[0]["error"], v[0]["corr_N"], tgt.n) for b, v in errs.items()}
        meshes["geodesic error"] = (tgt.V, tgt.F, f["up"], f.get("depth"))
    where = (
        f"on {f['reference']} and the first pair's target (no common template)"
        if errs
        else f"on {f['reference']} (no ground truth, no error)"
    )
    meshes.setdefault("geodesic error", meshes["Dis"])
    return dis_maps, err_maps, meshes, where


def draw(inp, out, f):
    from .. import plots

    ref = read_shape(inp["shape"])
    bases = f["bases"]
    dis = {
        b["label"]: [read_artifact(p, required=("dis",))[0]["dis"] for p in as_list(inp[f"metrics_{b['name']}"])]
        for b in bases
    }
    errs = {
        b["label"]: [read_artifact(p, required=("error", "corr_N"))[0] for p in as_list(inp[f"err_{b['name']}"])]
        for b in bases
        if f"err_{b['name']}" in inp
    }
    shared = f["correspondence"] in ("identity", "vts")
    dis_maps, err_maps, meshes, where = (_shared if shared else _apart)(inp, f, ref, dis, errs)
    err_maps = {b["label"]: err_maps.get(b["label"]) for b in bases}  # None: "not available"
    rows = [
        ("Dis", dis_maps, "magma", plots.METRIC_LABELS["dis_mean" if shared else "dis"]),
        ("geodesic error", err_maps, "magma_r", plots.METRIC_LABELS["error_mean" if shared else "error"]),
    ]
    plots.plot_metric_maps(meshes, rows, out, f"Dis and geodesic error, {where}; darker is worse", dpi=f.get("dpi"))


register(
    Figure(
        "fig5_spatial", "Figure 5: spatial distribution of Dis and of the error", inputs, draw, caption("fig5_spatial")
    )
)
