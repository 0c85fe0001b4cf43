"""ZoomOut 20 -> 60: pcgau's against pyFM's ``zoomout_refine``, in the same basis from the same C0.

    python benchmarks/zoomout_pyfm.py                 # FAUST and TOSCA centaur, 5 reps
    python benchmarks/zoomout_pyfm.py --cases faust --reps 7

Procedure (benchmarks/procs.py, as every ratio in benchmarks/results.md): each measurement is
a fresh Python process that loads the case's cached inputs and times only the ZoomOut; the two
implementations alternate (A B, B A, ...); a row gives the median and range of ``--reps``
runs, the cores other processes kept busy, and whether the two gave the same final map.

Both sides get the same inputs: the LB eigenfunctions (k = 60) of the two unit-area meshes
and C0, the ground-truth functional map at 20 atoms. pcgau: ``pcgau.matching.fmaps.zoomout(C0, PM, PN,
mass_N, k=60)``, which returns C and the final point-wise map. pyFM, as its users call it: a
``FunctionalMapping`` of the two meshes (carrying that basis, ``pcgau.interop.pyfm.trimesh``),
then ``fm.zoomout_refine(C0, nit=40, step=1)`` and ``fm.get_p2p(FM=C)`` for the final map.

Cases (``PCGAU_DATA``, default ``../shared/data``):
  faust   FAUST tr_reg_000 -> tr_reg_020 (6890 vertices)
  centaur TOSCA centaur0 -> centaur1 (15768 vertices)
"""

import hashlib
import json
import sys
import time
from pathlib import Path

import numpy as np
import procs

CASES = {
    "faust": ("faust/tr_reg_000.off", "faust/tr_reg_020.off"),
    "centaur": ("tosca/centaur0.off", "tosca/centaur1.off"),
}
K0, K = 20, 60


def prepare(case, path):
    """Write the case's inputs (meshes, LB bases, C0); returns the vertex count."""
    from pcgau import bases
    from pcgau.geometry.shape import load_shape
    from pcgau.matching import p2p

    M, N = (load_shape(procs.data_dir() / name) for name in CASES[case])
    PM, PN = bases.lb_basis(M.V, M.F, K)[1], bases.lb_basis(N.V, N.F, K)[1]
    C0 = p2p.fmap_from_p2p(np.arange(M.n), PM[:, :K0], PN[:, :K0], N.mass)  # both registrations share vertices
    np.savez(
        path,
        meshes=[str(procs.data_dir() / name) for name in CASES[case]],
        PM=PM,
        PN=PN,
        C0=C0,
        massN=N.mass.diagonal(),
    )
    return M.n


def child(impl, path):
    """One measurement in this fresh process: JSON with the seconds and a hash of the final map."""
    d = np.load(path)
    if impl == "pcgau":
        from pcgau.matching import fmaps

        t = time.perf_counter()
        _, out = fmaps.zoomout(d["C0"], d["PM"], d["PN"], d["massN"], k=K)
    else:
        from pyFM.functional import FunctionalMapping

        from pcgau.interop.pyfm import trimesh

        m1, m2 = trimesh(str(d["meshes"][0]), d["PM"]), trimesh(str(d["meshes"][1]), d["PN"])
        fm = FunctionalMapping(m1, m2)
        t = time.perf_counter()
        C = fm.zoomout_refine(d["C0"], nit=K - K0, step=1)
        out = fm.get_p2p(FM=C)
    seconds = time.perf_counter() - t
    print(json.dumps({"seconds": seconds, "hash": hashlib.sha1(np.asarray(out, np.int64).tobytes()).hexdigest()}))


def measure(case, reps, workdir):
    path = Path(workdir) / f"{case}.npz"
    n = prepare(case, path)
    res = procs.interleaved(
        {impl: [sys.executable, __file__, "--child", impl, str(path)] for impl in ("pcgau", "pyfm")},
        reps,
        log=procs.log_for(case),
    )
    same = len({r["hash"] for runs in res["runs"].values() for r in runs}) == 1
    return procs.ratio_row(
        f"ZoomOut {K0} -> {K}, {case} n={n}, LB, same C0",
        res,
        "pcgau",
        "pyfm",
        "same final map" if same else "FINAL MAPS DIFFER",
    )


def main(argv=None):
    header = "| task | pcgau (s) | pyFM zoomout_refine (s) | ratio | note |\n|---|---|---|---|---|"
    return procs.main_cases(__doc__, CASES, header, measure, child, 2, argv)


if __name__ == "__main__":
    sys.exit(main())
