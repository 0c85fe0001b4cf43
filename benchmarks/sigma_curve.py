"""How PC-GAU's sigma acts on the ground-truth maps and on the locality criterion of pcgau_auto.

For each sigma of a grid, on every shape of a FAUST set: the PC-GAU basis (q=1000, k=60,
normalized), the mean MGD (t=10) and EGDC (s=80) of its embedding over the q centres (the
criterion of :mod:`pcgau.bases.auto`, computed on each mesh alone), and the AGE of the ground-truth
map (C by least squares on the correspondence) over all ordered pairs. Then the sigma that
pcgau_auto chooses on each shape. Prints a Markdown table::

    python benchmarks/sigma_curve.py --only remeshed        # the remeshed FAUST (.vts ground truth)
    python benchmarks/sigma_curve.py --only faust           # the registrations (identity)

Reads the meshes from PCGAU_DATA (default ../shared/data). About five minutes a set on 2 cores.
"""

import argparse
import itertools
import sys
import warnings

import numpy as np
from paper_numbers import FAUST, data_dir

from pcgau import pipeline
from pcgau.bases import auto
from pcgau.bases.pcgau import centre_geodesics, pc_gau_from_geodesics
from pcgau.errors import MeshWarning
from pcgau.geometry.correspondence import Correspondence
from pcgau.geometry.shape import load_shape

SETS = {"faust": ("faust", "identity"), "remeshed": ("faust_remeshed", "vts")}
SIGMAS = (0.005, 0.01, 0.02, 0.03, 0.05, 0.07, 0.1, 0.15, 0.2)


def centre_metrics(Phi, D, centers, s=80, t=10):
    """Mean MGD (t) and EGDC (s) over the centres (:func:`pcgau.bases.auto.centre_metrics`)."""
    m = auto.centre_metrics(Phi, D, centers, s, t)
    return float(np.mean(m["mgd"])), float(np.mean(m["egdc"]))


def run(folder, corr_kind, sigmas, q=1000, k=60, geodesics="edges"):
    shapes, atoms, crit = {}, {}, {}
    for name in FAUST:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", MeshWarning)  # the remeshed poses' self-contacts: accepted
            S = load_shape(folder / f"{name}.off")
        D, c = centre_geodesics(S.V, S.F, q, geodesics=geodesics)
        for s in sigmas:
            atoms[name, s] = pc_gau_from_geodesics(D, S.mass, s, k)
            crit[name, s] = centre_metrics(atoms[name, s], D, c)
        S.auto_sigma = auto.choose_sigma(D, S.mass, c, k, auto.candidate_sigmas())[0]
        shapes[name] = S
        print(f"  {name}: n={S.n}, pcgau_auto sigma {S.auto_sigma:.4f}", file=sys.stderr, flush=True)
    ages = {s: [] for s in sigmas}
    for a, b in itertools.permutations(FAUST, 2):
        M, N = shapes[a], shapes[b]
        corr = (
            Correspondence.identity(M.n, N.n)
            if corr_kind == "identity"
            else Correspondence.from_vts(folder / f"{a}.vts", folder / f"{b}.vts", M.n, N.n)
        )
        for s in sigmas:
            p2p = pipeline.match(M, N, atoms[a, s], atoms[b, s], "gt", corr, k=k)[1]
            ages[s].append(pipeline.evaluate(M, p2p, corr)[1])
    return shapes, crit, ages


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", choices=sorted(SETS), action="append", help="a set (repeatable; default both)")
    ap.add_argument(
        "--sigmas",
        type=lambda t: tuple(float(x) for x in t.split(",")),
        default=SIGMAS,
        help="comma-separated amplitudes (default %(default)s)",
    )
    ap.add_argument(
        "--geodesics",
        choices=("edges", "heat", "exact"),
        default="edges",
        help="the distances of the Gaussians (bases.pcgau.geodesics; default %(default)s)",
    )
    args = ap.parse_args(argv)
    for key in args.only or sorted(SETS):
        sub, corr_kind = SETS[key]
        shapes, crit, ages = run(data_dir() / sub, corr_kind, args.sigmas, geodesics=args.geodesics)
        print(
            f"\n{key}, {args.geodesics} geodesics ({len(ages[args.sigmas[0]])} ordered pairs; GT-map AGE in 1e-3; "
            "MGD, EGDC: means over shapes)\n"
        )
        print("| sigma | GT AGE | MGD (t=10) | EGDC (s=80) |\n|---|---|---|---|")
        for s in args.sigmas:
            mgd, egdc = np.mean([crit[n, s] for n in FAUST], axis=0)
            print(f"| {s:g} | {1e3 * np.mean(ages[s]):.2f} | {mgd:.4f} | {egdc:.4f} |")
        print("\npcgau_auto's sigma: " + ", ".join(f"{n} {S.auto_sigma:.4f}" for n, S in shapes.items()))


if __name__ == "__main__":
    main()
