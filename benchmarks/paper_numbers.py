"""The paper's Tables 1 and 2 on the real meshes, computed with the library alone.

    python benchmarks/paper_numbers.py            # FAUST (all), TOSCA (GT), cat/lion
    python benchmarks/paper_numbers.py --quick    # FAUST only

Prints Markdown: GT / NO17 / ZoomOut mean AGE per basis and the mean relative error, EGDC
(s=80) and MGD (t=10) per basis, the function-approximation error of neutral test functions,
and the basis construction times. Parameters are the paper's (unit area, k=60, q=1000,
sigma=0.05, normalized Gaussians, 6 reference landmarks on FAUST). Real meshes come from
``PCGAU_DATA`` (default ``../shared/data``).
"""

import argparse
import itertools
import os
import sys
import time
from pathlib import Path

import numpy as np

from pcgau import geodesics, metrics, pipeline
from pcgau.correspondence import Correspondence

REPO = Path(__file__).resolve().parent.parent
FAUST = ["tr_reg_000", "tr_reg_007", "tr_reg_020", "tr_reg_023"]
LANDMARKS = [500, 1500, 2500, 3500, 4500, 5500]


def data_dir():
    path = Path(os.environ.get("PCGAU_DATA", REPO.parent / "shared" / "data"))
    return path if path.is_absolute() else (REPO / path).resolve()


def load(paths):
    shapes, bases, times = {}, {}, {"pcgau": [], "lb": []}
    for p in paths:
        S = pipeline.load_shape(p)
        shapes[S.name] = S
        t = time.perf_counter()
        bases[S.name, "pcgau"] = pipeline.basis(S, "pcgau")
        times["pcgau"].append(time.perf_counter() - t)
        t = time.perf_counter()
        bases[S.name, "lb"] = pipeline.basis(S, "lb")
        times["lb"].append(time.perf_counter() - t)
    return shapes, bases, times


def table2(shapes, bases, methods, landmarks=None):
    """Mean AGE per (method, basis) and mean RE over all ordered pairs (identity GT)."""
    ages = {}
    for a, b in itertools.permutations(shapes, 2):
        M, N = shapes[a], shapes[b]
        corr = Correspondence.identity(M.n, N.n)
        lm = corr.landmarks(landmarks) if landmarks is not None else ()
        for method in methods:
            for kind in ("pcgau", "lb"):
                _, p2p = pipeline.match(M, N, bases[a, kind], bases[b, kind], method, corr, lm)
                ages[a, b, method, kind] = pipeline.evaluate(M, p2p, corr)[1]
            print(f"  {a} -> {b} {method}: PC-GAU {ages[a, b, method, 'pcgau']:.5f}, LB {ages[a, b, method, 'lb']:.5f}",
                  file=sys.stderr, flush=True)
    rows = []
    for method in methods:
        pc = [v for (a, b, m, k), v in ages.items() if m == method and k == "pcgau"]
        lb = [v for (a, b, m, k), v in ages.items() if m == method and k == "lb"]
        re = [metrics.relative_error(x, y) for x, y in zip(pc, lb)]
        rows.append((method, len(pc), np.mean(pc), np.mean(lb), np.mean(re)))
    return rows


def table1(shapes, bases):
    vals = {"pcgau": [], "lb": []}
    approx = {"pcgau": [], "lb": []}
    for name, S in shapes.items():
        D = geodesics.geodesic_matrix(S.V, S.F)
        funcs = metrics.test_functions(S.V, S.F, D_rows=None)
        for kind in ("pcgau", "lb"):
            m = metrics.embedding_metrics(bases[name, kind], D)
            vals[kind].append((m["egdc"].mean(), m["mgd"].mean(), m["dis"].mean()))
            approx[kind].append(metrics.approximation_error(bases[name, kind], S.mass, funcs).mean())
        del D
    return {k: np.mean(v, axis=0) for k, v in vals.items()}, {k: float(np.mean(v)) for k, v in approx.items()}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="FAUST only")
    args = ap.parse_args(argv)
    root = data_dir()
    print("| dataset | method | pairs | AGE PC-GAU (1e-3) | AGE LB (1e-3) | mean RE (%) |\n|---|---|---|---|---|---|")
    out1 = []
    sets = [("FAUST", [root / "faust" / f"{n}.off" for n in FAUST], ("gt", "no17", "zoomout"), LANDMARKS)]
    if not args.quick:
        sets += [("TOSCA wolf", sorted((root / "tosca").glob("wolf*.off")), ("gt",), None),
                 ("TOSCA centaur", sorted((root / "tosca").glob("centaur*.off")), ("gt",), None)]
    for name, paths, methods, lm in sets:
        shapes, bases, times = load(paths)
        for method, count, pc, lb, re in table2(shapes, bases, methods, lm):
            print(f"| {name} | {method} | {count} | {1e3 * pc:.2f} | {1e3 * lb:.2f} | {100 * re:+.1f} |", flush=True)
        if name == "FAUST":
            out1.append((name, *table1(shapes, bases), times))
    for name, t1, approx, times in out1:
        print(f"\n| {name} | EGDC (s=80) | MGD (t=10) | mean Dis | approximation error of test functions |\n|---|---|---|---|---|")
        for kind in ("pcgau", "lb"):
            e, m, d = t1[kind]
            print(f"| {'PC-GAU' if kind == 'pcgau' else 'LB'} | {e:.3f} | {m:.3f} | {d:.1f} | {approx[kind]:.4f} |")
        print(f"\nbasis construction (median over the {name} meshes): PC-GAU {np.median(times['pcgau']):.2f} s, "
              f"LB (k=60) {np.median(times['lb']):.2f} s")


if __name__ == "__main__":
    sys.exit(main())
