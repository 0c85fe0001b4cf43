"""PC-GAU built from edge, heat-method or exact geodesics, against LB: AGE with GT, NO17, ZoomOut.

    python benchmarks/basis_geodesics.py                          # the three sets, every backend
    python benchmarks/basis_geodesics.py --sets remeshed --backends edges,heat
    python benchmarks/basis_geodesics.py --cache bgeo-cache        # bases and AGEs kept: resumes
    python benchmarks/basis_geodesics.py --cache bgeo-cache --cached-only   # the table of what it holds

Sets: the 4 remeshed FAUST pairs of ``benchmarks/zoomout_diagnostics.py`` (the paper's 6
landmark rows); FAUST_r: every pair (one direction) of 5 test shapes drawn with ``--seed``;
TOSCA_r: per class 2 shapes drawn with ``--seed``, both directions (one direction of every
class first). On FAUST_r and TOSCA_r the 6 landmarks are ``.vts`` rows picked by Euclidean
farthest point sampling on the source's corresponded vertices, from a row drawn with
``--seed``. PC-GAU has the paper's parameters (q=1000, sigma=0.05, normalized, k=60) and the
``geodesics`` backend; NO17 and ZoomOut the library's defaults, one set of NO17 descriptors per
pair for every basis. The AGE (x1e-3, unit area) is evaluated with ``--evaluation`` geodesics
(edges: the paper's and the default). Prints Markdown: per set the mean AGE per basis and
method, the mean relative error against LB, the pairs where PC-GAU's error exceeds 1.5 x LB's,
and the mean basis build time.
"""

import argparse
import itertools
import json
import time
import warnings
from pathlib import Path

import numpy as np
from procs import data_dir  # the real meshes (PCGAU_DATA), as every benchmark finds them

from pcgau import pipeline
from pcgau.geometry.correspondence import Correspondence
from pcgau.geometry.sampling import fps_euclidean
from pcgau.geometry.shape import load_shape
from pcgau.matching.descriptors import no17_descriptors

REMESHED = [("tr_reg_007", "tr_reg_020"), ("tr_reg_000", "tr_reg_007"), ("tr_reg_020", "tr_reg_023")]
REMESHED += [("tr_reg_000", "tr_reg_023")]
LANDMARK_ROWS = [400, 1200, 2000, 2800, 3600, 4400]
METHODS = ("gt", "no17", "zoomout")


def pairs_of(name, seed):
    """``(folder, [(source, target)], landmark spec)`` of a set."""
    rng = np.random.default_rng(seed)
    if name == "remeshed":
        return "faust_remeshed", REMESHED, "rows"
    if name == "faust_r":
        shapes = sorted(str(s) for s in rng.choice([f"tr_reg_{i:03d}" for i in range(80, 100)], 5, replace=False))
        return "faust_r", list(itertools.combinations(shapes, 2)), "fps"
    names = sorted(p.stem for p in (data_dir() / "tosca_r").glob("*.off"))
    classes = sorted({n.rstrip("0123456789") for n in names})
    out = []
    for c in classes:
        a, b = rng.choice([n for n in names if n.rstrip("0123456789") == c], 2, replace=False)
        out += [(str(a), str(b))]
    return "tosca_r", out + [(b, a) for a, b in out], "fps"


def landmarks(spec, corr, M, seed):
    if spec == "rows":
        return corr.landmarks(LANDMARK_ROWS)
    start = int(np.random.default_rng(seed).integers(len(corr.corr_M)))
    rows = fps_euclidean(M.V[corr.corr_M], 6, start=start)
    return corr.corr_M[rows], corr.corr_N[rows]


def settings(backends):
    return [(f"pcgau_{g}", "pcgau", {"geodesics": g}) for g in backends] + [("lb", "lb", {})]


def cached_basis(cache, folder, S, name, kind, params):
    """The basis (n, 60) and its build time, from the cache when there."""
    path = cache / folder / f"{S.name}_{name}.npz" if cache else None
    if path is not None and path.exists():
        d = np.load(path)
        return d["Phi"], float(d["seconds"])
    t = time.perf_counter()
    Phi = pipeline.basis(S, kind, **params)
    seconds = time.perf_counter() - t
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        np.savez(path, Phi=Phi, seconds=seconds)
    return Phi, seconds


def result_file(args, folder, a, b):
    return args.cache / folder / f"{a}__{b}_{args.evaluation}.json" if args.cache else None


def run_set(name, args):
    folder, pairs, spec = pairs_of(name, args.seed)
    root = data_dir() / folder
    if args.cached_only:
        pairs = [(a, b) for a, b in pairs if result_file(args, folder, a, b).exists()]
    if args.cached_only:
        return (
            pairs,
            {p: json.loads(result_file(args, folder, *p).read_text()) for p in pairs},
            cached_times(args, folder, pairs),
        )
    shapes, bases, times = {}, {}, {}
    for s in sorted({s for p in pairs for s in p}):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # remeshed tr_reg_007 has a self-contact: accepted
            S = shapes[s] = load_shape(root / f"{s}.off")
        for setting, kind, params in settings(args.backends):
            bases[s, setting], t = cached_basis(args.cache, folder, S, setting, kind, params)
            times.setdefault(setting, []).append(t)
    ages = {}
    for a, b in pairs:
        ages[a, b] = pair_ages(shapes, bases, a, b, root, spec, args, folder)
        print(f"  {name} {a}->{b}: " + json.dumps(ages[a, b]), flush=True)
    return pairs, ages, times


def cached_times(args, folder, pairs):
    """{setting: [build seconds]} of the cached bases of the shapes of ``pairs``."""
    times = {}
    for s in sorted({s for p in pairs for s in p}):
        for setting, _, _ in settings(args.backends):
            path = args.cache / folder / f"{s}_{setting}.npz"
            if path.exists():
                times.setdefault(setting, []).append(float(np.load(path)["seconds"]))
    return times


def pair_ages(shapes, bases, a, b, root, spec, args, folder):
    """{setting: {method: AGE}} of one pair (cached as JSON beside the bases)."""
    path = result_file(args, folder, a, b)
    if path is not None and path.exists():
        done = json.loads(path.read_text())
        if all(s in done for s, _, _ in settings(args.backends)):
            return done
    M, N = shapes[a], shapes[b]
    corr = Correspondence.from_vts(root / f"{a}.vts", root / f"{b}.vts", M.n, N.n)
    lm = landmarks(spec, corr, M, args.seed)
    desc = no17_descriptors(M.lb(200), N.lb(200), M.mass, *lm)
    out = {}
    for setting, _, _ in settings(args.backends):
        PM, PN = bases[a, setting], bases[b, setting]
        out[setting] = {}
        for method in METHODS:
            _, p2p = pipeline.match(M, N, PM, PN, method, corr, lm, descriptors=desc, **pipeline.PRESETS["paper"])
            out[setting][method] = 1e3 * pipeline.evaluate(M, p2p, corr, geodesics=args.evaluation)[1]
    if path is not None:
        path.write_text(json.dumps(out))
    return out


def report(name, pairs, ages, times, backends):
    print(f"\n### {name}: {len(pairs)} pairs\n")
    print("| basis | GT | NO17 | ZoomOut | MRE GT | MRE NO17 | MRE ZoomOut | > 1.5 x LB | build (s) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for setting, _, _ in settings(backends):
        x = np.array([[ages[p][setting][m] for m in METHODS] for p in pairs])
        lb = np.array([[ages[p]["lb"][m] for m in METHODS] for p in pairs])
        mre = ((x - lb) / lb).mean(axis=0)
        worse = int((x > 1.5 * lb).sum())
        cells = [f"{v:.2f}" for v in x.mean(axis=0)] + [f"{v:+.3f}" for v in mre]
        build = f"{np.mean(times[setting]):.1f}" if times.get(setting) else "-"
        print(f"| {setting} | " + " | ".join(cells) + f" | {worse} | {build} |")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], epilog=__doc__.split("\n\n", 2)[2])
    p.add_argument("--sets", default="remeshed,faust_r,tosca_r", help="remeshed, faust_r, tosca_r (default: all)")
    p.add_argument("--backends", default="edges,heat,exact", help="PC-GAU's geodesics (default: edges,heat,exact)")
    p.add_argument("--evaluation", default="edges", choices=("edges", "heat", "exact"), help="the AGE's geodesics")
    p.add_argument("--seed", type=int, default=0, help="the shapes and landmarks drawn (default: 0)")
    p.add_argument("--cache", type=Path, default=None, help="folder keeping bases and AGEs (a rerun resumes)")
    p.add_argument("--cached-only", action="store_true", help="report only the pairs the cache holds")
    args = p.parse_args(argv)
    if args.cached_only and args.cache is None:
        p.error("--cached-only needs --cache")
    args.backends = args.backends.split(",")
    for name in args.sets.split(","):
        pairs, ages, times = run_set(name, args)
        if pairs:
            report(name, pairs, ages, times, args.backends)


if __name__ == "__main__":
    main()
