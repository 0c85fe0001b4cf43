"""The q geodesic searches of PC-GAU: ``pcgau.geodesics.geodesics_from`` against one scipy call.

    python benchmarks/geodesics_scipy.py                 # FAUST and TOSCA centaur, q=1000, 5 reps
    python benchmarks/geodesics_scipy.py --cases faust --reps 7

Procedure (benchmarks/procs.py, as every ratio in benchmarks/results.md): each measurement is
a fresh Python process that reads the mesh, builds its edge graph and samples the q = 1000
centres (farthest points, as the basis does), then times only the searches; the two
implementations alternate; a row gives the median and range of ``--reps`` runs, the cores
other processes kept busy, and the largest difference between the two distance matrices.

A: ``geodesics_from(V, F, centres, dtype=float32, graph=G)`` as the basis calls it (its pool
of processes on the cores available). B: what a user of scipy writes,
``scipy.sparse.csgraph.dijkstra(G, indices=centres)``, one call on the same graph.

Cases (``PCGAU_DATA``, default ``../shared/data``): ``faust`` (tr_reg_000, 6890 vertices),
``centaur`` (TOSCA centaur0, 15768 vertices).
"""

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import procs

REPO = Path(__file__).resolve().parent.parent
CASES = {"faust": "faust/tr_reg_000.off", "centaur": "tosca/centaur0.off"}
Q = 1000


def data_dir():
    path = Path(os.environ.get("PCGAU_DATA", REPO.parent / "shared" / "data"))
    return path if path.is_absolute() else (REPO / path).resolve()


def child(impl, mesh, out):
    """One measurement in this fresh process: JSON with the seconds; the distances go to ``out``."""
    from pcgau.geodesics import edge_graph, geodesics_from
    from pcgau.sampling import sample_vertices
    from pcgau.shape import load_shape

    shape = load_shape(mesh)
    G = edge_graph(shape.V, shape.F)
    centres = sample_vertices(shape.V, shape.F, Q, "euclidean", 0)
    t = time.perf_counter()
    if impl == "pcgau":
        D = geodesics_from(shape.V, shape.F, centres, dtype=np.float32, graph=G)
    else:
        from scipy.sparse.csgraph import dijkstra

        D = dijkstra(G, indices=centres).T
    seconds = time.perf_counter() - t
    np.save(out, np.asarray(D, dtype=np.float64))
    print(json.dumps({"seconds": seconds}))


def measure(case, reps, work):
    mesh = str(data_dir() / CASES[case])
    outs = {impl: str(Path(work) / f"{case}_{impl}.npy") for impl in ("pcgau", "scipy")}
    res = procs.interleaved({impl: [sys.executable, __file__, "--child", impl, mesh, outs[impl]] for impl in outs},
                            reps, log=lambda msg: print(f"  {case} {msg}", file=sys.stderr, flush=True))
    secs = {impl: [r["seconds"] for r in runs] for impl, runs in res["runs"].items()}
    A, B = np.load(outs["pcgau"]), np.load(outs["scipy"])
    diff = float(np.abs(A - B).max() / B.max())
    a, b = statistics.median(secs["pcgau"]), statistics.median(secs["scipy"])
    return (f"| {Q} geodesic searches, {case} n={len(A)} | {procs.summary(secs['pcgau'])} | {procs.summary(secs['scipy'])} | "
            f"{a / b:.2f} | ours float32: largest difference {diff:.1g} of the diameter; {procs.conditions(res)} |")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cases", default=",".join(CASES), help=f"comma-separated, of {', '.join(CASES)}")
    ap.add_argument("--reps", type=int, default=5, help="measurements of each implementation (median, range)")
    ap.add_argument("--child", nargs=3, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        return child(*args.child)
    cases = args.cases.split(",")
    unknown = sorted(set(cases) - set(CASES))
    if unknown:
        ap.error(f"unknown case(s) {', '.join(unknown)}; choose from {', '.join(CASES)}")
    print("| task | pcgau (s) | scipy dijkstra, one call (s) | ratio | note |\n|---|---|---|---|---|")
    with tempfile.TemporaryDirectory(prefix="pcgau-geodesics-") as work:
        for case in cases:
            print(measure(case, args.reps, work), flush=True)


if __name__ == "__main__":
    sys.exit(main())
