"""Figure 2 adapter: the first atoms of PC-GAU and LB on the reference shape."""

from pcgau import plots
from pcgau.artifacts import one_line_errors, read_basis, read_shape
from pcgau.store import atomic_path

with one_line_errors("fig_atoms"), atomic_path(snakemake.output[0]) as out:
    f = snakemake.params.fig
    shape = read_shape(snakemake.input.shape)
    bases = {"PC-GAU": read_basis(snakemake.input.pcgau)[0], "LB": read_basis(snakemake.input.lb)[0]}
    plots.plot_atoms(shape.V, shape.F, bases, f["atoms"], out, up=f["up"])
