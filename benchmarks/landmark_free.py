"""Landmark-free NO17 and ZoomOut (WKS only) with the orientation-preserving term, on FAUST_r and
TOSCA_r, for PC-GAU and LB: the measurements behind the default of ``no17.orient``.

    python benchmarks/landmark_free.py                          # both sets, weights 0,0.3,1,3
    python benchmarks/landmark_free.py --only faust_r --weights 0,1 --cache /tmp/lf
    python benchmarks/landmark_free.py --table results.csv      # the tables of a finished run

Pairs: FAUST_r, every ordered pair of ``--faust`` shapes (default 4: two people, two poses each);
TOSCA_r, for every class the first ``--per-class`` pairs of the release's ``test_pairs.txt``
(within-class ground truth). Bases: ``pcgau.pipeline.basis`` kinds ``pcgau`` and ``lb`` at k=60,
their defaults; descriptors: NO17's WKS from 200 LB eigenpairs, no landmark
(``no17_descriptors``); maps: ``pcgau.pipeline.match`` with ``orient=w``. Errors: the mean
geodesic error on the unit-area source (``pcgau.pipeline.evaluate``, edge-graph geodesics) against
the ``.vts`` ground truth (``age``), against the left/right mirrored ``.sym.vts`` (``age_sym``),
and up to symmetry (per point the smaller of the two, ``age_min``). A map is *mirrored* when
``age_sym < age / 2``. Shapes (unit-area mesh, LB eigenpairs, PC-GAU atoms) are cached in
``--cache`` (default ``/tmp/pcgau_landmark_free``); every result row is appended to ``--out`` as
soon as it is computed, and a rerun skips the rows already there. Real meshes come from
``PCGAU_DATA`` (default ``../shared/data``).
"""

import argparse
import csv
import itertools
import os
import sys
import time
import warnings
from pathlib import Path

import numpy as np
from procs import data_dir  # the real meshes (PCGAU_DATA), as every benchmark finds them

from pcgau import pipeline
from pcgau.geometry import geodesics
from pcgau.geometry.correspondence import Correspondence
from pcgau.geometry.shape import load_shape
from pcgau.matching.descriptors import no17_descriptors

KINDS = ("pcgau", "lb")
METHODS = ("no17", "zoomout")
FIELDS = ("dataset", "source", "target", "basis", "method", "orient", "age", "age_sym", "age_min", "seconds")
N_LB = 200


def faust_pairs(root, count):
    names = ["tr_reg_080", "tr_reg_085", "tr_reg_091", "tr_reg_096", "tr_reg_082", "tr_reg_093"][:count]
    return [(root / "faust_r", a, b) for a, b in itertools.permutations(names, 2)]


def tosca_pairs(root, per_class):
    """The first ``per_class`` pairs of each class in TOSCA_r's test_pairs.txt."""
    rows = [line.split() for line in (root / "tosca_r" / "test_pairs.txt").read_text().splitlines() if line.strip()]
    out, seen = [], {}
    for a, b in rows:
        cls = a.rstrip("0123456789")
        if seen.get(cls, 0) < per_class:
            seen[cls] = seen.get(cls, 0) + 1
            out.append((root / "tosca_r", a, b))
    return out


def shape(folder, name, cache):
    """The unit-area shape with its 200 LB eigenpairs and its PC-GAU and LB atoms (cached)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        S = load_shape(folder / f"{name}.off")
    path = cache / f"{folder.name}_{name}.npz"
    if path.exists():
        z = np.load(path)
        S.set_lb(z["evals"], z["evecs"])
        return S, {k: z[k] for k in KINDS}
    S.set_lb(*S.lb(N_LB))
    bases = {k: pipeline.basis(S, k) for k in KINDS}
    evals, evecs = S.lb(N_LB)
    np.savez(path, evals=evals, evecs=evecs, **bases)
    return S, bases


def errors(M, N, p2p, folder, D):
    """AGE against the .vts, against the mirrored .sym.vts, and up to symmetry."""
    gt = Correspondence.from_vts(folder / f"{M.name}.vts", folder / f"{N.name}.vts", M.n, N.n)
    sym = Correspondence.from_vts(folder / f"{M.name}.sym.vts", folder / f"{N.name}.vts", M.n, N.n)
    e, age = pipeline.evaluate(M, p2p, gt, D)
    e_sym, age_sym = pipeline.evaluate(M, p2p, sym, D)
    return age, age_sym, float(np.mean(np.minimum(e, e_sym)))


def run(pairs, weights, cache, out):
    done = set()
    if out.exists():
        with out.open() as fh:
            done = {
                (r["dataset"], r["source"], r["target"], r["basis"], r["method"], float(r["orient"]))
                for r in csv.DictReader(fh)
            }
    else:
        out.write_text(",".join(FIELDS) + "\n")
    shapes, D = {}, {}
    for folder, a, b in pairs:
        todo = [(k, m, w) for k in KINDS for m in METHODS for w in weights if (folder.name, a, b, k, m, w) not in done]
        if not todo:
            continue
        for name in (a, b):
            if (folder, name) not in shapes:
                shapes[folder, name] = shape(folder, name, cache)
        (M, PM), (N, PN) = shapes[folder, a], shapes[folder, b]
        if (folder, a) not in D:
            D.clear()  # pairs come grouped by source: one n x n matrix at a time
            D[folder, a] = geodesics.geodesic_matrix(M.V, M.F)
        desc = no17_descriptors(M.lb(N_LB), N.lb(N_LB), M.mass, [], [])
        for kind, method, w in todo:
            t = time.perf_counter()
            _, p2p = pipeline.match(
                M, N, PM[kind], PN[kind], method, descriptors=desc, orient=w, **pipeline.PRESETS["paper"]
            )
            seconds = time.perf_counter() - t
            row = (folder.name, a, b, kind, method, w, *errors(M, N, p2p, folder, D[folder, a]), round(seconds, 2))
            with out.open("a") as fh:
                fh.write(",".join(str(v) for v in row) + "\n")
            print(
                f"{a} -> {b} {kind} {method} orient={w}: AGE {row[6]:.4f} sym {row[7]:.4f} ({seconds:.1f} s)",
                flush=True,
            )


def table(out):
    """Per dataset, method, weight and basis: mean AGE, mean AGE up to symmetry, mirrored maps,
    and the mean AGE at orient 0 on the same pairs (a weight may have fewer pairs done)."""
    with out.open() as fh:
        rows = list(csv.DictReader(fh))
    groups, plain = {}, {}
    for r in rows:
        groups.setdefault((r["dataset"], r["method"], float(r["orient"]), r["basis"]), []).append(r)
        if float(r["orient"]) == 0:
            plain[r["dataset"], r["method"], r["basis"], r["source"], r["target"]] = float(r["age"])
    print(
        "| dataset | method | orient | basis | pairs | AGE ×100 | up to sym. ×100 | mirrored | AGE at orient 0 ×100 |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for (ds, method, w, kind), g in sorted(groups.items()):
        age = np.mean([float(r["age"]) for r in g])
        amin = np.mean([float(r["age_min"]) for r in g])
        mirrored = sum(float(r["age_sym"]) < float(r["age"]) / 2 for r in g)
        base = [plain.get((ds, method, kind, r["source"], r["target"]), np.nan) for r in g]
        print(
            f"| {ds} | {method} | {w:g} | {kind} | {len(g)} | {100 * age:.2f} | {100 * amin:.2f} | {mirrored} "
            f"| {100 * np.mean(base):.2f} |"
        )


def main(argv=None):
    ap = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--only", choices=("faust_r", "tosca_r"), help="one set only")
    ap.add_argument("--weights", default="0,0.3,1,3", help="orientation weights, comma-separated (default 0,0.3,1,3)")
    ap.add_argument(
        "--faust", type=int, default=4, help="FAUST_r shapes, all their ordered pairs (default 4, at most 6)"
    )
    ap.add_argument("--per-class", type=int, default=2, help="TOSCA_r pairs per class (default 2)")
    ap.add_argument("--cache", default=os.path.join("/tmp", "pcgau_landmark_free"), help="folder of cached shapes")
    ap.add_argument(
        "--out", default=None, help="result CSV (default CACHE/results.csv); rows already there are skipped"
    )
    ap.add_argument("--table", metavar="CSV", help="print the tables of a result CSV and stop")
    args = ap.parse_args(argv)
    if args.table:
        table(Path(args.table))
        return 0
    cache = Path(args.cache)
    cache.mkdir(parents=True, exist_ok=True)
    out = Path(args.out) if args.out else cache / "results.csv"
    root = data_dir()
    pairs = [] if args.only == "tosca_r" else faust_pairs(root, args.faust)
    pairs += [] if args.only == "faust_r" else tosca_pairs(root, args.per_class)
    weights = [float(w) for w in args.weights.split(",")]
    run(sorted(pairs, key=lambda p: (str(p[0]), p[1])), weights, cache, out)
    table(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
