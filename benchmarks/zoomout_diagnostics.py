"""Why ZoomOut gains less with PC-GAU than GT does on remeshed shapes: the measurements.

    python benchmarks/zoomout_diagnostics.py                       # remeshed FAUST, 4 pairs
    python benchmarks/zoomout_diagnostics.py --pairs tr_reg_007:tr_reg_020

For each pair (source:target) and basis (PC-GAU at the paper's parameters, LB), on unit-area
meshes with the `.vts` ground truth, prints:

- the Dirichlet energy phi^T S phi of atoms 10, 20, ..., 60 (LB: its eigenvalues);
- span consistency: the mean sin^2 of the principal angles between the first k atoms of the
  target and the first k atoms of the source transferred through the ground-truth map
  (0: the same space; the ground-truth map is completed to every target vertex through its
  nearest `.vts` point), for k = 10, 20, ..., 60;
- AGE of the ground-truth C at k = 20, 30, ..., 60, and of ZoomOut started from the
  ground-truth C at k0=20 when it reaches k (its trajectory);
- AGE after 0, 10, 20, 40 fixed-size (k=60) ZoomOut iterations started from the ground-truth C
  at 60: where the refinement settles when it starts near the truth.

AGE is the mean edge-graph geodesic error at the `.vts` points, on the source (x 1e-3).
Real meshes come from ``PCGAU_DATA`` (default ``../shared/data``).
"""

import argparse
import sys
import warnings

import numpy as np
from scipy.spatial import cKDTree

from pcgau import pipeline
from pcgau.geometry.correspondence import Correspondence
from pcgau.geometry.laplacian import mass_vector
from pcgau.geometry.shape import load_shape
from pcgau.matching.p2p import fmap_from_p2p, p2p_from_fmap

sys.path.insert(0, __import__("os").path.dirname(__file__))
from paper_numbers import FAUST, data_dir  # noqa: E402

KS = (10, 20, 30, 40, 50, 60)


def span_consistency(PM, PN, full_map, aN, k):
    """Mean sin^2 of the principal angles between span(PN[:, :k]) and span(PM[full_map, :k])."""
    X = PM[full_map, :k]
    L = np.linalg.cholesky(X.T @ (aN[:, None] * X))
    Q = np.linalg.solve(L, X.T).T  # A_N-orthonormal basis of the transferred span
    s = np.linalg.svd(PN[:, :k].T @ (aN[:, None] * Q), compute_uv=False)
    return 1.0 - float(np.mean(np.minimum(s, 1.0) ** 2))


def diagnose(M, N, PM, PN, corr, D_M):
    aN = mass_vector(N.mass)

    def age(p2p):
        return 1e3 * float(np.mean(D_M[p2p[corr.corr_N], corr.corr_M]))

    def gt(k):
        return pipeline.match(M, N, PM[:, :k], PN[:, :k], "gt", corr, k=k)[0]

    energy = np.einsum("ij,ij->j", PM[:, :60], M.stiffness @ PM[:, :60])
    _, rows = cKDTree(N.V[corr.corr_N]).query(N.V)
    full = corr.corr_M[rows]
    out = {
        "energy": [energy[k - 1] for k in KS],
        "consistency": [span_consistency(PM, PN, full, aN, k) for k in KS],
        "gt": [age(p2p_from_fmap(gt(k), PM, PN)) for k in KS[1:]],
    }
    C, traj = gt(20), []
    for k in range(21, 61):  # ZoomOut from the ground truth at 20, one atom a step
        p2p = p2p_from_fmap(C, PM[:, : k - 1], PN[:, : k - 1])
        if (k - 1) % 10 == 0:
            traj.append(age(p2p))
        C = fmap_from_p2p(p2p, PM[:, :k], PN[:, :k], N.mass)
    traj.append(age(p2p_from_fmap(C, PM[:, :60], PN[:, :60])))
    out["zoomout"] = traj
    C, fixed = gt(60), []
    for it in range(41):
        p2p = p2p_from_fmap(C, PM[:, :60], PN[:, :60])
        if it in (0, 10, 20, 40):
            fixed.append(age(p2p))
        C = fmap_from_p2p(p2p, PM[:, :60], PN[:, :60], N.mass)
    out["fixed"] = fixed
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument(
        "--pairs",
        nargs="+",
        default=["tr_reg_007:tr_reg_020", "tr_reg_000:tr_reg_007", "tr_reg_020:tr_reg_023", "tr_reg_000:tr_reg_023"],
        help="source:target names in faust_remeshed",
    )
    args = ap.parse_args(argv)
    from pcgau.geometry.geodesics import geodesic_matrix

    root = data_dir() / "faust_remeshed"
    names = sorted({n for p in args.pairs for n in p.split(":")} & set(FAUST)) or FAUST
    shapes, bases, D = {}, {}, {}
    for n in names:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            S = load_shape(root / f"{n}.off")
        shapes[n] = S
        bases[n, "pcgau"] = pipeline.basis(S, "pcgau")
        bases[n, "lb"] = pipeline.basis(S, "lb")
        D[n] = geodesic_matrix(S.V, S.F)
    print(
        "| pair | basis | Dirichlet energy, atoms 10..60 | span inconsistency k=10..60 | GT C AGE k=20..60 | "
        "ZoomOut from GT@20, AGE at k=20..60 | fixed-60 iterations 0/10/20/40 |\n|---|---|---|---|---|---|---|"
    )
    for p in args.pairs:
        a, b = p.split(":")
        M, N = shapes[a], shapes[b]
        corr = Correspondence.from_vts(root / f"{a}.vts", root / f"{b}.vts", M.n, N.n)
        for kind in ("pcgau", "lb"):
            r = diagnose(M, N, bases[a, kind], bases[b, kind], corr, D[a])

            def f(xs, fmt):
                return " ".join(fmt % x for x in xs)

            print(
                f"| {a}->{b} | {kind} | {f(r['energy'], '%.0f')} | {f(r['consistency'], '%.3f')} | "
                f"{f(r['gt'], '%.1f')} | "
                f"{f(r['zoomout'], '%.1f')} | {f(r['fixed'], '%.1f')} |",
                flush=True,
            )


if __name__ == "__main__":
    sys.exit(main())
