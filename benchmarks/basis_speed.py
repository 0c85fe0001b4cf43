"""A basis as a user gets it, whole processes: ``pcgau basis`` against pyFM's LB, k=200.

    python benchmarks/basis_speed.py                 # FAUST tr_reg_000 and a 51k mesh; 5 reps
    python benchmarks/basis_speed.py --cases faust --reps 7

Each measurement is the wall time of one fresh process, from start to exit (imports, reading
the file, the basis, writing it for ours), the two commands alternating (benchmarks/procs.py):

    A  pcgau basis MESH --basis pcgau --q 1000 --sigma 0.05 --k 200 -o OUT.h5
    B  python -c "from pyFM.mesh import TriMesh; TriMesh(MESH, area_normalize=True).process(k=200, intrinsic=False, verbose=False)"

B is pyFM's own call, as its README shows it (it computes the LB eigenpairs and keeps them in
memory). ``--floor`` adds two processes, interleaved with the others, that stop early:

    searches  the imports of ``pcgau basis``, reading the mesh, the 1000 farthest point samples
              and their edge-graph Dijkstra searches: what PC-GAU with q=1000 cannot skip
    floor     the same, then the Gaussians, their Gram matrix and its 200 leading eigenpairs:
              every step whose result fixes the atoms' bits (not the atoms' product, their
              re-orthonormalization, signs or output)

and prints their ratios to B: lower bounds of A's ratio, for any change (searches) and for
any change that keeps the bases bit for bit (floor).

Cases: ``faust`` (FAUST tr_reg_000, 6890 vertices, from ``PCGAU_DATA``), ``s51k``
(the synthetic template subdivided twice, 50994 vertices, written to a temporary OFF file).
"""  # noqa: E501 -- keeps the pyFM command (line 10) copy-pasteable on one line

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import procs

CASES = ("faust", "s51k")


# the early stops of `pcgau basis --basis pcgau --q 1000 --k 200` (same imports, same calls)
SEARCHES = (
    "import sys; import numpy as np, scipy.linalg as la; import pcgau.cli; "
    "from pcgau.geometry.shape import load_shape; from pcgau.bases import centre_geodesics, weighted_gaussians; "
    "s = load_shape(sys.argv[1]); D, _ = centre_geodesics(s.V, s.F, 1000)"
)
FLOORS = {
    "searches": ("imports, reading, sampling and the 1000 Dijkstra searches alone", SEARCHES),
    "floor": (
        "the same with the Gaussians, their Gram matrix and its eigh (the steps fixing the atoms' bits)",
        SEARCHES + "; X = weighted_gaussians(D, s.mass, 0.05); la.eigh(X.T @ X, subset_by_index=[800, 999])",
    ),
}


def write_s51k(path):
    """The synthetic template of about 3200 vertices subdivided twice (as run.py --only scaling)."""
    import numpy as np

    from pcgau import synthetic

    V0, F0 = synthetic.make_template(resolution=3125)
    V, F = synthetic.subdivide(V0, F0, 2)
    with open(path, "w") as fh:
        fh.write(f"OFF\n{len(V)} {len(F)} 0\n")
        np.savetxt(fh, V, fmt="%.17g")
        np.savetxt(fh, np.column_stack([np.full(len(F), 3), F]), fmt="%d")
    return path


def timed(argv):
    """Print ``{"seconds": wall time of argv}`` (the child of a measurement)."""
    t = time.perf_counter()
    res = subprocess.run(argv, capture_output=True, text=True)
    seconds = time.perf_counter() - t
    if res.returncode != 0:
        sys.exit(f"{' '.join(argv)} failed: {res.stderr.strip()[-300:]}")
    print(json.dumps({"seconds": seconds}))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cases", default=",".join(CASES), help=f"comma-separated, of {', '.join(CASES)}")
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument(
        "--floor", action="store_true", help="also time two early stops of A, lower bounds of its time (see above)"
    )
    ap.add_argument("--timed", nargs=argparse.REMAINDER, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.timed:
        return timed(args.timed)
    pcgau = shutil.which("pcgau") or sys.exit("the pcgau command is not installed (pip install -e .)")
    print("| task | pcgau basis (s) | pyFM process (s) | ratio | note |")
    print("|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for case in args.cases.split(","):
            mesh = (
                procs.data_dir() / "faust" / "tr_reg_000.off" if case == "faust" else write_s51k(Path(tmp) / "s51k.off")
            )
            out = Path(tmp) / "basis.h5"
            wrap = [sys.executable, __file__, "--timed"]
            commands = {
                "pcgau": wrap
                + [
                    pcgau,
                    "basis",
                    str(mesh),
                    "--basis",
                    "pcgau",
                    "--q",
                    "1000",
                    "--sigma",
                    "0.05",
                    "--k",
                    "200",
                    "-o",
                    str(out),
                ],
                "pyfm": wrap
                + [
                    sys.executable,
                    "-c",
                    "import sys; from pyFM.mesh import TriMesh; TriMesh(sys.argv[1], "
                    "area_normalize=True).process(k=200, intrinsic=False, verbose=False)",
                    str(mesh),
                ],
            }
            if args.floor:
                commands.update(
                    {label: wrap + [sys.executable, "-c", code, str(mesh)] for label, (_, code) in FLOORS.items()}
                )
            res = procs.interleaved(commands, args.reps, log=lambda m: print(m, file=sys.stderr))
            print(
                procs.ratio_row(
                    f"whole-process basis k=200 (PC-GAU q=1000 vs pyFM LB), {case}",
                    res,
                    "pcgau",
                    "pyfm",
                    "the two commands above",
                ),
                flush=True,
            )
            for label, (task, _) in FLOORS.items():
                if label in res["runs"]:
                    print(
                        procs.ratio_row(
                            f"{label}: {task}, {case}",
                            res,
                            label,
                            "pyfm",
                            "the same runs, interleaved with both (a lower bound)",
                        ),
                        flush=True,
                    )


if __name__ == "__main__":
    sys.exit(main())
