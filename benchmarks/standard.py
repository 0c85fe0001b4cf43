"""PC-GAU against LB (and pyFM's own pipeline) on the standard remeshed benchmarks.

For each pair of a benchmark (FAUST_r: the release's test pairs; TOSCA_r: within-class test
pairs, a few per class), each landmark setting (``--seeds``: 6 landmarks by farthest point
sampling from the corresponded point that seed draws, as the workflow's ``{fps: 6, seed: S}``;
``-1``: no landmarks) and each basis, it runs GT (once per pair), NO17 and ZoomOut through
:func:`pcgau.pipeline.match` with the library's defaults, or with ``--preset paper``, or with
``--params`` on top, and appends one JSON line per map to ``--out``: the AGE against the ``.vts``
ground truth and against the mirrored one (``.sym.vts``). ``--sets`` also takes the other shared
sets (``faust_remeshed``, ``faust``, ``tosca``, ``cat_lion``: :data:`OTHER_SETS`), where seed ``0``
is the data README's landmarks, so that a new default is checked on every shared dataset.
``--geodesics`` and ``--sigma`` change PC-GAU's Gaussians. ``--pyfm`` runs pyFM's own pipeline on
the same pairs instead, as its README's quick start calls it (WKS, ``fit(K=30, w_descr=1,
w_lap=0.1, w_dcomm=1, w_orient=1)``, ``zoomout_refine(nit=16, step=5)``), landmarks passed to
``preprocess`` when the setting has them. Bases and LB eigenpairs are cached per shape in
``--cache``; a rerun skips the (pair, setting) rows ``--out`` already holds, so an interrupted
run resumes. ``--summary`` prints the tables of docs/benchmarks.md from one or more outputs.

    python benchmarks/standard.py --data ../shared/data --seeds -1 1 2 3 --out runs/default.jsonl
    python benchmarks/standard.py --data ../shared/data --seeds -1 1 --preset paper --out runs/paper.jsonl
    python benchmarks/standard.py --data ../shared/data --seeds -1 1 --pyfm --out runs/pyfm.jsonl
    python benchmarks/standard.py --summary runs/default.jsonl runs/paper.jsonl runs/pyfm.jsonl
"""

import argparse
import collections
import json
import os
import time

import numpy as np

SETS = ("faust_r", "tosca_r")
METHODS = ("gt", "no17", "zoomout")
FAUST4 = [(f"tr_reg_{a:03d}", f"tr_reg_{b:03d}") for a in (0, 7, 20, 23) for b in (0, 7, 20, 23) if a != b]
WOLVES = [(f"wolf{i}", f"wolf{j}") for i in range(3) for j in range(3) if i != j]
OTHER_SETS = {  # the other shared sets (../shared/data/README.md): pairs, ground truth, reference landmarks
    "faust_remeshed": (FAUST4, "vts", {"indices": [400, 1200, 2000, 2800, 3600, 4400]}),
    "faust": (FAUST4, "identity", {"indices": [500, 1500, 2500, 3500, 4500, 5500]}),
    "tosca": (WOLVES + [(f"centaur{i}", f"centaur{i + 1}") for i in range(5)], "identity", None),
    "cat_lion": ([("cat-00", "lion-00")], "lion2cat", "landmarks.txt"),
}


def benchmark_pairs(data, ds, per_class=4, limit=0):
    """The release's test pairs: the first 20 of FAUST_r's; TOSCA_r's first ``per_class`` of each
    class; the other sets' pairs of :data:`OTHER_SETS` (every ordered pair of the four FAUST shapes,
    both ways among the wolves, five centaur pairs, cat to lion)."""
    out = OTHER_SETS[ds][0] if ds in OTHER_SETS else release_pairs(os.path.join(data, ds), ds, 20, per_class)
    return out[:limit] if limit else out


def release_pairs(folder, ds, faust, per_class):
    """The pairs of ``folder``'s ``test_pairs.txt``: the first ``faust`` for FAUST_r; for TOSCA_r
    the first ``per_class`` of each class."""
    with open(os.path.join(folder, "test_pairs.txt")) as fh:
        lines = [tuple(line.split()) for line in fh if line.strip()]
    if ds == "faust_r":
        return lines[:faust]
    seen, out = collections.Counter(), []
    for a, b in lines:
        cls = a.rstrip("0123456789")
        if seen[cls] < per_class:
            out.append((a, b))
            seen[cls] += 1
    return out


class Shapes:
    """Each shape loaded once, with its PC-GAU basis (k=60, the defaults; its Gaussians from the
    ``geodesics`` backend, of amplitude ``sigma``; None: the library's) and 200 LB eigenpairs
    cached (a file per shape, backend and amplitude)."""

    def __init__(self, data, cache, geodesics=None, sigma=None):
        from pcgau.defaults import DEFAULTS

        self.geodesics, self.sigma = geodesics or DEFAULTS["geodesics"], sigma or DEFAULTS["sigma"]
        self.data, self.cache, self.loaded = data, cache, {}
        os.makedirs(cache, exist_ok=True)

    def get(self, ds, name):
        from pcgau.geometry.shape import load_shape
        from pcgau.pipeline import basis

        if (ds, name) not in self.loaded:
            S = load_shape(os.path.join(self.data, ds, f"{name}.off"), warn=False)
            path = os.path.join(self.cache, f"{ds}_{name}_{self.geodesics}_s{self.sigma:g}.npz")
            if os.path.exists(path):
                z = np.load(path)
                P, evals, evecs = z["P"], z["evals"], z["evecs"]
            else:
                P = basis(S, "pcgau", 60, geodesics=self.geodesics, sigma=self.sigma)
                evals, evecs = S.lb(200)
                np.savez(path, P=P, evals=evals, evecs=evecs)
            S.set_lb(evals, evecs)
            self.loaded[(ds, name)] = S, P
        return self.loaded[(ds, name)]


def landmarks(M, corr, seed, n=6, ds=None, data=None):
    """Landmark vertex pairs of a setting: () for seed -1; for seed 0 the set's reference landmarks
    (the data README's: :data:`OTHER_SETS`); else the workflow's ``{fps: n, seed: seed}``."""
    from pcgau.geometry.correspondence import landmark_pairs

    if seed < 0:
        return ()
    if seed > 0:
        return landmark_pairs({"fps": n, "seed": seed}, corr, M)
    ref = OTHER_SETS.get(ds, (0, 0, None))[2]
    if ref is None:
        raise SystemExit(f"standard.py: {ds} has no reference landmarks (seed 0); use seeds >= 1 or -1")
    if isinstance(ref, str):
        ids = np.loadtxt(os.path.join(data, ds, ref), dtype=np.int64)
        return ids[:, 0], ids[:, 1]
    return landmark_pairs(ref, corr, M)


def ground_truths(data, ds, a, b, M, N):
    """The pair's ground truth and its mirrored one (None for a set without ``.sym.vts``)."""
    from pcgau.geometry.correspondence import Correspondence

    f = lambda name, suffix: os.path.join(data, ds, f"{name}{suffix}")  # noqa: E731
    kind = OTHER_SETS[ds][1] if ds in OTHER_SETS else "vts"
    if kind == "identity":
        return Correspondence.identity(M.n, N.n), None
    if kind != "vts":
        return Correspondence.from_map(f(kind, ""), M.n, N.n), None
    corr = Correspondence.from_vts(f(a, ".vts"), f(b, ".vts"), M.n, N.n)
    if not os.path.exists(f(a, ".sym.vts")):
        return corr, None
    return corr, Correspondence.from_vts(f(a, ".sym.vts"), f(b, ".vts"), M.n, N.n)


def _errors(M, p2p, corr, sym):
    """The map's AGE against the ground truth and against the mirrored one (the same without one)."""
    from pcgau.pipeline import evaluate

    age = evaluate(M, p2p, corr)[1]
    return dict(age=age, sym=age if sym is None else evaluate(M, p2p, sym)[1])


def ours(shapes, ds, a, b, seed, params, first, methods=METHODS):
    """GT (on the first setting), NO17 and ZoomOut (of them, ``methods``) with PC-GAU and LB: one
    record per map. LB's second path (NO17's ``start``, ZoomOut's ``upsample`` under ``auto``) runs
    in the PC-GAU atoms (``alt``), as the CLI and the workflow run it."""
    from pcgau.matching.descriptors import no17_descriptors
    from pcgau.pipeline import match

    (M, PM), (N, PN) = shapes.get(ds, a), shapes.get(ds, b)
    corr, sym = ground_truths(shapes.data, ds, a, b, M, N)
    lm = landmarks(M, corr, seed, ds=ds, data=shapes.data)
    none = np.zeros(0, np.int64)
    desc = no17_descriptors(M.lb(200), N.lb(200), M.mass, *(lm if len(lm) else (none, none)))
    for kind, (BM, BN), alt in (("pcgau", (PM, PN), None), ("lb", (M.lb(60)[1], N.lb(60)[1]), (PM, PN))):
        for method in [m for m in METHODS[0 if first else 1 :] if m in methods]:
            t = time.perf_counter()
            kw = {} if method == "gt" else {k: v for k, v in params.items() if k in _names(method)}
            _, p2p = match(M, N, BM, BN, method, corr=corr, landmarks=lm, descriptors=desc, alt=alt, **kw)
            yield dict(basis=kind, method=method, **_errors(M, p2p, corr, sym), seconds=time.perf_counter() - t)


def _names(method):
    from pcgau import registry

    return {p.name for p in registry.method(method).params}


def pyfm(shapes, ds, a, b, seed, params, first, methods=None):
    """The quick-start pipeline of pyFM on the same pair: its fit, then its ZoomOut."""
    (M, _), (N, _) = shapes.get(ds, a), shapes.get(ds, b)
    corr, sym = ground_truths(shapes.data, ds, a, b, M, N)
    lm = landmarks(M, corr, seed, ds=ds, data=shapes.data)
    t = time.perf_counter()
    for method, p2p in pyfm_maps(shapes.data, ds, a, b, lm).items():
        yield dict(basis="pyfm", method=method, **_errors(M, p2p, corr, sym), seconds=time.perf_counter() - t)


def pyfm_maps(data, ds, a, b, lm):
    """The maps of pyFM's quick start on the meshes ``a``, ``b`` of ``ds`` with the landmark pairs
    ``lm`` (or none): ``{"fit": after its fit, "zoomout": after its ZoomOut}``, each (n_b,) into ``a``."""
    import warnings

    from pyFM.functional import FunctionalMapping
    from pyFM.mesh import TriMesh

    meshes = [TriMesh.load(os.path.join(data, ds, f"{s}.off"), area_normalize=True, center=True) for s in (a, b)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model = FunctionalMapping(*meshes)
        model.preprocess(descr_type="WKS", subsample_step=2, **({"landmarks": np.stack(lm, 1)} if len(lm) else {}))
        model.fit(K=30, w_descr=1e0, w_lap=1e-1, w_dcomm=1e0, w_orient=1e0)
        return {"fit": model.get_p2p(), "zoomout": model.get_p2p(model.zoomout_refine(nit=16, step=5))}


def run(args):
    from pcgau.pipeline import BASIS_PRESETS, PRESETS

    params = dict(PRESETS[args.preset]) if args.preset else {}
    params.update(json.loads(args.params))
    done = set()
    if os.path.exists(args.out):
        with open(args.out) as fh:
            done = {(r["ds"], r["a"], r["b"], r["seed"]) for r in map(json.loads, fh)}
    base = BASIS_PRESETS[args.preset] if args.preset else {}  # the preset's PC-GAU, unless given
    geodesics, sigma = args.geodesics or base.get("geodesics"), args.sigma or base.get("sigma")
    shapes, runner = Shapes(args.data, args.cache, geodesics, sigma), pyfm if args.pyfm else ours
    label = (
        "pyfm" if args.pyfm else (args.preset or "default") + (f" {args.params}" if params and not args.preset else "")
    ) + ("" if args.pyfm or not args.geodesics else f" {args.geodesics}")
    label += "" if args.pyfm or not args.sigma else f" sigma {args.sigma:g}"
    with open(args.out, "a") as out:
        for ds in args.sets:
            for a, b in benchmark_pairs(args.data, ds, limit=args.limit):
                for seed in args.seeds:
                    if (ds, a, b, seed) in done:
                        continue
                    maps = runner(shapes, ds, a, b, seed, params, seed == args.seeds[0], args.methods)
                    rows = [dict(ds=ds, a=a, b=b, seed=seed, setting=label, **r) for r in maps]
                    out.write("".join(json.dumps(r) + "\n" for r in rows))  # a pair and setting whole, or not at all
                    out.flush()
                    print(ds, a, b, seed, " ".join(f"{r['basis']}/{r['method']} {100 * r['age']:.2f}" for r in rows))


def summary(paths):
    """One row per (set, setting, landmarks, method, basis): mean, median and worst AGE x100, up
    to symmetry, mirrored maps, and PC-GAU's MRE against LB with its worst pair."""
    rows = [json.loads(line) for p in paths for line in open(p)]
    groups = collections.defaultdict(dict)
    for r in rows:
        lm = "none" if r["seed"] < 0 else ("reference" if r["seed"] == 0 else "6 fps")
        groups[(r["ds"], r["setting"], lm, r["method"])].setdefault(r["basis"], {})[(r["a"], r["b"], r["seed"])] = r
    head = "set | setting | landmarks | method | basis | maps | mean | median | worst | up to symmetry | mirrored"
    print(f"| {head} | MRE vs LB | worst ratio |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for (ds, setting, lm, method), by_basis in sorted(groups.items()):
        for kind, maps in sorted(by_basis.items()):
            age = np.array([m["age"] for m in maps.values()]) * 100
            up = np.array([min(m["age"], m["sym"]) for m in maps.values()]) * 100
            mirrored = sum(m["sym"] < m["age"] for m in maps.values())
            mre = worst = ""
            if kind != "lb" and "lb" in by_basis:
                both = [c for c in maps if c in by_basis["lb"]]
                ratio = np.array([maps[c]["age"] / by_basis["lb"][c]["age"] for c in both])
                mre, worst = f"{100 * (ratio.mean() - 1):+.1f}%", f"{ratio.max():.2f}"
            stats = f"{age.mean():.2f} | {np.median(age):.2f} | {age.max():.2f} | {up.mean():.2f} | {mirrored}"
            print(f"| {ds} | {setting} | {lm} | {method} | {kind} | {len(age)} | {stats} | {mre} | {worst} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument(
        "--data", default=os.environ.get("PCGAU_DATA", "../shared/data"), help="folder holding faust_r/, tosca_r/"
    )
    ap.add_argument("--sets", nargs="+", default=list(SETS), choices=SETS + tuple(OTHER_SETS),
                    help="faust_r, tosca_r (default), or the other shared sets (their pairs: OTHER_SETS)")  # fmt: skip
    ap.add_argument("--seeds", nargs="+", type=int, default=[-1, 1, 2, 3],
                    help="landmark settings (-1: none; 0: faust, faust_remeshed and cat_lion's own)")  # fmt: skip
    ap.add_argument("--preset", default=None, help="a named parameter set of pcgau.pipeline.PRESETS (paper)")
    ap.add_argument("--params", default="{}", help="method parameters as JSON, on top of the preset")
    ap.add_argument("--geodesics", default=None, choices=("auto", "edges", "heat", "exact"),
                    help="PC-GAU's Gaussians' distances (bases.pcgau.geodesics; default: the library's)")  # fmt: skip
    ap.add_argument("--sigma", type=float, default=None,
                    help="the Gaussians' amplitude (bases.pcgau.sigma; default the library's)")  # fmt: skip
    ap.add_argument("--methods", nargs="+", default=list(METHODS), choices=METHODS,
                    help="the methods of our pipeline to run (default: all three)")  # fmt: skip
    ap.add_argument("--pyfm", action="store_true", help="run pyFM's own pipeline instead of ours")
    ap.add_argument("--limit", type=int, default=0, help="the first N pairs of each set only")
    ap.add_argument("--cache", default=os.path.join("results", "benchmark_cache"), help="per-shape bases")
    ap.add_argument("--out", help="JSON lines to append to")
    ap.add_argument("--summary", nargs="+", metavar="OUT", help="print the tables of these outputs and stop")
    args = ap.parse_args()
    if args.summary:
        return summary(args.summary)
    if not args.out:
        ap.error("--out is required to run")
    run(args)


if __name__ == "__main__":
    main()
