"""Figure 2 adapter: the first atoms of every basis of the run on the reference shape, one row
per basis in the figure parameters' order."""

from pcgau import plots
from pcgau.artifacts import read_basis, read_shape
from pcgau.store import atomic_paths
from pcgau.workflow.job import one_line_errors

with one_line_errors("fig_atoms", snakemake.log), atomic_paths(snakemake.output) as out:
    f, inp = snakemake.params.fig, snakemake.input
    shape = read_shape(inp.shape)
    bases = {b["label"]: read_basis(inp[f"basis_{b['name']}"])[0] for b in f["bases"]}
    plots.plot_atoms(shape.V, shape.F, bases, f["atoms"], out, up=f["up"], dpi=f.get("dpi"), depth=f.get("depth"))
