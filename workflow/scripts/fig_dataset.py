"""Stage 9 adapter: the per-dataset figures, each drawn by its own adapter (fig_transfer.py once
per pair of Figure 1, fig_atoms.py, fig_dirichlet.py, fig_spatial.py, fig_locality.py) in this
one process, so that a dataset's figures cost one Python and matplotlib start. Each adapter
gets the inputs named ``<item>__<input>``, without the prefix, its figure's files (the PNG,
then its other formats) and the figure parameters with the view decided once for the dataset
(``up``, ``auto``: :func:`pcgau.plots.upright_axis`, and ``depth``, the axis the camera looks
along: :func:`pcgau.plots.view_depth`, of the shapes drawn, so that every figure of the dataset
shows them alike) and, for Figure 1, its ``pair``; they write to the job's log one after
the other. A failing adapter prints its own one-line message and the others still run, so that
every figure's problem is reported (as separate jobs would); the job then fails."""

import os
import runpy
import sys
import types

from snakemake.iocontainers import Namedlist

from pcgau.workflow.job import one_line_errors

ADAPTERS = {
    "fig1_transfer": "fig_transfer.py",
    "fig2_atoms": "fig_atoms.py",
    "fig4_dirichlet": "fig_dirichlet.py",
    "fig5_spatial": "fig_spatial.py",
    "locality": "fig_locality.py",
}
VIEW_SHAPES = 12  # at most this many of the shapes drawn decide the view (their scores summed)
here = os.path.dirname(os.path.abspath(__file__))
fig = dict(snakemake.params.fig)
with one_line_errors("fig_dataset", snakemake.log):  # one view for every figure of the dataset
    from pcgau import plots
    from pcgau.artifacts import read_shape

    shapes = [v for k, v in snakemake.input.items() if k.rsplit("__", 1)[-1] in ("shape", "source", "target")]
    shapes = [read_shape(p) for p in list(dict.fromkeys(shapes))[:VIEW_SHAPES]]
    fig["up"], fig["depth"] = plots.resolve_view(fig["up"], [(s.V, s.F) for s in shapes])
failed = []
for key, figure, pair in fig["items"]:
    inputs = {k.split("__", 1)[1]: value for k, value in snakemake.input.items() if k.startswith(f"{key}__")}
    files = [snakemake.output[key]] + [snakemake.output[f"{key}_{fmt}"] for fmt in fig["formats"][1:]]
    job = types.SimpleNamespace(
        input=Namedlist(fromdict=inputs),
        output=Namedlist(files),
        params=types.SimpleNamespace(fig=dict(fig, pair=pair)),
        wildcards=snakemake.wildcards,
        threads=snakemake.threads,
        log=snakemake.log,
        rule=f"fig_dataset ({key})",
    )
    try:
        runpy.run_path(os.path.join(here, ADAPTERS[figure]), init_globals={"snakemake": job}, run_name="__main__")
    except SystemExit as exc:  # the adapter's one_line_errors has printed the message
        if exc.code not in (0, None):
            failed.append(key)
if failed:
    sys.exit(1)
