# The paper's pipeline (Table 2): PC-GAU's Gaussians of amplitude 0.05 along the edges, NO17 with
# ICP only in the basis itself, ZoomOut from NO17 solved at k0 and upsampled in the basis itself,
# without the polish.
# snakemake -c2 --configfile config/presets/paper.yaml   (the library: BASIS_PRESETS["paper"] and
# PRESETS["paper"]; the command line: pcgau match --preset paper). tests/test_registry.py keeps it
# equal to pcgau.defaults' presets.
bases: {pcgau: {sigma: 0.05, geodesics: edges}}
no17: {fixed_iters: 0, start: own}
zoomout: {upsample: own, init: k0, polish: 0}
