"""Where the error is on partial shapes: the geodesic error against the distance to the cut.

    python benchmarks/partial_figure.py results/runs/partial faust_r_partial --method partial -o near_cut.png

For each pair of the dataset's run (both cases, told apart by the source's name) and each basis,
every target point with ground truth gets its error (on the source, the whole's unit area) and
its distance along the target's edges to the target's boundary (the cut or the holes' rims).
Prints the mean error per band of distance, per case and basis (Markdown), and draws it.
"""

import argparse
import glob
import os
from collections import defaultdict

import numpy as np

from pcgau.evaluation.span import BANDS as SPAN_BANDS
from pcgau.geometry.geodesics import boundary_distance
from pcgau.io.artifacts import read_shape
from pcgau.io.store import read_artifact

BASES = {"pcgau": "PC-GAU", "lb": "LB"}
BANDS = np.array(SPAN_BANDS)  # distance to the boundary, unit area of the whole


def collect(run, dataset, method, k):
    """``{case: {basis: [(distance, error) arrays per pair]}}`` from the run's pair metrics."""
    shapes, out = {}, defaultdict(lambda: defaultdict(list))
    for folder in sorted(glob.glob(os.path.join(run, dataset, "metrics", "pairs", "*"))):
        source, target = os.path.basename(folder).split("__")
        case = "partial-to-partial" if "-" in source else "partial-to-full"
        if target not in shapes:
            S = read_shape(os.path.join("results", dataset, "shapes", f"{target}.h5"))
            shapes[target] = boundary_distance(S.V, S.F)
        for b in BASES:
            # a basis's setting names its file: lb_<method>_k60.h5, pcgau_q1000_s0.05_n1_<method>_k60.h5
            for path in sorted(glob.glob(os.path.join(folder, f"{b}_*{method}_k{k}.h5")))[:1]:
                data = read_artifact(path, required=("error", "corr_N"))[0]
                out[case][b].append((shapes[target][data["corr_N"]], data["error"]))
    return out


def banded(pairs):
    """Mean error per distance band over all points of all pairs: (bands,) with NaN where empty."""
    d = np.concatenate([p[0] for p in pairs])
    e = np.concatenate([p[1] for p in pairs])
    idx = np.digitize(d, BANDS) - 1
    return np.array([e[idx == i].mean() if (idx == i).any() else np.nan for i in range(len(BANDS) - 1)])


def draw(table, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(table), figsize=(5 * len(table), 3.6), squeeze=False)
    names = [f"{a:g}-{b:g}" for a, b in zip(BANDS[:-1], BANDS[1:])]
    for ax, (case, per) in zip(axes[0], sorted(table.items())):
        for b, values in per.items():
            ax.plot(names, values, marker="o", label=BASES[b])
        ax.set_title(case)
        ax.set_xlabel("distance to the cut (unit area of the whole)")
        ax.set_ylabel("mean geodesic error")
        ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=150)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run", help="the run's results folder (results/runs/partial)")
    p.add_argument("dataset")
    p.add_argument("--method", default="partial")
    p.add_argument("--k", type=int, default=60)
    p.add_argument("-o", "--out", default=None, help="PNG to draw")
    args = p.parse_args(argv)
    data = collect(args.run, args.dataset, args.method, args.k)
    table = {case: {b: banded(v) for b, v in per.items()} for case, per in data.items()}
    print(f"\n**{args.dataset}, {args.method}: mean error (x1e-3) by distance to the cut**\n")
    print("| case | basis | " + " | ".join(f"{a:g}-{b:g}" for a, b in zip(BANDS[:-1], BANDS[1:])) + " |")
    print("|---|---|" + "---|" * (len(BANDS) - 1))
    for case, per in sorted(table.items()):
        for b, values in per.items():
            print(f"| {case} | {BASES[b]} | " + " | ".join(f"{1e3 * v:.1f}" for v in values) + " |")
    if args.out:
        draw(table, args.out)


if __name__ == "__main__":
    main()
