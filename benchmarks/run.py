"""Side-by-side benchmarks of pcgau against pyFM and scipy, in one run.

    python benchmarks/run.py                 # everything, Markdown table on stdout
    python benchmarks/run.py --only zoomout  # one section
    python benchmarks/run.py --sizes 10000,50000 --reps 3 -o benchmarks/RESULTS.md

Every timing is the median of ``--reps`` repetitions (3 by default) measured in this one
process, so ratios compare like with like on a shared, noisy machine. Scaling rows run each
measurement in a fresh subprocess to read its peak resident memory. Real meshes come from
``PCGAU_DATA`` (default ``../shared/data``).
"""

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import procs

REPO = Path(__file__).resolve().parent.parent
SECTIONS = ("basis", "geodesics", "zoomout", "p2p", "scaling", "orchestration")


def median_time(fn, reps):
    """(median seconds, last result) of ``reps`` calls of ``fn``."""
    times, out = [], None
    for _ in range(reps):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


def row(task, ours, ref, ref_name, note=""):
    ratio = f"{ours / ref:.2f}" if ref else ""
    return (
        f"| {task} | {ours:.2f} | {ref:.2f} ({ref_name}) | {ratio} | {note} |"
        if ref
        else f"| {task} | {ours:.2f} | | | {note} |"
    )


def faust_shape(name="tr_reg_000"):
    from pcgau.geometry.shape import load_shape

    return load_shape(procs.data_dir() / "faust" / f"{name}.off")


def bench_basis(reps):
    from pyFM.mesh import TriMesh

    from pcgau import pipeline
    from pcgau.geometry.laplacian import lb_basis

    M = faust_shape()
    t_pc, _ = median_time(lambda: pipeline.basis(M, "pcgau", k=200, q=1000, sigma=0.05), reps)
    t_fm, _ = median_time(lambda: TriMesh(M.V, M.F).process(k=200, intrinsic=False, verbose=False), reps)
    t_lb, _ = median_time(lambda: lb_basis(M.V, M.F, 200, M.mass, M.stiffness), reps)
    return [
        row(f"PC-GAU basis, q=1000 k=200, FAUST n={M.n}", t_pc, t_fm, "pyFM LB k=200"),
        row(f"our LB basis k=200, FAUST n={M.n}", t_lb, t_fm, "pyFM LB k=200"),
    ]


def bench_geodesics(reps):
    from scipy.sparse.csgraph import dijkstra

    from pcgau.geometry import geodesics, sampling

    M = faust_shape()
    G = geodesics.edge_graph(M.V, M.F)
    src = sampling.fps_euclidean(M.V, 1000)
    t_q, _ = median_time(lambda: geodesics.geodesics_from(M.V, M.F, src, dtype=np.float32, graph=G), reps)
    t_qs, _ = median_time(lambda: dijkstra(G, directed=False, indices=src), reps)
    t_n, _ = median_time(lambda: geodesics.geodesic_matrix(M.V, M.F), reps)
    t_ns, _ = median_time(lambda: dijkstra(G, directed=False), reps)
    return [
        row("geodesics n x q (q=1000), FAUST", t_q, t_qs, "one scipy dijkstra call"),
        row(f"geodesics n x n, FAUST n={M.n}", t_n, t_ns, "one scipy dijkstra call"),
    ]


def bench_zoomout(reps):
    from pyFM.refine.zoomout import zoomout_refine

    from pcgau import pipeline
    from pcgau.evaluation import metrics
    from pcgau.geometry import geodesics
    from pcgau.geometry.correspondence import Correspondence
    from pcgau.matching import fmaps

    M, N = faust_shape("tr_reg_000"), faust_shape("tr_reg_020")
    PM, PN = M.lb(60)[1], N.lb(60)[1]
    corr = Correspondence.identity(M.n, N.n)
    lm = corr.landmarks([500, 1500, 2500, 3500, 4500, 5500])
    C0, _ = pipeline.match(M, N, PM, PN, "no17", corr, lm, k=20, fixed_iters=0, start="own")
    t_ours, (C, p_ours) = median_time(lambda: fmaps.zoomout(C0, PM, PN, N.mass, k=60), reps)
    t_fm, (C2, p_fm) = median_time(lambda: zoomout_refine(C0, PM, PN, nit=40, step=1, A2=N.mass, return_p2p=True), reps)
    idx = np.arange(M.n)
    a1 = metrics.age(geodesics.geodesic_pairs(M.V, M.F, p_ours, idx))
    a2 = metrics.age(geodesics.geodesic_pairs(M.V, M.F, p_fm, idx))
    return [
        row(
            "ZoomOut 20 -> 60, FAUST 000 -> 020 (LB, same initial C)",
            t_ours,
            t_fm,
            "pyFM zoomout_refine",
            f"AGE ours {a1:.5f}, pyFM {a2:.5f} ({100 * (a1 - a2) / a2:+.2f}%)",
        )
    ]


def bench_p2p(reps):
    from scipy.spatial import cKDTree

    from pcgau.matching import p2p

    M, N = faust_shape("tr_reg_000"), faust_shape("tr_reg_020")
    PM, PN = M.lb(60)[1], N.lb(60)[1]
    t_ours, a = median_time(lambda: p2p.nearest_neighbors(PM, PN), reps)
    t_kd, b = median_time(lambda: cKDTree(PM).query(PN, workers=-1)[1], reps)
    same = np.mean(a == b)
    return [
        row(
            f"point-wise conversion n={M.n}, k=60",
            t_ours,
            t_kd,
            "cKDTree build + query, all cores",
            f"{100 * same:.2f}% identical matches",
        )
    ]


def child_scaling(kind, n):
    """Run one scaling measurement (in a subprocess); print JSON with seconds and peak RSS."""
    from pcgau import bases, mesh, synthetic
    from pcgau.evaluation import metrics
    from pcgau.geometry import geodesics
    from pcgau.matching.p2p import fmap_from_p2p, p2p_from_fmap

    levels = max(0, int(np.floor(np.log(n / 1000) / np.log(4))))  # a template of >= 1000 vertices
    base = int(round(n / 4**levels))
    V0, F0 = synthetic.make_template(resolution=base)
    V, F = synthetic.subdivide(V0, F0, levels)
    V = mesh.normalize_area(V, F)
    A = mesh.massmatrix(V, F)
    t = time.perf_counter()
    if kind == "pcgau":
        bases.pc_gau_basis(V, F, A, q=1000, sigma=0.05, k=60)
    elif kind == "lb":
        bases.lb_basis(V, F, 60, A)
    elif kind in ("age", "zoomout"):
        P0, _ = synthetic.make_pose(V0, F0, pose=1)
        P, _ = synthetic.subdivide(P0, F0, levels)
        P = mesh.normalize_area(P, F)
        evals, PhiM = bases.lb_basis(V, F, 60, A)
        _, PhiN = bases.lb_basis(P, F, 60)
        idx, AN = np.arange(len(V)), mesh.massmatrix(P, F)
        t = time.perf_counter()  # time the evaluation itself: GT C, p2p and exact AGE; or ZoomOut
        if kind == "age":
            p2p = p2p_from_fmap(fmap_from_p2p(idx, PhiM, PhiN, AN), PhiM, PhiN)
            t_p2p = time.perf_counter() - t
            age = metrics.age(geodesics.geodesic_pairs(V, F, p2p, idx))
        else:  # from the GT C at k = 20 to 60, as the workflow's ZoomOut jobs refine
            from pcgau.matching import fmaps

            fmaps.zoomout(fmap_from_p2p(idx, PhiM[:, :20], PhiN[:, :20], AN), PhiM, PhiN, AN.diagonal(), k=60)
    elif kind == "metrics":  # a shape_metrics job's work without a stored matrix: bounded searches
        Phi = bases.pc_gau_basis(V, F, A, q=1000, sigma=0.05, k=60)
        t = time.perf_counter()
        metrics.embedding_metrics(Phi, None, mesh=(V, F))
        metrics.dirichlet_energy(Phi, mesh.cotmatrix(V, F), A)
        metrics.approximation_error(Phi, A, metrics.test_functions(V, F))
    seconds = time.perf_counter() - t
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # MB (Linux: KiB)
    out = {"kind": kind, "n": len(V), "seconds": seconds, "peak_rss_mb": rss}
    if kind == "age":
        out.update(p2p_seconds=t_p2p, age=age)
    print(json.dumps(out))


SCALING = (
    ("pcgau", "PC-GAU q=1000 k=60", "pcgau"),
    ("lb", "LB k=60", "lb"),
    ("age", "AGE of a GT map, exact, no n x n", "pair"),
    ("zoomout", "ZoomOut 20 -> 60 (LB)", "pair"),
    ("metrics", "per-shape metrics (PC-GAU k=60), bounded searches", "metrics"),
)


def bench_scaling(sizes, reps):
    """Per size, each kind of :func:`child_scaling` in fresh processes, the kinds alternating
    (benchmarks/procs.py): median (range) of ``reps``, the largest peak RSS beside the rule's
    ``mem_mb``."""
    from pcgau.workflow.resources import resources_mb

    rows = []
    for n in sizes:
        res = procs.interleaved(
            {kind: [sys.executable, __file__, "--child", kind, str(n)] for kind, _, _ in SCALING},
            reps,
            log=lambda m, n=n: print(f"n~{n} {m}", file=sys.stderr, flush=True),
        )
        for kind, label, rule in SCALING:
            runs = res["runs"][kind]
            r = runs[-1]
            est = resources_mb(rule, r["n"], 1000, 60)
            extra = (
                f"; of which C and p2p {statistics.median(x['p2p_seconds'] for x in runs):.1f} s"
                if kind == "age"
                else ""
            )
            rows.append(
                f"| {label}, synthetic n={r['n']} | {procs.summary([x['seconds'] for x in runs])} | | | "
                f"peak RSS {max(x['peak_rss_mb'] for x in runs):.0f} MB (the rule's mem_mb: {est} MB){extra}; "
                f"{procs.conditions(res)} |"
            )
    return rows


def bench_orchestration(configfile=None):
    """The default workflow (or ``configfile``) in a scratch folder: wall time against the
    rules' own ``benchmark:`` times. A job's interval is [end - s, end], its end being the
    mtime of its benchmark file; "no job running" is the wall time outside their union
    (Snakemake's start, DAG building and scheduling gaps)."""
    import csv
    import shutil
    import tempfile

    work = Path(tempfile.mkdtemp(prefix="pcgau-bench-"))
    cmd = ["snakemake", "-c2", "--snakefile", str(REPO / "Snakefile"), "--directory", str(work), "--quiet"]
    if configfile:  # its relative mesh and map paths are taken from the current directory
        import yaml

        cfg = yaml.safe_load(Path(configfile).read_text())
        for ds in (cfg.get("datasets") or {}).values():
            for key in ("meshes", "maps"):
                if isinstance(ds, dict) and isinstance(ds.get(key), str) and not os.path.isabs(ds[key]):
                    ds[key] = os.path.abspath(ds[key])
        (work / "config.yaml").write_text(yaml.safe_dump(cfg))
        cmd += ["--configfile", str(work / "config.yaml")]
    t0 = time.time()
    subprocess.run(cmd, check=True, capture_output=True)
    wall = time.time() - t0
    jobs = []
    for f in (work / "results" / "benchmarks").rglob("*.tsv"):
        with open(f) as fh:
            s = float(next(csv.DictReader(fh, delimiter="\t"))["s"])
        end = f.stat().st_mtime
        jobs.append((end - s, end, f.relative_to(work / "results" / "benchmarks").parts[0]))
    shutil.rmtree(work, ignore_errors=True)
    busy, last = 0.0, t0
    for a, b, _ in sorted(jobs):
        a, b = max(a, last), max(b, last)
        busy, last = busy + (b - a), b
    total = sum(b - a for a, b, _ in jobs)
    per_rule = {}
    for a, b, rule in jobs:
        per_rule.setdefault(rule, []).append(b - a)
    small = ", ".join(f"{r} {len(v)} x {np.median(v):.2f} s" for r, v in sorted(per_rule.items()) if len(v) >= 10)
    name = Path(configfile).name if configfile else "default"
    return [
        f"| `snakemake -c2` run ({name} config), {len(jobs)} jobs | {wall:.1f} | "
        f"{total:.1f} (sum of the jobs' benchmark s) | "
        f"{total / wall:.2f} cores busy | no job running {100 * (1 - busy / wall):.0f}% of the wall time; "
        f"median job: {small} |"
    ]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--only", choices=SECTIONS, action="append", help="run only these sections (repeatable)")
    ap.add_argument("--reps", type=int, default=3, help="repetitions per timing (median)")
    ap.add_argument("--sizes", default="10000,50000,100000,200000", help="vertex counts of the scaling meshes")
    ap.add_argument("--configfile", help="orchestration: run this workflow config instead of the default")
    ap.add_argument("-o", "--output", help="also write the Markdown table to this file")
    ap.add_argument("--child", nargs=2, metavar=("KIND", "N"), help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        return child_scaling(args.child[0], int(args.child[1]))
    sections = args.only or SECTIONS
    lines = ["| task | ours (s) | reference (s) | ratio | note |", "|---|---|---|---|---|"]
    for name in sections:
        print(f"benchmark: {name}...", file=sys.stderr, flush=True)
        if name == "scaling":
            lines += bench_scaling([int(s) for s in args.sizes.split(",")], args.reps)
        elif name == "orchestration":
            lines += bench_orchestration(args.configfile)
        else:
            lines += globals()[f"bench_{name}"](args.reps)
    table = "\n".join(lines)
    print(table)
    if args.output:
        Path(args.output).write_text(table + "\n")


if __name__ == "__main__":
    sys.exit(main())
