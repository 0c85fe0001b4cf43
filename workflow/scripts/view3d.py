"""Stage 9 adapter: the interactive 3D view of a dataset (pcgau.plots.view3d): every pair's
maps shown by colour transfer, with their error maps, one column per basis of the run (Figure
1's maps, for every pair)."""

from pcgau import plots
from pcgau.io.artifacts import read_p2p, read_shape
from pcgau.io.atomic import atomic_path
from pcgau.io.store import read_artifact
from pcgau.plots.view3d import view3d_html
from pcgau.workflow.job import one_line_errors


def files(value):
    """A named input as a list of paths (Snakemake gives a str for a single file)."""
    return [value] if isinstance(value, str) else list(value)


with one_line_errors("view3d", snakemake.log), atomic_path(snakemake.output[0]) as out:
    f, inp = snakemake.params.view, snakemake.input
    loaded = {name: read_shape(path) for name, path in zip(f["shapes"], files(inp.shapes))}
    shapes = {name: (S.V, S.F) for name, S in loaded.items()}
    bases = f["bases"] if f["method"] else []
    maps = {b["label"]: files(inp[f"map_{b['name']}"]) for b in bases}
    errs = {b["label"]: files(inp[f"err_{b['name']}"]) for b in bases if f"err_{b['name']}" in inp.keys()}
    pairs = []
    for i, (a, t) in enumerate(f["pairs"]):
        pair = {
            "source": a,
            "target": t,
            "maps": {b: read_p2p(p[i], loaded[a], loaded[t]) for b, p in maps.items()},  # the shapes' ids
        }
        if errs:
            pair["errors"], pair["age"] = {}, {}
            for b, p in errs.items():
                d, params = read_artifact(p[i], required=("error", "corr_N"))
                pair["errors"][b] = plots.on_vertices(d["error"], d["corr_N"], len(shapes[t][0]))
                pair["age"][b] = params.get("age")  # the mean over the ground-truth points
        pairs.append(pair)
    if f["method"]:
        note = (
            f"{f['method']}, k={f['k']}: each target vertex takes the colour of the source vertex its map sends it to"
            + ("; below, the geodesic error of each map at the target's ground-truth points" if errs else "")
            + ". Drag to turn (all panels turn together), scroll to zoom."
        )
    else:
        note = "No matching method ran (see the notes): the shapes alone."
    with open(out, "w", encoding="utf-8") as fh:
        fh.write(
            view3d_html(
                shapes,
                pairs,
                title=f"{f['dataset']}: every pair's maps in 3D",
                up=f["up"],
                note=note,
                colors={b["label"]: b["color"] for b in bases},
            )
        )
