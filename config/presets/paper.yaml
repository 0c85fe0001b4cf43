# The paper's pipeline (Table 2): NO17 with ICP only in the basis itself, ZoomOut from NO17 solved
# at k0 and upsampled in the basis itself.
# snakemake -c2 --configfile config/presets/paper.yaml   (the library: PRESETS["paper"];
# the command line: pcgau match --preset paper). tests/test_registry.py keeps it equal to
# pcgau.defaults.PRESETS["paper"].
no17: {fixed_iters: 0, start: own}
zoomout: {upsample: own, init: k0}
