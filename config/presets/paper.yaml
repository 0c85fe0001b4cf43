# The paper's pipeline (Table 2): NO17 with ICP only in the basis itself, ZoomOut upsampled in it.
# snakemake -c2 --configfile config/presets/paper.yaml   (the library: PRESETS["paper"];
# the command line: pcgau match --preset paper). tests/test_registry.py keeps it equal to
# pcgau.defaults.PRESETS["paper"].
no17: {fixed_iters: 0, start: own}
zoomout: {upsample: own}
