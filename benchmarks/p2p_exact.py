"""Exact point-wise conversion: today's search against the float64 brute force it replaced.

    python benchmarks/p2p_exact.py                      # FAUST, centaur, 63k, 204k; 5 reps
    python benchmarks/p2p_exact.py --cases faust,c63k --reps 7

Procedure (every ratio in benchmarks/results.md follows it): each measurement is a fresh
Python process that loads a cached embedding (or mesh pair) and times only the measured
call; the two implementations alternate (A B, B A, ...); each row gives the median and the
range of ``--reps`` runs, the cores other processes kept busy, and whether the two gave
identical point-wise maps (see benchmarks/procs.py; a row marked loaded is rerun, not quoted).

Cases (``PCGAU_DATA``, default ``../shared/data``):
  faust   FAUST tr_reg_000 -> 020, PC-GAU k=60, ground-truth C (6890 vertices)
  centaur TOSCA centaur0 -> 1, PC-GAU k=60, ground-truth C (15768 vertices)
  c63k    centaur0 -> 1 subdivided once (63066 vertices), LB k=60, ground-truth C
  zcentaur ZoomOut 20 -> 60 on the centaur pair from the ground-truth C at 20 (LB), whole ZoomOut
  z63k    the same on the 63k pair, today's search only (41 brute-force searches of 63k^2 would
          take about 10 minutes a run)
  s204k   the synthetic 203970-vertex template and pose (as `run.py --only scaling`), LB k=60
"""

import hashlib
import json
import sys
import time
from pathlib import Path

import numpy as np
import procs

CASES = ("faust", "centaur", "c63k", "zcentaur", "z63k", "s204k")


def brute_force_f64(X, Y, chunk_bytes=32 << 20):
    """The search before this change: ``argmin_j |x_j|^2 - 2 x_j.y`` as one float64 product
    per block of about 32 MB (kept here as the reference)."""
    Xa = np.ascontiguousarray(np.hstack([-2.0 * X, np.einsum("ij,ij->i", X, X)[:, None]]).T)
    Ya = np.hstack([Y, np.ones((Y.shape[0], 1))])
    out = np.empty(Y.shape[0], np.int64)
    rows = int(np.clip(chunk_bytes // (8 * max(1, X.shape[0])), 16, 4096))
    for s in range(0, Y.shape[0], rows):
        out[s : s + rows] = np.argmin(Ya[s : s + rows] @ Xa, axis=1)
    return out


def pair(case):
    """(M vertices, faces, N vertices) of a case, unit area, sharing connectivity."""
    from pcgau import mesh, synthetic
    from pcgau.geometry.shape import load_shape

    if case == "s204k":
        V0, F0 = synthetic.make_template(resolution=3125)
        P0, _ = synthetic.make_pose(V0, F0, pose=1)
        (V, F), (P, _) = synthetic.subdivide(V0, F0, 3), synthetic.subdivide(P0, F0, 3)
        return mesh.normalize_area(V, F), F, mesh.normalize_area(P, F)
    a, b = {"faust": ("faust/tr_reg_000.off", "faust/tr_reg_020.off")}.get(
        case, ("tosca/centaur0.off", "tosca/centaur1.off")
    )
    M, N = load_shape(procs.data_dir() / a), load_shape(procs.data_dir() / b)
    if case in ("c63k", "z63k"):
        (V, F), (P, _) = synthetic.subdivide(M.V, M.F, 1), synthetic.subdivide(N.V, N.F, 1)
        return mesh.normalize_area(V, F), F, mesh.normalize_area(P, F)
    return M.V, M.F, N.V


def prepare(case, path):
    """Write the case's inputs: the embedding pair (X, Y), or for z63k the bases and C0."""
    from pcgau import bases, mesh
    from pcgau.matching import p2p

    V, F, P = pair(case)
    k = 60
    if case in ("faust", "centaur"):
        PM = bases.pc_gau_basis(V, F, mesh.massmatrix(V, F), q=1000, sigma=0.05, k=k)
        PN = bases.pc_gau_basis(P, F, mesh.massmatrix(P, F), q=1000, sigma=0.05, k=k)
    else:
        PM, PN = bases.lb_basis(V, F, k)[1], bases.lb_basis(P, F, k)[1]
    massN = mesh.massmatrix(P, F).diagonal()
    C = p2p.fmap_from_p2p(np.arange(len(V)), PM, PN, mesh.massmatrix(P, F))
    if case.startswith("z"):
        np.savez(path, PM=PM, PN=PN, massN=massN, C0=C[:20, :20])
    else:
        np.savez(path, X=PM @ C.T, Y=PN)
    return len(V)


def child(case, impl, path):
    """One measurement in this fresh process: print JSON with seconds and a hash of the map."""
    from pcgau.matching import fmaps, p2p

    if impl == "brute64":
        p2p.nearest_neighbors = brute_force_f64  # p2p_from_fmap looks it up at call time
    d = np.load(path)
    t = time.perf_counter()
    if case.startswith("z"):
        _, out = fmaps.zoomout(d["C0"], d["PM"], d["PN"], d["massN"], k=60)
    else:
        out = p2p.nearest_neighbors(d["X"], d["Y"])
    seconds = time.perf_counter() - t
    print(json.dumps({"seconds": seconds, "hash": hashlib.sha1(np.asarray(out, np.int64).tobytes()).hexdigest()}))


def measure(case, reps, workdir):
    path = Path(workdir) / f"{case}.npz"
    n = prepare(case, path)
    impls = ("exact",) if case == "z63k" else ("exact", "brute64")
    res = procs.interleaved(
        {impl: [sys.executable, __file__, "--child", case, impl, str(path)] for impl in impls},
        reps,
        log=procs.log_for(case),
    )
    same = len({r["hash"] for runs in res["runs"].values() for r in runs}) == 1
    task = f"ZoomOut 20 -> 60, n={n}, LB" if case.startswith("z") else f"exact point-wise conversion, n={n}, k=60"
    if "brute64" not in res["runs"]:
        return f"| {task} ({case}) | {procs.summary(procs.seconds(res)['exact'])} | | | {procs.conditions(res)} |"
    return procs.ratio_row(f"{task} ({case})", res, "exact", "brute64", "identical maps" if same else "MAPS DIFFER")


def main(argv=None):
    header = "| task | exact search (s) | float64 brute force (s) | ratio | note |\n|---|---|---|---|---|"
    return procs.main_cases(__doc__, CASES, header, measure, child, 3, argv)


if __name__ == "__main__":
    sys.exit(main())
