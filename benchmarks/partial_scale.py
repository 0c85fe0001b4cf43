"""Partial shapes at their whole's scale or each at unit area: the AGE of GT and the partial method.

    python benchmarks/partial_scale.py $PCGAU_PARTIAL/faust_r --pairs pairs_full.txt --count 4

For the first ``count`` pairs of a folder written by ``python -m pcgau.synthetic.partial``, loads
each pair with ``scale="file"`` and ``scale="unit_area"`` and prints one Markdown row per pair:
the AGE (unit area of the whole) of GT and the partial method with PC-GAU and LB, file / unit area.
NO17's landmarks: 6 corresponded points by farthest point sampling ({fps: 6}).
"""

import argparse
import os

from pcgau import pipeline
from pcgau.geometry.correspondence import Correspondence, landmark_pairs
from pcgau.geometry.shape import load_shape
from pcgau.matching.methods import descriptors_for

METHODS, BASES = ("gt", "partial"), ("pcgau", "lb")


def ages(folder, a, b, scale):
    """``{(method, basis): AGE}`` of one pair at one scale."""
    M, N = (load_shape(os.path.join(folder, f"{s}.off"), scale=scale, warn=False) for s in (a, b))
    corr = Correspondence.from_vts(os.path.join(folder, f"{a}.vts"), os.path.join(folder, f"{b}.vts"), M.n, N.n)
    lm = landmark_pairs({"fps": 6}, corr, M, N)
    desc = descriptors_for(M, N, lm, 200)
    out = {}
    for basis in BASES:
        PM, PN = pipeline.basis(M, basis), pipeline.basis(N, basis)
        for m in METHODS:
            _, p2p = pipeline.match(M, N, PM, PN, m, corr=corr, landmarks=lm, descriptors=desc)
            out[(m, basis)] = pipeline.evaluate(M, p2p, corr)[1]
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("folder")
    p.add_argument("--pairs", default="pairs_full.txt")
    p.add_argument("--count", type=int, default=4)
    args = p.parse_args(argv)
    with open(os.path.join(args.folder, args.pairs)) as fh:
        pairs = [line.split() for line in fh if line.strip()][: args.count]
    cols = [f"{m} {b}" for m in METHODS for b in BASES]
    print("| pair | " + " | ".join(f"{c}, file / unit area" for c in cols) + " |\n|---|" + "---|" * len(cols))
    for a, b in pairs:
        f, u = ages(args.folder, a, b, "file"), ages(args.folder, a, b, "unit_area")
        cells = [f"{f[(m, bb)]:.3f} / {u[(m, bb)]:.3f}" for m in METHODS for bb in BASES]
        print(f"| {a} → {b} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
