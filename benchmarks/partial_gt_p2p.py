"""The point-wise map of a partial-to-full ground-truth C in LB: time and peak memory of one process.

    python -m pcgau.synthetic.partial "$P/tosca_r" ../shared/data/tosca_r --pattern 'michael*.off' --count 10
    python benchmarks/partial_gt_p2p.py "$P/tosca_r" michael12 michael11-holes    # P: any folder

Loads the whole (source) and the part (target) at their files' scale, as ``scale: file`` does,
solves 60 LB eigenpairs of each, fits C on the source side from the ``.vts`` rows (the GT
method's fit for partial ground truth, :func:`pcgau.matching.fmaps.fmap_from_pairs_on_source`)
and converts it to a point-wise map. The fit sends the rows of the whole's missing region far out
(squared norms of about 1e19 on this pair), which is what :func:`pcgau.matching.p2p.nearest_neighbors`
must not let decide every query's rounding bound. Prints the conversion's seconds, the process's
peak memory and the AGE (benchmarks/results.md, "A partial ground truth's point-wise map").
"""

import argparse
import os
import resource
import time


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("folder", help="a folder written by python -m pcgau.synthetic.partial")
    ap.add_argument("source", help="the whole (its NAME.off and NAME.vts in the folder)")
    ap.add_argument("target", help="the part")
    args = ap.parse_args()

    from pcgau.geometry.correspondence import Correspondence
    from pcgau.geometry.shape import load_shape
    from pcgau.matching.fmaps import fmap_from_pairs_on_source
    from pcgau.matching.p2p import p2p_from_fmap
    from pcgau.pipeline import evaluate

    path = lambda name, ext: os.path.join(args.folder, f"{name}.{ext}")  # noqa: E731
    M, N = (load_shape(path(s, "off"), scale="file", warn=False) for s in (args.source, args.target))
    corr = Correspondence.from_vts(path(args.source, "vts"), path(args.target, "vts"), M.n_file, N.n_file).on(M, N)
    PM, PN = M.lb(60)[1], N.lb(60)[1]
    C = fmap_from_pairs_on_source(corr.corr_M, corr.corr_N, PM, PN)
    t = time.perf_counter()
    p2p = p2p_from_fmap(C, PM, PN)
    seconds = time.perf_counter() - t
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    age = evaluate(M, p2p, corr)[1]
    print(f"{args.source} -> {args.target}: point-wise map {seconds:.2f} s, peak {peak:.0f} MB, AGE {age:.5f}")


if __name__ == "__main__":
    main()
