"""Per-shape metrics without an n x n matrix: bounded searches against the full rows they replaced.

    python benchmarks/shape_metrics.py                    # TOSCA centaur0, PC-GAU k=60; 5 reps
    python benchmarks/shape_metrics.py --shape wolf0 --reps 3

What is timed is the work of the ``shape_metrics`` job on a mesh above
``evaluation.full_geodesics_max_n`` (no stored matrix): Dis, EGDC and MGD (s=80, t=10), the
Dirichlet energies, the orthonormality and the approximation errors of the test functions.
``rows`` is the way before this change: every row of the geodesic matrix by a full Dijkstra,
on the cores the job had (2); ``bounded`` is :func:`pcgau.evaluation.metrics.embedding_metrics` with
``mesh=`` (bounded searches, one process). Procedure: benchmarks/procs.py (fresh processes,
interleaved, median and range, the load of other processes). Both must give the same values.
"""

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import procs


def child(how, mesh, basis_file):
    from pcgau.evaluation import metrics
    from pcgau.geometry.geodesics import edge_graph, geodesics_from
    from pcgau.geometry.shape import load_shape

    shape = load_shape(mesh)
    Phi = np.load(basis_file)
    t0 = time.perf_counter()
    if how == "rows":
        G = edge_graph(shape.V, shape.F)
        emb = metrics.embedding_metrics(Phi, lambda idx: geodesics_from(shape.V, shape.F, idx, workers=2, graph=G).T)
    else:
        emb = metrics.embedding_metrics(Phi, None, mesh=(shape.V, shape.F))
    metrics.dirichlet_energy(Phi, shape.stiffness, shape.mass)
    metrics.orthonormality_error(Phi, shape.mass)
    metrics.approximation_error(Phi, shape.mass, metrics.test_functions(shape.V, shape.F))
    seconds = time.perf_counter() - t0
    np.savez(Path(basis_file).with_suffix(f".{how}.npz"), **emb)  # compared by the parent
    print(json.dumps({"seconds": seconds}))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--shape", default="centaur0", help="a TOSCA shape (default centaur0)")
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--child", nargs=3, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        return child(*args.child)
    from pcgau import pipeline
    from pcgau.geometry.shape import load_shape

    mesh = procs.data_dir() / "tosca" / f"{args.shape}.off"
    shape = load_shape(mesh)
    with tempfile.TemporaryDirectory() as tmp:
        basis_file = Path(tmp) / "phi.npy"
        np.save(basis_file, pipeline.basis(shape, "pcgau", k=60, q=1000, sigma=0.05))
        me = [sys.executable, __file__, "--child"]
        res = procs.interleaved(
            {h: me + [h, str(mesh), str(basis_file)] for h in ("bounded", "rows")},
            args.reps,
            log=lambda m: print(m, file=sys.stderr),
        )
        a, b = np.load(basis_file.with_suffix(".bounded.npz")), np.load(basis_file.with_suffix(".rows.npz"))
        worst = max(float(np.max(np.abs(a[k] - b[k]) / np.maximum(np.abs(b[k]), 1e-300))) for k in b.files)
    t = {h: [r["seconds"] for r in res["runs"][h]] for h in res["runs"]}
    ratio = np.median(t["bounded"]) / np.median(t["rows"])
    print("| task | bounded searches (s) | full rows, 2 processes (s) | ratio | note |")
    print("|---|---|---|---|---|")
    print(
        f"| per-shape metrics (Dis, EGDC, MGD, Dirichlet, approximation), {args.shape} n={shape.n}, PC-GAU k=60 "
        f"| {procs.summary(t['bounded'])} | {procs.summary(t['rows'])} | {ratio:.2f} "
        f"| largest relative difference of a per-vertex value {worst:.1e}; {procs.conditions(res)} |"
    )


if __name__ == "__main__":
    sys.exit(main())
