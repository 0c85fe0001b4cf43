"""Figure 5 adapter: Dis averaged over the shapes and geodesic error averaged over the pairs,
on the reference shape (for shapes that share a template: identity or vts), one column per
basis of the run."""

import numpy as np

from pcgau import plots
from pcgau.artifacts import read_shape
from pcgau.correspondence import read_vts
from pcgau.store import atomic_paths, read_artifact
from pcgau.workflow.job import one_line_errors


def files(value):
    """A named input as a list of paths (Snakemake gives a str for a single file)."""
    return [value] if isinstance(value, str) else list(value)


with one_line_errors("fig_spatial", snakemake.log), atomic_paths(snakemake.output) as out:
    f, inp = snakemake.params.fig, snakemake.input
    ref = read_shape(inp.shape)
    bases = f["bases"]
    dis = {
        b["label"]: [read_artifact(p, required=("dis",))[0]["dis"] for p in files(inp[f"metrics_{b['name']}"])]
        for b in bases
    }
    errs = {
        b["label"]: [read_artifact(p, required=("error", "corr_N"))[0] for p in files(inp[f"err_{b['name']}"])]
        for b in bases
        if f"err_{b['name']}" in inp.keys()
    }
    kind = f["correspondence"]
    shared = kind in ("identity", "vts")
    if shared:  # rows[i][r]: the vertex of template point r on shape i
        first = next(iter(dis.values()))
        rows = [read_vts(p) for p in files(inp.templates)] if kind == "vts" else [np.arange(len(d)) for d in first]
        dis_maps = {b: plots.template_to_vertices(plots.template_mean(v, rows), rows[0], ref.V) for b, v in dis.items()}
        err_maps = {
            b: plots.template_to_vertices(np.mean([d["error"] for d in v], axis=0), rows[0], ref.V)
            for b, v in errs.items()
        }
        ns, npairs = len(f["shapes"]), len(f["pairs"])
        where = f"averaged over {ns} shape{'s' * (ns != 1)} and {npairs} pair{'s' * (npairs != 1)} ({f['method']})"
        meshes = (ref.V, ref.F, f["up"], f.get("depth"))
    else:  # no common template: the reference's Dis, and the first pair's error on its target
        dis_maps = {b: v[0] for b, v in dis.items()}
        meshes = {"Dis": (ref.V, ref.F, f["up"], f.get("depth"))}
        err_maps = {}
        if errs:
            tgt = read_shape(inp.target)
            err_maps = {b: plots.on_vertices(v[0]["error"], v[0]["corr_N"], tgt.n) for b, v in errs.items()}
            meshes["geodesic error"] = (tgt.V, tgt.F, f["up"], f.get("depth"))
        where = (
            f"on {f['reference']} and the first pair's target (no common template)"
            if errs
            else f"on {f['reference']} (no ground truth, no error)"
        )
    if not shared:
        meshes.setdefault("geodesic error", meshes["Dis"])
    err_maps = {
        b["label"]: err_maps.get(b["label"]) for b in bases
    }  # None: "not available" (no ground truth or no method)
    error_label = plots.METRIC_LABELS["error_mean" if shared else "error"]
    plots.plot_metric_maps(
        meshes,
        [
            ("Dis", dis_maps, "magma", plots.METRIC_LABELS["dis_mean" if shared else "dis"]),
            ("geodesic error", err_maps, "magma_r", error_label),
        ],
        out,
        f"Dis and geodesic error, {where}; darker is worse",
        dpi=f.get("dpi"),
    )
