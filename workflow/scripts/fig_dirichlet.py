"""Figure 4 adapter: Dirichlet energy per atom of PC-GAU and LB on the reference shape."""

from pcgau import plots
from pcgau.artifacts import one_line_errors
from pcgau.store import atomic_path, read_artifact

with one_line_errors("fig_dirichlet"), atomic_path(snakemake.output[0]) as out:
    f = snakemake.params.fig
    energies = {label: read_artifact(path, required=("dirichlet",))[0]["dirichlet"]
                for label, path in (("PC-GAU", snakemake.input.pcgau), ("LB", snakemake.input.lb))}
    plots.plot_dirichlet(energies, out, f"Dirichlet energy of the atoms ({f['dataset']}, {f['reference']}, k={f['k']})")
