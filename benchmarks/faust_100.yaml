# A workflow run of 108 pairs on the FAUST meshes: the 12 ordered pairs of the 4 meshes of
# ../shared/data/faust at 9 basis sizes, each matched with PC-GAU and LB by the ground truth
# and by ZoomOut (from NO17 at k0 = 20). From the repository root:
#
#   python benchmarks/run.py --only orchestration --configfile benchmarks/faust_100.yaml
#
# (or snakemake -c2 --configfile benchmarks/faust_100.yaml, which writes results/ here).
datasets:
  synthetic: {enabled: false}
  faust:
    meshes: ../shared/data/faust/*.off
    correspondence: identity
    landmarks: [500, 1500, 2500, 3500, 4500, 5500]
    up: y
    pairs: all
k: [20, 30, 40, 50, 60, 70, 80, 90, 100]
methods: [gt, zoomout]
