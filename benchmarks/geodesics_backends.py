"""The geodesics backends (edges, heat, exact) on one real mesh: time and accuracy.

    python benchmarks/geodesics_backends.py                    # faust_r/tr_reg_080, 1000 sources
    python benchmarks/geodesics_backends.py --all              # also every vertex as a source
    python benchmarks/geodesics_backends.py --mesh tosca_r/dog0.off --workers 1

The mesh is scaled to unit area; the 1000 sources are PC-GAU's centres (Euclidean farthest point
sampling). Time: wall seconds of ``geodesics_from(V, F, sources, method=...)`` with ``--workers``
processes (the heat solver's factorization included). Accuracy against ``exact`` on the rows of
the 1000 sources: the mean of ``|d - d_exact| / d_exact`` over the pairs of distinct vertices,
its signed mean (edges overestimate), and the largest absolute error (unit-area lengths).
"""

import argparse
import time

import numpy as np
from procs import data_dir  # the real meshes (PCGAU_DATA), as every benchmark finds them

from pcgau.geometry.geodesics import METHODS, geodesics_from
from pcgau.geometry.load import load_mesh
from pcgau.geometry.sampling import fps_euclidean


def timed(V, F, sources, method, workers):
    t = time.perf_counter()
    D = geodesics_from(V, F, sources, workers=workers, method=method)
    return D, time.perf_counter() - t


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], epilog=__doc__.split("\n\n", 2)[2])
    p.add_argument("--mesh", default="faust_r/tr_reg_080.off", help="a mesh under PCGAU_DATA (default: %(default)s)")
    p.add_argument("--sources", type=int, default=1000, help="sources of the timed rows (default: 1000)")
    p.add_argument("--workers", type=int, default=2, help="processes (default: 2)")
    p.add_argument("--all", action="store_true", help="also time every vertex as a source")
    args = p.parse_args(argv)
    V, F = load_mesh(data_dir() / args.mesh, normalize=True)[:2]
    sources = fps_euclidean(V, args.sources)
    rows = {m: timed(V, F, sources, m, args.workers) for m in METHODS}
    print(f"{args.mesh}: {len(V)} vertices, {args.workers} workers\n")
    print(f"| backend | {args.sources} sources (s) | all sources (s) | mean rel. error | signed | max abs. error |")
    print("|---|---|---|---|---|---|")
    exact = rows["exact"][0]
    far = exact > 0
    for m in METHODS:
        D, seconds = rows[m]
        every = f"{timed(V, F, np.arange(len(V)), m, args.workers)[1]:.1f}" if args.all else "-"
        rel = (D[far] - exact[far]) / exact[far]
        err = np.abs(D - exact).max()
        print(f"| {m} | {seconds:.2f} | {every} | {np.abs(rel).mean():.4f} | {rel.mean():+.4f} | {err:.4f} |")


if __name__ == "__main__":
    main()
