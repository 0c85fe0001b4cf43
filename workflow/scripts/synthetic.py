"""Stage 0 adapter: generate a synthetic dataset (pcgau.synthetic.write_dataset), or with
``partial`` its poses and their cuts and holes (pcgau.synthetic.partial.write_partial_dataset)."""

import os

from pcgau.errors import InputError
from pcgau.io.atomic import atomic_dir
from pcgau.workflow.job import one_line_errors

with one_line_errors("synthetic", snakemake.log):
    from pcgau import synthetic

    p = snakemake.params
    extra = {"resolution": p.resolution} if "resolution" in p.keys() else {}
    os.makedirs(p.outdir, exist_ok=True)
    with atomic_dir(p.outdir, "synthetic") as tmp:  # no half-written mesh under its final name
        if "partial" in p.keys():  # the poses and their parts, each part at its whole's scale
            from pcgau.synthetic.partial import write_partial_dataset

            whole = synthetic.make_dataset(p.seed, p.n_poses, 0, **extra)
            names = write_partial_dataset(tmp, whole, seed=p.seed)
        else:
            names = synthetic.write_dataset(tmp, seed=p.seed, n_poses=p.n_poses, n_remeshed=p.n_remeshed, **extra)
    missing = [f for f in list(snakemake.output.meshes) + list(snakemake.output.vts) if not os.path.isfile(f)]
    if missing:
        raise InputError("synthetic", f"write_dataset made {sorted(names)}, but {missing[0]} is missing")
