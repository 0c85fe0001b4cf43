"""Figure 1 adapter: the maps of one pair (``fig["pair"]``, default the dataset's first) shown by
colour transfer, one column per basis of the run, with their error maps."""

from pcgau import plots
from pcgau.artifacts import read_shape
from pcgau.store import atomic_paths, read_artifact
from pcgau.workflow.job import one_line_errors

with one_line_errors("fig_transfer", snakemake.log), atomic_paths(snakemake.output) as out:
    f, inp = snakemake.params.fig, snakemake.input
    M, N = read_shape(inp.source), read_shape(inp.target)
    (a, t), method = f.get("pair") or f["pairs"][0], f["method"]
    if method is None:
        plots.mesh_figure(
            [
                {
                    "V": M.V,
                    "F": M.F,
                    "rgb": plots.coordinate_colors(M.V),
                    "title": a,
                    "up": f["up"],
                    "depth": f.get("depth"),
                },
                {"text": "no matching method ran\n(see the notes)"},
            ],
            out,
            title=f"{a} -> {t}",
            dpi=f.get("dpi"),
        )
    else:
        p2p = {b["label"]: read_artifact(inp[f"map_{b['name']}"], required=("p2p",))[0]["p2p"] for b in f["bases"]}
        errors, ages = None, {}
        if any(f"err_{b['name']}" in inp.keys() for b in f["bases"]):
            errors = {}
            for b in f["bases"]:
                path = inp.get(f"err_{b['name']}")
                if path is None:
                    errors[b["label"]] = None
                    continue
                d, params = read_artifact(path, required=("error", "corr_N"))
                errors[b["label"]] = plots.on_vertices(d["error"], d["corr_N"], N.n)
                if "age" in params:  # the stored AGE, as the tables and the 3D view print it
                    ages[b["label"]] = params["age"]
        title = (
            f"{f['dataset']}: source {a}, target {t}, {method}, k={f['k']} "
            "(target vertices take the colour of their matched source vertex)"
        )
        plots.plot_transfer(
            (M.V, M.F),
            (N.V, N.F),
            p2p,
            errors,
            out,
            title,
            up=f["up"],
            dpi=f.get("dpi"),
            depth=f.get("depth"),
            ages=ages,
        )
