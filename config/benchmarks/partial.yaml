# Partial shapes (issue 27.2, docs/partial.md): cuts and holes of FAUST_r and TOSCA_r (michael),
# matched to whole shapes (partial-to-full) and to each other (partial-to-partial), PC-GAU
# against LB with GT, NO17, ZoomOut and the partial method.
#
#   python -m pcgau.synthetic.partial $PCGAU_PARTIAL/faust_r ${PCGAU_DATA}/faust_r --count 10
#   python -m pcgau.synthetic.partial $PCGAU_PARTIAL/tosca_r ${PCGAU_DATA}/tosca_r --pattern 'michael*.off' --count 10
#   PCGAU_PARTIAL=/your/folder snakemake -c2 --configfile config/benchmarks/partial.yaml
#
# Each folder holds 10 whole shapes at unit area, a plane cut and three geodesic holes of each
# (20-60% of the area removed) at their whole's scale (scale: file keeps it, so the partial
# method reads the area ratio), and pairs_all.txt: 20 partial-to-full pairs (source whole, target
# a part of another shape) then 20 partial-to-partial pairs.
datasets:
  synthetic: {enabled: false}
  faust_r_partial: &partial
    meshes: "${PCGAU_PARTIAL}/faust_r/*.off"
    correspondence: vts
    scale: file
    pairs: {file: "${PCGAU_PARTIAL}/faust_r/pairs_all.txt"}
    landmarks: {fps: 6, seed: 1}
    methods: [gt, no17, zoomout, partial]
  tosca_r_partial:
    <<: *partial
    meshes: "${PCGAU_PARTIAL}/tosca_r/*.off"
    pairs: {file: "${PCGAU_PARTIAL}/tosca_r/pairs_all.txt"}
figures: {pairs: 2}
