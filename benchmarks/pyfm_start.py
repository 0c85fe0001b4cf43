"""Where pyFM's quick start beats PC-GAU's ZoomOut: is it pyFM's start, or its final size?

    python benchmarks/pyfm_start.py --data ../shared/data --out runs/pyfm_start.jsonl
    python benchmarks/pyfm_start.py --summary runs/pyfm_start.jsonl

For each pair of ``--sets`` (benchmarks/standard.py's pairs) with 6 landmarks of ``--seed``, one
JSON line of AGEs (x 1, unit area, along the edges) of these maps:

- ``pyfm_fit``, ``pyfm``: pyFM's quick start after its fit (K = 30) and after its ZoomOut (to 110
  LB eigenfunctions), as :func:`standard.pyfm_maps` calls it;
- ``pyfm_polished``: pyFM's final map through PC-GAU's polish (10 fixed-size iterations on
  PC-GAU's 60 atoms and LB's first 60 at once, :func:`pcgau.matching.fmaps.refine_joint`, which
  is what ``zoomout: {polish: k}`` does to ZoomOut's kept map);
- ``from_pyfm_fit``: PC-GAU's ZoomOut (20 to 60 atoms in PC-GAU, ``pipeline.zoomout_map``) from
  pyFM's fitted map, then that polish;
- ``ours``: PC-GAU's default ZoomOut (``pipeline.match(..., "zoomout")``).

``--summary`` adds ``best``, the better of ``ours`` and ``pyfm_polished`` on each pair (an oracle
that picks the start). If ``pyfm_polished`` is above ``pyfm`` where pyFM wins, PC-GAU's 60-atom
fixed point, not its start, is what separates the two (docs/benchmarks.md, "What is not met yet").
"""

import argparse
import json
import os

import numpy as np
import standard


def pair_row(shapes, ds, a, b, seed):
    from pcgau import pipeline
    from pcgau.geometry.laplacian import mass_vector
    from pcgau.matching import fmaps

    (M, PM), (N, PN) = shapes.get(ds, a), shapes.get(ds, b)
    corr, _ = standard.ground_truths(shapes.data, ds, a, b, M, N)
    lm = standard.landmarks(M, corr, seed)
    age = lambda p2p: float(pipeline.evaluate(M, p2p, corr)[1])  # noqa: E731
    LM, LN = M.lb(60)[1], N.lb(60)[1]
    polish = lambda p2p: fmaps.refine_joint(p2p, [(PM, PN), (LM, LN)], N.mass, 10)  # noqa: E731
    maps = standard.pyfm_maps(shapes.data, ds, a, b, lm)
    C0 = PN[:, :20].T @ (mass_vector(N.mass)[:, None] * PM[maps["fit"], :20])  # the fitted map's C at k0
    own = pipeline.zoomout_map(M, N, C0, PM, PN, 60, "own")[1]
    ours = pipeline.match(M, N, PM, PN, "zoomout", corr=corr, landmarks=lm)[1]  # its descriptors, as the CLI
    return dict(
        ds=ds, a=a, b=b, seed=seed, pyfm_fit=age(maps["fit"]), pyfm=age(maps["zoomout"]),
        pyfm_polished=age(polish(maps["zoomout"])), from_pyfm_fit=age(polish(own)), ours=age(ours),
    )  # fmt: skip


COLUMNS = ("pyfm_fit", "pyfm", "pyfm_polished", "from_pyfm_fit", "ours")


def summary(paths):
    rows = [json.loads(line) for p in paths for line in open(p)]
    for r in rows:  # an oracle: the better of PC-GAU's map and pyFM's polished, per pair
        r["best"] = min(r["ours"], r["pyfm_polished"])
    cols = (*COLUMNS, "best")
    print("| set | pairs | where | " + " | ".join(cols) + " | best against pyfm |")
    print("|---|---|---|" + "---|" * (len(cols) + 1))
    for ds in sorted({r["ds"] for r in rows}):
        mine = [r for r in rows if r["ds"] == ds]
        for where, keep in (("all", lambda r: True), ("pyFM ahead", lambda r: r["pyfm"] < r["ours"])):
            sel = [r for r in mine if keep(r)]
            if sel:
                mean = {c: np.mean([r[c] for r in sel]) for c in cols}
                cells = " | ".join(f"{100 * mean[c]:.3f}" for c in cols)
                print(f"| {ds} | {len(sel)} | {where} | {cells} | {100 * (mean['best'] / mean['pyfm'] - 1):+.1f}% |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", default=os.environ.get("PCGAU_DATA", "../shared/data"))
    ap.add_argument("--sets", nargs="+", default=["faust_r"], choices=standard.SETS)
    ap.add_argument("--seed", type=int, default=1, help="landmarks {fps: 6, seed: SEED} (default 1; -1: none)")
    ap.add_argument("--limit", type=int, default=0, help="the first N pairs of each set (0: all)")
    ap.add_argument("--cache", default="runs/cache", help="bases and LB eigenpairs per shape")
    ap.add_argument("--out", default="runs/pyfm_start.jsonl")
    ap.add_argument("--summary", nargs="+", metavar="JSONL", help="print the table of these outputs and stop")
    args = ap.parse_args()
    if args.summary:
        return summary(args.summary)
    done = set()
    if os.path.exists(args.out):
        done = {(r["ds"], r["a"], r["b"], r["seed"]) for r in map(json.loads, open(args.out))}
    shapes = standard.Shapes(args.data, args.cache)
    os.makedirs(os.path.dirname(args.out) or ".", exist_ok=True)
    with open(args.out, "a") as out:
        for ds in args.sets:
            for a, b in standard.benchmark_pairs(args.data, ds, limit=args.limit):
                if (ds, a, b, args.seed) not in done:
                    row = pair_row(shapes, ds, a, b, args.seed)
                    out.write(json.dumps(row) + "\n")
                    out.flush()
                    print(a, b, {c: round(100 * row[c], 3) for c in COLUMNS}, flush=True)


if __name__ == "__main__":
    main()
