"""The atoms at a cut, per case: what the ground truth cannot carry of a part's atoms
(:mod:`pcgau.evaluation.span`), for a part against its own whole (the cut alone), and for the
partial-to-full and partial-to-partial pairs of a partial run (docs/partial.md, "Atoms at a cut").

    python benchmarks/cut_span.py . "$PCGAU_PARTIAL"     # after the partial run of docs/partial.md

Reads the shapes and the bases of ``RUN/results/<set>_partial`` (the workflow's files: 60 atoms of
each basis) and the ``.vts`` and ``pairs_all.txt`` of ``PARTIAL/<set>``; prints one Markdown row
per set, case and basis: the mean relative residual of atoms 1-10, 11-r and all r, and the residual
per band of distance to the target's boundary.
"""

import argparse
import glob
import os
import warnings

import numpy as np

SETS = ("faust_r", "tosca_r")
CASES = ("part of the same shape", "partial-to-full", "partial-to-partial")


def case_pairs(pairs, case, have):
    """The (source, target) pairs of a case: a whole and each of its own parts that ``have`` (a
    function of a name), or the run's pairs of the case (a part as the source: partial-to-partial)."""
    if case == CASES[0]:
        wholes = sorted({a for a, _ in pairs if "-" not in a} | {b.split("-")[0] for _, b in pairs})
        return [(w, f"{w}-{kind}") for w in wholes for kind in ("cut", "holes") if have(f"{w}-{kind}")]
    return [(a, b) for a, b in pairs if ("-" in a) == (case == CASES[2])]


def set_rows(run, partial, ds, k):
    """The Markdown rows of one set: each case and basis."""
    from pcgau.evaluation.span import banded, pair_residuals
    from pcgau.geometry.correspondence import of_shapes
    from pcgau.geometry.geodesics import boundary_distance
    from pcgau.io.artifacts import read_basis, read_shape

    res_dir, src = os.path.join(run, "results", f"{ds}_partial"), os.path.join(partial, ds)
    with open(os.path.join(src, "pairs_all.txt")) as fh:
        pairs = [tuple(line.split()) for line in fh if line.strip()]
    shapes = {}

    def shape(name):
        if name not in shapes:
            S = read_shape(os.path.join(res_dir, "shapes", f"{name}.h5"))
            shapes[name] = S, boundary_distance(S.V, S.F)
        return shapes[name]

    def atoms(name, basis):
        return read_basis(sorted(glob.glob(os.path.join(res_dir, "bases", name, f"{basis}_*.h5")))[0], k)[0]

    have = lambda name: os.path.exists(os.path.join(res_dir, "shapes", f"{name}.h5"))  # noqa: E731
    for case in CASES:
        chosen = case_pairs(pairs, case, have)
        for basis, label in (("pcgau", "PC-GAU"), ("lb", "LB")):
            res, dist = [], []
            for a, b in chosen:
                (M, _), (N, d) = shape(a), shape(b)
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    corr = of_shapes("vts", [os.path.join(src, f"{s}.vts") for s in (a, b)], M, N)
                res.append(pair_residuals(M, N, atoms(a, basis), atoms(b, basis), corr.corr_M, corr.corr_N, k))
                dist.append(d)
            per = [x.per_atom for x in res]
            means = [np.mean([p[:10].mean() for p in per]), np.mean([p[10:].mean() for p in per])]
            means.append(np.mean([p.mean() for p in per]))
            cells = " | ".join(f"{v:.3f}" for v in [*means, *banded(dist, res)])
            yield f"| {ds} | {case} | {label} | {len(chosen)} | {cells} |"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="the folder the partial run was made in (holds results/)")
    ap.add_argument("partial", help="the folder python -m pcgau.synthetic.partial wrote into")
    ap.add_argument("--k", type=int, default=60)
    args = ap.parse_args()
    from pcgau.evaluation.span import BANDS

    bands = " | ".join(f"{a:g}-{b:g}" for a, b in zip(BANDS[:-1], BANDS[1:]))
    print(f"| set | case | basis | pairs | atoms 1-10 | atoms 11-r | all r | {bands} |")
    print("|---|---|---|---|---|---|---|" + "---|" * (len(BANDS) - 1))
    for ds in SETS:
        for row in set_rows(args.run, args.partial, ds, args.k):
            print(row, flush=True)


if __name__ == "__main__":
    main()
