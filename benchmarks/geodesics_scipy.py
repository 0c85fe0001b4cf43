"""The q geodesic searches of PC-GAU: ``pcgau.geometry.geodesics.geodesics_from`` against one scipy call.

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

import json
import sys
import time
from pathlib import Path

import numpy as np
import procs

CASES = {"faust": "faust/tr_reg_000.off", "centaur": "tosca/centaur0.off"}
Q = 1000


def child(impl, mesh, out):
    """One measurement in this fresh process: JSON with the seconds; the distances go to ``out``."""
    from pcgau.geometry.geodesics import edge_graph, geodesics_from
    from pcgau.geometry.sampling import sample_vertices
    from pcgau.geometry.shape import load_shape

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
    mesh = str(procs.data_dir() / CASES[case])
    outs = {impl: str(Path(work) / f"{case}_{impl}.npy") for impl in ("pcgau", "scipy")}
    res = procs.interleaved(
        {impl: [sys.executable, __file__, "--child", impl, mesh, outs[impl]] for impl in outs},
        reps,
        log=procs.log_for(case),
    )
    A, B = np.load(outs["pcgau"]), np.load(outs["scipy"])
    diff = float(np.abs(A - B).max() / B.max())
    return procs.ratio_row(
        f"{Q} geodesic searches, {case} n={len(A)}",
        res,
        "pcgau",
        "scipy",
        f"ours float32: largest difference {diff:.1g} of the diameter",
    )


def main(argv=None):
    header = "| task | pcgau (s) | scipy dijkstra, one call (s) | ratio | note |\n|---|---|---|---|---|"
    return procs.main_cases(__doc__, CASES, header, measure, child, 3, argv)


if __name__ == "__main__":
    sys.exit(main())
