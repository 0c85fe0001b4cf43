# Point clouds (docs/pointclouds.md): clouds of four FAUST_r scans and the three TOSCA_r wolves,
# made from the meshes by pcgau.synthetic.clouds (every vertex kept, no noise; .vts carried over)
# into a folder of your choice, named by PCGAU_CLOUDS:
#
#   python -m pcgau.synthetic.clouds ${PCGAU_DATA}/faust_r $PCGAU_CLOUDS/faust_r --keep 1 --format ply
#   python -m pcgau.synthetic.clouds ${PCGAU_DATA}/tosca_r $PCGAU_CLOUDS/tosca_r --keep 1 --format off
#   snakemake -c2 --configfile config/benchmarks/clouds.yaml && snakemake --configfile config/benchmarks/clouds.yaml --report reports/clouds.html
#
# A cloud's mass and Laplacian are robust-laplacian's, its geodesics (PC-GAU's Gaussians, the AGE)
# shortest paths in its 10-nearest-neighbour graph (pcgau.geometry.cloud).
datasets:
  synthetic: {enabled: false}
  faust_r_clouds:
    meshes: "${PCGAU_CLOUDS}/faust_r/tr_reg_08[0-3].ply"
    correspondence: vts
    symmetry: sym.vts
    landmarks: {fps: 6, seed: 1}
    pairs: [[tr_reg_080, tr_reg_081], [tr_reg_082, tr_reg_083], [tr_reg_081, tr_reg_082]]
  tosca_r_clouds:
    meshes: "${PCGAU_CLOUDS}/tosca_r/wolf*.off"
    correspondence: vts
    symmetry: sym.vts
    landmarks: {fps: 6, seed: 1}
    pairs: [[wolf0, wolf1], [wolf1, wolf2]]
