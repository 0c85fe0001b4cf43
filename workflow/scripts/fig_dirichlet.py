"""Figure 4 adapter: Dirichlet energy per atom of every basis of the run on the reference shape."""

from pcgau import plots
from pcgau.store import atomic_paths, read_artifact
from pcgau.workflow.job import one_line_errors

with one_line_errors("fig_dirichlet", snakemake.log), atomic_paths(snakemake.output) as out:
    f, inp = snakemake.params.fig, snakemake.input
    energies = {
        b["label"]: read_artifact(inp[f"metrics_{b['name']}"], required=("dirichlet",))[0]["dirichlet"]
        for b in f["bases"]
    }
    plots.plot_dirichlet(
        energies,
        out,
        f"Dirichlet energy of the atoms ({f['dataset']}, {f['reference']}, k={f['k']})",
        colors={b["label"]: b.get("color") for b in f["bases"]},
        dpi=f.get("dpi"),
    )
