"""Stage 9 adapter: the per-dataset figures, each drawn by its own adapter (fig_transfer.py,
fig_atoms.py, fig_dirichlet.py, fig_spatial.py, fig_locality.py) in this one process, so that a
dataset's figures cost one Python and matplotlib start. Each adapter gets the inputs named
``<figure>__<input>``, without the prefix, and its figure's output; they write to the job's
log one after the other. A failing adapter prints its own one-line message and the others still
run, so that every figure's problem is reported (as five separate jobs would); the job then
fails."""

import os
import runpy
import sys
import types

from snakemake.iocontainers import Namedlist

ADAPTERS = {"fig1_transfer": "fig_transfer.py", "fig2_atoms": "fig_atoms.py", "fig4_dirichlet": "fig_dirichlet.py",
            "fig5_spatial": "fig_spatial.py", "locality": "fig_locality.py"}
here = os.path.dirname(os.path.abspath(__file__))
failed = []
for figure, script in ADAPTERS.items():
    inputs = {key.split("__", 1)[1]: value for key, value in snakemake.input.items() if key.startswith(f"{figure}__")}
    job = types.SimpleNamespace(input=Namedlist(fromdict=inputs), output=Namedlist([snakemake.output[figure]]),
                                params=snakemake.params, wildcards=snakemake.wildcards, threads=snakemake.threads,
                                log=snakemake.log, rule=f"fig_dataset ({figure})")
    try:
        runpy.run_path(os.path.join(here, script), init_globals={"snakemake": job}, run_name="__main__")
    except SystemExit as exc:  # the adapter's one_line_errors has printed the message
        if exc.code not in (0, None):
            failed.append(figure)
if failed:
    sys.exit(1)
