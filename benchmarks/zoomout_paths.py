"""ZoomOut's two upsampling paths on the remeshed FAUST, and how to choose between them without
ground truth (docs/remeshed.md, "Landmark robustness" and "Choosing the path").

    python benchmarks/zoomout_paths.py                      # the reference landmarks, {fps: 6}, seeds 0-4
    python benchmarks/zoomout_paths.py --sets ref fps 2     # some of them

For every landmark set and ordered pair of the 4 remeshed FAUST shapes: NO17 at k0=20 in each
basis (WKS and the landmarks' heat kernels from 200 LB eigenpairs, 5 ICP passes), then ZoomOut
to k=60 in that basis: the *own* path of each basis. Each basis X then has two candidate maps,
its own path and the other basis's path followed by 10 fixed-size iterations in X (for PC-GAU
the second is ``upsample="lb"``). Printed per set, AGE x1e-3 over the 12 pairs:

- ``own``: each basis's own path (the paper's ZoomOut);
- ``lb path``: PC-GAU refined from LB's path, against LB's own path;
- ``auto[leak]``: per basis, the candidate with the lower ``methods.map_leak`` (M's first 30 LB
  eigenfunctions pulled back, outside N's first 120; outside the first 60 before 2026-12-24, the
  tables of docs/remeshed.md): ``upsample="auto"`` of the library;
- ``auto[landmarks]``: the candidate with the lower ``metrics.distance_distortion`` to the 6
  landmarks, the criterion tried first;
- ``oracle``: the better candidate by the ground truth (a bound, not a method);

and how often each criterion keeps the better candidate (all pairs, and pairs whose candidates
differ by more than 1.3x). Landmark sets: ``ref`` (rows 400, 1200, ..., 4400, Table 2's), ``fps``
(6 rows by Euclidean farthest point sampling on the source), an integer s (6 rows drawn by
``numpy.random.default_rng(s)``). Per-pair AGEs go to stderr.
"""

import argparse
import itertools
import sys
import warnings

import numpy as np

from pcgau import pipeline
from pcgau.evaluation import metrics
from pcgau.evaluation.tables import FAIL_RATIO
from pcgau.geometry.correspondence import landmark_pairs
from pcgau.geometry.shape import load_shape
from pcgau.matching import fmaps
from pcgau.matching.descriptors import no17_descriptors
from pcgau.matching.methods import map_leak

sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parent))
from paper_numbers import FAUST, LANDMARK_ROWS, correspondence, data_dir  # noqa: E402

KINDS = ("pcgau", "lb")
OTHER = {"pcgau": "lb", "lb": "pcgau"}


def spec_of(name, rows):
    if name == "ref":
        return {"indices": LANDMARK_ROWS}
    if name == "fps":
        return {"fps": 6}
    return {"indices": sorted(np.random.default_rng(int(name)).choice(rows, 6, replace=False).tolist())}


def pair_record(M, N, bases, corr, lm, k=60, k0=20, final_iters=10):
    """Per basis X: AGE and both criteria of its two candidates ("own", "other")."""
    descr = no17_descriptors(M.lb(200), N.lb(200), M.mass, *lm)
    path = {
        X: pipeline.match(
            M, N, *bases[X], "zoomout", corr, lm, k=k, k0=k0, descriptors=descr, **pipeline.PRESETS["paper"]
        )[1]
        for X in KINDS
    }
    rec = {}
    for X in KINDS:
        cands = {"own": path[X], "other": fmaps.refine_fixed(path[OTHER[X]], *bases[X], N.mass, final_iters)[1]}
        for c, p2p in cands.items():
            rec[X, c] = {
                "age": pipeline.evaluate(M, p2p, corr)[1],
                "leak": map_leak(p2p, M, N, k),  # the library's judge
                "landmarks": metrics.distance_distortion(p2p, *lm, M.V, M.F, N.V, N.F),
            }
    return rec


def pick(r, X, how):
    own, other = r[X, "own"], r[X, "other"]
    if how == "own":
        return own["age"]
    if how == "lb path":
        return other["age"] if X == "pcgau" else own["age"]
    if how == "oracle":
        return min(own["age"], other["age"])
    crit = how[5:-1]  # auto[leak] -> leak
    return own["age"] if own[crit] <= other[crit] else other["age"]


def summary_rows(label, recs):
    for how in ("own", "lb path", "auto[leak]", "auto[landmarks]", "oracle"):
        pc = np.array([pick(r, "pcgau", how) for r in recs.values()])
        lb = np.array([pick(r, "lb", how) for r in recs.values()])
        re = (pc - lb) / lb
        failed = [
            f"{'PC-GAU' if x > y else 'LB'} {a}->{b} ({max(x, y) / min(x, y):.2f}x)"
            for (a, b), x, y in zip(recs, pc, lb)
            if max(x, y) > FAIL_RATIO * min(x, y)
        ]
        print(
            f"| {label} | {how} | {1e3 * pc.mean():.2f} | {1e3 * lb.mean():.2f} | {100 * re.mean():+.1f} | "
            f"{100 * np.median(re):+.1f} | {100 * re.max():+.1f} | {', '.join(failed) or 'none'} |",
            flush=True,
        )


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument(
        "--sets",
        nargs="+",
        default=["ref", "fps", "0", "1", "2", "3", "4"],
        help="landmark sets: ref, fps or a seed (default: %(default)s)",
    )
    args = ap.parse_args(argv)
    root = data_dir() / "faust_remeshed"
    shapes, bases = {}, {}
    for name in FAUST:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # tr_reg_007 has a self-contact: accepted
            S = load_shape(root / f"{name}.off")
        S.path = root / f"{name}.off"
        shapes[name] = S
        bases[name] = {X: pipeline.basis(S, X) for X in KINDS}
    rows = len((root / f"{FAUST[0]}.vts").read_text().split())
    print(
        "| landmarks | ZoomOut | AGE PC-GAU | AGE LB | mean RE (%) | median RE (%) | worst RE (%) | failed maps |\n"
        "|---|---|---|---|---|---|---|---|"
    )
    hits = {c: [] for c in ("leak", "landmarks")}
    for name in args.sets:
        spec = spec_of(name, rows)
        recs = {}
        for a, b in itertools.permutations(FAUST, 2):
            M, N = shapes[a], shapes[b]
            corr = correspondence(M, N, "vts")
            lm = landmark_pairs(spec, corr, M)
            recs[a, b] = r = pair_record(M, N, {X: (bases[a][X], bases[b][X]) for X in KINDS}, corr, lm)
            for X in KINDS:
                own, other = r[X, "own"], r[X, "other"]
                gap = max(own["age"], other["age"]) / min(own["age"], other["age"])
                for c in hits:
                    hits[c].append(((own[c] <= other[c]) == (own["age"] <= other["age"]), gap))
            print(
                f"  {name} {a} -> {b}: "
                + ", ".join(
                    f"{X} {c} {1e3 * v['age']:.2f} (leak {v['leak']:.4f}, landmarks {v['landmarks']:.4f})"
                    for (X, c), v in r.items()
                ),
                file=sys.stderr,
                flush=True,
            )
        label = {"ref": "reference rows", "fps": "fps 6"}.get(name, f"seed {name}: {spec.get('indices')}")
        summary_rows(label, recs)
    print()
    for c, h in hits.items():
        big = [ok for ok, gap in h if gap > 1.3]
        print(
            f"criterion {c}: keeps the better candidate on {sum(ok for ok, _ in h)}/{len(h)} (pair, set, basis), "
            f"on {sum(big)}/{len(big)} where the candidates differ by more than 1.3x"
        )


if __name__ == "__main__":
    sys.exit(main())
