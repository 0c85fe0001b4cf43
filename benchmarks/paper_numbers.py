"""The paper's Tables 1 and 2 on the real meshes, computed with the library alone.

    python benchmarks/paper_numbers.py                  # every set below
    python benchmarks/paper_numbers.py --only remeshed  # one set (faust, remeshed, tosca)
    python benchmarks/paper_numbers.py --bases pcgau,pcgau_multi,hybrid,lb --methods gt,no17,zoomout

Sets: the FAUST registrations (one shared connectivity, identity ground truth), the remeshed FAUST
(every shape its own connectivity, `.vts` ground truth: the paper's FAUST setting) and TOSCA
wolf/centaur (GT only). Prints Markdown: per set and method the mean AGE per basis, the mean,
median and worst relative error RE = (AGE_pcgau - AGE_lb) / AGE_lb over the ordered pairs, and
the pairs where one basis's AGE exceeds 1.5 x the other's (failed maps); then EGDC (s=80), MGD
(t=10) and the function-approximation error per basis. ``zoomout_gt`` is ZoomOut started from the
ground-truth C at k0=20 (the refinement alone, without NO17); ``zoomout_lb`` and
``zoomout_gt_lb`` run ZoomOut's upsampling in LB, then 10 fixed-size iterations in the compared
basis (``pipeline.match(..., upsample="lb")``, see docs/remeshed.md); ``zoomout_auto`` runs both
paths and keeps the map with the lower spectral leak (``upsample="auto"``;
LB's second path is PC-GAU's, so both bases get the same two starts). ZoomOut with other landmark
sets, and the criteria for choosing a path: ``benchmarks/zoomout_paths.py``.

Parameters are the paper's (unit area, k=60, q=1000, sigma=0.05, normalized Gaussians, the
6 reference landmarks); the other registered bases (``--bases``) run with their defaults and are
compared with the last basis of the list, the reference (LB by default), like PC-GAU. Real
meshes come from ``PCGAU_DATA`` (default ``../shared/data``).
"""

import argparse
import itertools
import sys
import time
import warnings
from pathlib import Path

import numpy as np
from procs import data_dir  # the real meshes (PCGAU_DATA), as every benchmark finds them

from pcgau import pipeline, registry
from pcgau.evaluation import metrics
from pcgau.evaluation.tables import FAIL_RATIO
from pcgau.geometry import geodesics
from pcgau.geometry.correspondence import Correspondence, landmark_pairs
from pcgau.geometry.shape import load_shape

FAUST = ["tr_reg_000", "tr_reg_007", "tr_reg_020", "tr_reg_023"]
LANDMARKS = [500, 1500, 2500, 3500, 4500, 5500]  # vertex ids (FAUST registrations)
LANDMARK_ROWS = [400, 1200, 2000, 2800, 3600, 4400]  # .vts rows (remeshed FAUST)
KINDS = ["pcgau", "lb"]  # the bases compared, the reference last (--bases)


def load(paths):
    shapes, bases, times = {}, {}, {kind: [] for kind in KINDS}
    for p in paths:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # tr_reg_007 (remeshed) has a self-contact: accepted
            S = load_shape(p)
        S.path = Path(p)
        shapes[S.name] = S
        for kind in KINDS:
            t = time.perf_counter()
            paper = pipeline.BASIS_PRESETS["paper"] if kind == "pcgau" else {}  # the paper's PC-GAU
            bases[S.name, kind] = pipeline.basis(S, kind, **paper)
            times[kind].append(time.perf_counter() - t)
    return shapes, bases, times


def correspondence(M, N, kind):
    if kind == "identity":
        return Correspondence.identity(M.n, N.n)
    return Correspondence.from_vts(M.path.with_suffix(".vts"), N.path.with_suffix(".vts"), M.n, N.n)


def match(M, N, PM, PN, method, corr, lm, k=60, k0=20, other=None):
    """The map of ``method``: gt, no17, zoomout, zoomout_gt (from the ground truth at k0), and
    the last two with ``_lb`` (upsampling in LB, then 10 fixed-size iterations in the basis);
    ``zoomout_auto``: both paths, the basis's own and ``other``'s (LB's for PC-GAU, PC-GAU's for
    LB), kept by their spectral leak (``upsample="auto"``)."""
    # NO17: ICP only, in the basis; ZoomOut from NO17 solved at k0, not polished
    paper = {key: pipeline.PRESETS["paper"][key] for key in ("fixed_iters", "start", "init", "polish")}
    if method == "zoomout_auto":
        return pipeline.match(M, N, PM, PN, "zoomout", corr, lm, k=k, k0=k0, upsample="auto", alt=other, **paper)[1]
    upsample = "lb" if method.endswith("_lb") else "own"
    method = method.removesuffix("_lb")
    if method == "zoomout_gt":
        UM, UN = (M.lb(k)[1], N.lb(k)[1]) if upsample == "lb" else (PM, PN)
        C0, _ = pipeline.match(M, N, UM[:, :k0], UN[:, :k0], "gt", corr, k=k0)
        return pipeline.zoomout_map(M, N, C0, PM, PN, k, upsample)[1]
    if method == "gt":
        return pipeline.match(M, N, PM, PN, method, corr, lm, k=k)[1]
    return pipeline.match(M, N, PM, PN, method, corr, lm, k=k, k0=k0, upsample=upsample, **paper)[1]


def run_pairs(shapes, bases, methods, corr_kind, landmarks=None):
    """AGE per (source, target, method, basis) over all ordered pairs."""
    ages = {}
    for a, b in itertools.permutations(shapes, 2):
        M, N = shapes[a], shapes[b]
        corr = correspondence(M, N, corr_kind)
        lm = landmark_pairs(landmarks, corr, M) if landmarks else ()
        for method in methods:
            for kind in KINDS:  # auto's second path: LB's for every basis, PC-GAU's for LB
                other = registry.DEFAULTS["basis"] if kind == registry.LB else registry.LB
                p2p = match(
                    M,
                    N,
                    bases[a, kind],
                    bases[b, kind],
                    method,
                    corr,
                    lm,
                    other=(bases[a, other], bases[b, other]) if (a, other) in bases else None,
                )
                ages[a, b, method, kind] = pipeline.evaluate(M, p2p, corr)[1]
            print(
                f"  {a} -> {b} {method}: "
                + ", ".join(f"{label(kind)} {ages[a, b, method, kind]:.5f}" for kind in KINDS),
                file=sys.stderr,
                flush=True,
            )
    return ages


def label(kind):
    return registry.basis(kind).label


def summarize(ages, methods):
    """Rows (method, basis, pairs, mean AGE, mean AGE of the reference, mean RE, median RE,
    worst RE, failed), one per method and basis other than the reference (the last of KINDS)."""
    rows, ref = [], KINDS[-1]
    for method in methods:
        pairs = sorted({(a, b) for a, b, m, _ in ages if m == method})
        lb = np.array([ages[a, b, method, ref] for a, b in pairs])
        for kind in KINDS[:-1]:
            pc = np.array([ages[a, b, method, kind] for a, b in pairs])
            re = (pc - lb) / lb
            failed = [
                f"{label(kind) if x > y else label(ref)} {a}->{b} ({max(x, y) / min(x, y):.2f}x)"
                for (a, b), x, y in zip(pairs, pc, lb)
                if max(x, y) > FAIL_RATIO * min(x, y)
            ]
            rows.append((method, kind, len(pairs), pc.mean(), lb.mean(), re.mean(), np.median(re), re.max(), failed))
    return rows


def print_rows(name, rows):
    for method, kind, count, pc, lb, mre, med, worst, failed in rows:
        print(
            f"| {name} | {method} | {label(kind)} | {count} | {1e3 * pc:.2f} | {1e3 * lb:.2f} | {100 * mre:+.1f} | "
            f"{100 * med:+.1f} | {100 * worst:+.1f} | {', '.join(failed) or 'none'} |",
            flush=True,
        )


def table1(shapes, bases):
    vals = {kind: [] for kind in KINDS}
    approx = {kind: [] for kind in KINDS}
    for name, S in shapes.items():
        D = geodesics.geodesic_matrix(S.V, S.F)
        funcs = metrics.test_functions(S.V, S.F, D_rows=None)
        for kind in KINDS:
            m = metrics.embedding_metrics(bases[name, kind], D)
            vals[kind].append((m["egdc"].mean(), m["mgd"].mean(), m["dis"].mean()))
            approx[kind].append(metrics.approximation_error(bases[name, kind], S.mass, funcs).mean())
        del D
    return {k: np.mean(v, axis=0) for k, v in vals.items()}, {k: float(np.mean(v)) for k, v in approx.items()}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument(
        "--only",
        choices=("faust", "remeshed", "tosca"),
        action="append",
        help="run only this set (repeatable); default: all",
    )
    ap.add_argument("--quick", action="store_true", help="the FAUST registrations only (as --only faust)")
    ap.add_argument("--no-table1", action="store_true", help="skip EGDC/MGD and the approximation error")
    ap.add_argument(
        "--bases",
        default=",".join(KINDS),
        help="registered bases to compare, the reference last (default: %(default)s)",
    )
    ap.add_argument("--methods", default=None, help="comma-separated methods (default: all of the set)")
    args = ap.parse_args(argv)
    KINDS[:] = [registry.basis(b).name for b in args.bases.split(",")]
    only = set(args.only or (["faust"] if args.quick else ["faust", "remeshed", "tosca"]))
    root = data_dir()
    methods = ("gt", "no17", "zoomout", "zoomout_gt", "zoomout_lb", "zoomout_gt_lb", "zoomout_auto")
    if args.methods:
        methods = tuple(m for m in methods if m in args.methods.split(","))
    sets = []
    if "faust" in only:
        sets.append(
            ("FAUST", [root / "faust" / f"{n}.off" for n in FAUST], methods, "identity", {"indices": LANDMARKS})
        )
    if "remeshed" in only:
        sets.append(
            (
                "FAUST remeshed",
                [root / "faust_remeshed" / f"{n}.off" for n in FAUST],
                methods,
                "vts",
                {"indices": LANDMARK_ROWS},
            )
        )
    if "tosca" in only:
        sets += [
            ("TOSCA wolf", sorted((root / "tosca").glob("wolf*.off")), ("gt",), "identity", None),
            ("TOSCA centaur", sorted((root / "tosca").glob("centaur*.off")), ("gt",), "identity", None),
        ]
    ref = label(KINDS[-1])
    print(
        f"| dataset | method | basis | pairs | AGE (1e-3) | AGE {ref} (1e-3) | "
        "mean RE (%) | median RE (%) | worst RE (%) | failed maps |\n"
        "|---|---|---|---|---|---|---|---|---|---|"
    )
    out1 = []
    for name, paths, meth, corr_kind, lm in sets:
        shapes, bases, times = load(paths)
        print_rows(name, summarize(run_pairs(shapes, bases, meth, corr_kind, lm), meth))
        if name.startswith("FAUST") and not args.no_table1:
            out1.append((name, *table1(shapes, bases), times))
    for name, t1, approx, times in out1:
        print(
            f"\n| {name} | EGDC (s=80) | MGD (t=10) | mean Dis | approximation error of test functions |\n"
            "|---|---|---|---|---|"
        )
        for kind in KINDS:
            e, m, d = t1[kind]
            print(f"| {label(kind)} | {e:.3f} | {m:.3f} | {d:.1f} | {approx[kind]:.4f} |")
        print(
            f"\nbasis construction (median over the {name} meshes, k=60): "
            + ", ".join(f"{label(kind)} {np.median(times[kind]):.2f} s" for kind in KINDS)
        )


if __name__ == "__main__":
    sys.exit(main())
