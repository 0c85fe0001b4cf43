# The five registered bases side by side on both FAUST sets (README, "σ chosen per mesh"): the
# 12 ordered pairs of ../shared/data/faust (identity ground truth) and of
# ../shared/data/faust_remeshed (.vts ground truth), GT, NO17 and ZoomOut, k = 60. From the
# repository root (504 jobs; 1 h 57 min on 2 cores shared with other work on 2026-12-16):
#
#   snakemake -c2 --configfile benchmarks/five_bases.yaml
datasets:
  synthetic: {enabled: false}
  faust:
    meshes: ../shared/data/faust/*.off
    correspondence: identity
    landmarks: [500, 1500, 2500, 3500, 4500, 5500]
    pairs: all
  faust_remeshed:
    meshes: ../shared/data/faust_remeshed/*.off
    correspondence: vts
    landmarks: [400, 1200, 2000, 2800, 3600, 4400]
    pairs: all
bases: {pcgau: {}, lb: {}, pcgau_multi: {}, hybrid: {}, pcgau_auto: {}}
k: 60
methods: [gt, no17, zoomout]
