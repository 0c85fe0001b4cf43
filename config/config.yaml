# PC-GAU workflow configuration (validated against config/schema.yaml).
# A --configfile given on the command line is merged into this one key by key, so a file
# holding only `bases: {pcgau: {sigma: 0.07}}` changes sigma and nothing else.
# Every key is described in README.md ("Configuration").

datasets:
  # The default dataset, generated from a seed by pcgau.synthetic: shapes with a massive core
  # and thin extremities in several near-isometric poses, plus remeshed copies, all with an
  # exact correspondence through their .vts files.
  synthetic:
    enabled: true
    generate: {seed: 0, n_poses: 4, n_remeshed: 1}
    correspondence: vts
    landmarks: {fps: 6}                 # 6 corresponding points spread by farthest point sampling
    # two near-isometric pairs (same connectivity) and two with the remeshed shape (as target,
    # then as source); `pairs: all` (all 20 ordered pairs) takes about five times longer
    pairs: [[pose0, pose1], [pose2, pose3], [pose1, remesh0], [remesh0, pose3]]

  # Bring your own meshes (see README.md), e.g.:
  # mine:
  #   meshes: /data/faust/*.off          # a glob; any format pcgau.load_mesh reads
  #   correspondence: identity           # identity | vts | map | none
  #   landmarks: [500, 1500, 2500, 3500, 4500, 5500]
  #   pairs: all                         # all | [[source, target], ...] | {random: 20, seed: 0}

# The bases compared, each with its parameters (each may be a list: the grid is run); any
# basis of pcgau.registry may be added (a basis of your own too: PCGAU_PLUGINS, README.md),
# and `name: false` leaves one out.
bases:
  pcgau: {q: 1000, sigma: 0.03, normalize: true, geodesics: auto}    # auto: heat on a mesh, edges on a point cloud; or heat, edges, exact; the paper: 0.05, edges
  lb: {}
  # Built on PC-GAU (pcgau/variants.py), off by default: give their parameters (or {}) to run them.
  pcgau_multi: false                    # {q: 1000, sigmas: [0.02, 0.05, 0.1], normalize: true}
  hybrid: false                         # {k_lb: 30, q: 1000, sigma: 0.03, normalize: true}
  # PC-GAU with sigma chosen on each mesh by its own locality (least MGD, pcgau/auto.py)
  pcgau_auto: false                     # {q: 1000, sigma_min: 0.005, sigma_max: 0.16, steps: 11, normalize: true}
reference: lb                           # the basis that RE and MRE are computed against

k: 60                                   # basis size; may be a list
methods: [gt, no17, zoomout]

no17: {n_lb: 200, icp: 5, fixed_iters: 5, orient: 10.0, start: auto}  # LB eigenpairs for the
                                        # WKS/heat-kernel descriptors; ICP passes; then fixed-size
                                        # iterations (C from the point-wise map); orientation term
                                        # without landmarks; start: own (the paper), lb or auto
                                        # (solved in the basis and in LB; the map of lower
                                        # spectral leak is kept, as ZoomOut's; docs/benchmarks.md)
zoomout: {k0: 20, upsample: auto, init: auto, polish: k}  # ZoomOut's first map on k0 atoms: init:
                                        # k0, NO17 solved at k0 (the paper), no17, NO17's map at k, or
                                        # auto (both, the map of lower spectral leak kept; docs/benchmarks.md);
                                        # upsample: own (the paper), lb or auto (docs/remeshed.md); polish:
                                        # LB eigenfunctions beside the basis in the last fixed-size
                                        # iterations (k: as many as its atoms, PC-GAU's errors lower,
                                        # LB's as they are; 0: none, the paper; 110: both lower, LB
                                        # more; docs/benchmarks.md)
partial: {area_ratio: 0.0, indicator: 0} # the partial method (pcgau/matching/partial.py): slope of its
                                        # slanted diagonal, target / source area; 0: from the shapes (scale: file);
                                        # rounds of its overlap indicator on the source (docs/partial.md)
metrics: {s: 80, t: 10}                 # EGDC neighbourhood s, MGD neighbourhood t
evaluation:
  full_geodesics_max_n: 12000           # heat, exact: up to this vertex count a temporary n x n matrix per shape
  geodesics: edges                      # the AGE's and locality metrics' distances: edges (the paper's),
                                        # heat (heat method) or exact (exact polyhedral, as the literature)
figures:
  atoms: [1, 2, 3, 5, 10, 20]           # atoms drawn in Figure 2 (0 is the first)
  format: [png, pdf]                    # each figure as a PNG (in the report) and a PDF (or svg) beside it
  dpi: 200                              # resolution of the PNG files (and of the meshes in the PDF)
  pairs: 6                              # Figure 1 for the first 6 pairs of each dataset (one file each), or all
