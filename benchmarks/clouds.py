"""PC-GAU against LB on point clouds, against the same pairs as meshes (docs/pointclouds.md).

For each set (FAUST_r: the first ``--faust`` test pairs; TOSCA_r: the first ``--per-class``
within-class test pairs of each class; faust_remeshed and faust: their 12 ordered pairs; tosca: the
6 ordered wolf pairs and centaur0 to centaur1..5; cat_lion: cat to lion and lion to cat; the
identity and map ground truths of the last three staged as ``.vts`` rows in ``--clouds``,
:func:`stage`), the clouds are written by :func:`pcgau.synthetic.clouds.write_clouds` into
``--clouds`` (a share ``--keep`` of each mesh's vertices, ``--noise`` in mean edge lengths, the
``.vts`` ground truth carried over), then every pair runs as meshes and as clouds: PC-GAU and LB,
GT, NO17 and ZoomOut through :func:`pcgau.pipeline.match` with the library's defaults and 6
landmarks by farthest point sampling (the workflow's ``{fps: 6, seed: 1}``). ``--geodesics`` are
PC-GAU's Gaussians' distances, ``--evaluation-geodesics`` the AGE's (both ``edges`` by default: a
cloud's k-nearest-neighbour graph, a mesh's edges; ``heat``: the heat method on either), at unit
area; ``--cloud-neighbours`` the k of a cloud's graph for the Gaussians (the AGE's stays 10). One
JSON line per map is appended to ``--out``; a rerun skips the pairs it holds.
``--summary`` prints the table.

    python benchmarks/clouds.py --clouds ~/clouds --sets faust_r --out runs/clouds_faust.jsonl
    python benchmarks/clouds.py --clouds ~/clouds --sets faust_r --geodesics heat --out runs/clouds_faust_heat.jsonl
    python benchmarks/clouds.py --clouds ~/clouds --sets faust tosca cat_lion --methods gt --geodesics auto \
        --sigma 0.03 --out runs/clouds_identity_map.jsonl
    python benchmarks/clouds.py --summary runs/clouds_faust.jsonl runs/clouds_faust_heat.jsonl
"""

import argparse
import collections
import glob
import json
import os
import warnings

import numpy as np
from standard import release_pairs  # benchmarks/standard.py, beside this script

SETS = ("faust_r", "tosca_r", "faust_remeshed", "faust", "tosca", "cat_lion")  # the last four: no pair list
STAGED = ("faust", "tosca", "cat_lion")  # identity / map ground truth, staged as .vts rows (:func:`stage`)
METHODS = ("gt", "no17", "zoomout")
METHODS_GEO = ("auto", "edges", "heat")  # exact needs triangles; auto: heat on a mesh, edges on a cloud


def run_pair(folder, ext, a, b, methods, geodesics="edges", evaluation="edges", sigma=None, neighbours=None):
    """Every (basis, method) map of the pair ``a``, ``b`` of ``folder`` (files ``NAME.<ext>`` with
    ``NAME.vts``), PC-GAU's Gaussians from the ``geodesics`` backend (of amplitude ``sigma``, on a
    cloud's graph of ``neighbours`` neighbours; None: the library's), the AGE from
    ``evaluation``'s: one record each."""
    from pcgau.geometry.correspondence import Correspondence, landmark_pairs
    from pcgau.geometry.shape import load_shape
    from pcgau.matching.descriptors import no17_descriptors
    from pcgau.pipeline import basis, evaluate, match

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the self-contacts of some FAUST_r meshes (docs/pointclouds.md)
        M, N = (load_shape(os.path.join(folder, f"{s}.{ext}")) for s in (a, b))
    vts = [os.path.join(folder, f"{s}.vts") for s in (a, b)]
    corr = Correspondence.from_vts(*vts, M.n_file, N.n_file).on(M, N)
    lm = landmark_pairs({"fps": 6, "seed": 1}, corr, M)
    desc = no17_descriptors(M.lb(200), N.lb(200), M.mass, *lm) if set(methods) - {"gt"} else None
    gaussians = {} if sigma is None else {"sigma": sigma}  # PC-GAU's parameters beside the defaults
    if neighbours is not None:
        gaussians["cloud_neighbours"] = neighbours  # a mesh ignores it
    bases = (basis(M, geodesics=geodesics, **gaussians), basis(N, geodesics=geodesics, **gaussians))
    for kind, (BM, BN) in (("pcgau", bases), ("lb", (M.lb(60)[1], N.lb(60)[1]))):
        for method in methods:
            _, p2p = match(M, N, BM, BN, method, corr=corr, landmarks=lm, descriptors=desc)
            age = float(evaluate(M, p2p, corr, geodesics=evaluation)[1])
            yield dict(basis=kind, method=method, age=age, n=M.n, geodesics=geodesics, evaluation=evaluation,
                       **({} if sigma is None else {"sigma": sigma}),
                       **({} if neighbours is None or ext == "off" else {"cloud_neighbours": neighbours}))  # fmt: skip


def stage(src, dst, ds):
    """The meshes of ``src`` linked into ``dst`` with their ground truth as ``.vts`` rows, for
    :func:`write_clouds` and :func:`run_pair`: identity (faust, tosca) row r is vertex r of every
    shape; cat_lion's map, lion row r is vertex r and cat row r is ``lion2cat[r]``."""
    from pcgau.geometry.correspondence import read_map
    from pcgau.geometry.load import load_mesh
    from pcgau.synthetic.clouds import write_vts

    os.makedirs(dst, exist_ok=True)
    if ds == "cat_lion":
        lion2cat = read_map(os.path.join(src, "lion2cat"))
        rows = {"cat-00": lion2cat, "lion-00": np.arange(len(lion2cat))}
    else:
        meshes = sorted(glob.glob(os.path.join(src, "*.off")))
        rows = {os.path.basename(m)[:-4]: np.arange(len(load_mesh(m, warn=False)[0])) for m in meshes}
    for name, ids in rows.items():
        os.symlink(os.path.abspath(os.path.join(src, name + ".off")), os.path.join(dst, name + ".off"))
        write_vts(os.path.join(dst, name + ".vts"), ids)


def set_pairs(src, ds, faust, per_class):
    """The release's pairs (:func:`standard.release_pairs`), or every ordered pair of the meshes
    with a ``.vts`` of a set without a pair list (faust_remeshed, faust, cat_lion; tosca: within a
    class, :func:`_tosca_pair`)."""
    if os.path.isfile(os.path.join(src, "test_pairs.txt")):
        return release_pairs(src, ds, faust, per_class)
    names = sorted(os.path.basename(p)[: -len(".vts")] for p in glob.glob(os.path.join(src, "*.vts")))
    names = [n for n in names if not n.endswith(".sym") and os.path.isfile(os.path.join(src, n + ".off"))]
    return [(a, b) for a in names for b in names if a != b and (ds != "tosca" or _tosca_pair(a, b))]


def _tosca_pair(a, b):
    """A TOSCA pair within a class: every ordered wolf pair; of the centaurs (15768 vertices) only
    centaur0 to the five others."""
    cls = a.rstrip("0123456789")
    return cls == b.rstrip("0123456789") and (cls == "wolf" or a == "centaur0")


def run(args):
    from pcgau.synthetic.clouds import write_clouds

    done = set()
    if os.path.exists(args.out):
        with open(args.out) as fh:
            done = {(r["ds"], r["form"], r["a"], r["b"]) for r in map(json.loads, fh)}  # one setting a file
    with open(args.out, "a") as out:
        for ds in args.sets:
            src = os.path.join(args.data, ds)
            if ds in STAGED:
                src, data = os.path.join(args.clouds, f"{ds}_gt"), src
                if not os.path.isdir(src):
                    stage(data, src, ds)
            dst = os.path.join(args.clouds, f"{ds}_keep{args.keep:g}_noise{args.noise:g}")
            if not os.path.isdir(dst):
                write_clouds(src, dst, args.keep, args.noise, args.seed)
            for a, b in set_pairs(src, ds, args.faust, args.per_class):
                for form, folder, ext in (("mesh", src, "off"), ("cloud", dst, "xyz")):
                    if form not in args.forms or (ds, form, a, b) in done:
                        continue
                    pairs = run_pair(folder, ext, a, b, args.methods, args.geodesics, args.evaluation_geodesics,
                                     args.sigma, args.cloud_neighbours)  # fmt: skip
                    rows = [dict(ds=ds, form=form, a=a, b=b, keep=args.keep, noise=args.noise, **r) for r in pairs]
                    out.write("".join(json.dumps(r) + "\n" for r in rows))
                    out.flush()
                    print(ds, form, a, b, " ".join(f"{r['basis']}/{r['method']} {1e3 * r['age']:.2f}" for r in rows))


def summary(paths):
    """One row per (set, cloud setting, method, basis): mean, median, worst AGE (x 1e-3) as meshes
    and as clouds over the pairs both have, the clouds' mean over the meshes', and PC-GAU's MRE
    against LB on each. The mesh rows of every file serve every cloud setting of the same
    geodesics (the Gaussians' / the AGE's: ``edges/edges`` in a record without them)."""
    rows = [json.loads(line) for p in paths for line in open(p)]
    age = collections.defaultdict(dict)
    for r in rows:
        geo = f"{r.get('geodesics', 'edges')}/{r.get('evaluation', 'edges')}"
        geo += f" sigma {r['sigma']:g}" if "sigma" in r else ""
        nb = f"neighbours {r['cloud_neighbours']}, " if "cloud_neighbours" in r else ""
        setting = f"mesh {geo}" if r["form"] == "mesh" else f"keep {r['keep']:g}, noise {r['noise']:g}, {nb}{geo}"
        age[(r["ds"], r["method"], r["basis"], setting)][(r["a"], r["b"])] = 1e3 * r["age"]
    print("| set | cloud | method | basis | pairs | mesh mean | median | worst | cloud mean | median | worst "
          "| cloud / mesh | cloud MRE vs LB | mesh MRE vs LB |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    order = lambda k: (k[0], k[3], METHODS.index(k[1]), k[2] != "pcgau")  # noqa: E731
    for ds, method, kind, setting in sorted((k for k in age if not k[3].startswith("mesh")), key=order):
        mesh, cloud = age.get((ds, method, kind, _mesh_of(setting)), {}), age[(ds, method, kind, setting)]
        both = sorted(set(mesh) & set(cloud))
        if both:
            print(_summary_row(age, ds, setting, method, kind, both))


def _mesh_of(setting):
    """The mesh setting a cloud ``setting`` is compared with: the one of its geodesics."""
    return f"mesh {setting.rsplit(', ', 1)[1]}"


def _summary_row(age, ds, setting, method, kind, both):
    m = np.array([age[(ds, method, kind, _mesh_of(setting))][p] for p in both])
    c = np.array([age[(ds, method, kind, setting)][p] for p in both])
    mre = []
    for form, own in ((setting, c), (_mesh_of(setting), m)):
        ref = age.get((ds, method, "lb", form), {})
        ok = kind != "lb" and all(p in ref for p in both)
        mre.append(f"{100 * (np.mean(own / np.array([ref[p] for p in both])) - 1):+.1f}%" if ok else "")
    stats = lambda x: f"{x.mean():.2f} | {np.median(x):.2f} | {x.max():.2f}"  # noqa: E731
    return (f"| {ds} | {setting} | {method} | {kind} | {len(both)} | {stats(m)} | {stats(c)} "
            f"| {c.mean() / m.mean():.2f} | {mre[0]} | {mre[1]} |")  # fmt: skip


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    data = os.environ.get("PCGAU_DATA", "../shared/data")
    ap.add_argument("--data", default=data, help="holds the sets' folders")
    ap.add_argument("--clouds", help="the folder the clouds are written into (outside the repository)")
    ap.add_argument("--sets", nargs="+", default=list(SETS), choices=SETS)
    ap.add_argument("--methods", nargs="+", default=list(METHODS), choices=METHODS)
    ap.add_argument("--forms", nargs="+", default=["mesh", "cloud"], choices=["mesh", "cloud"])
    ap.add_argument("--faust", type=int, default=10, help="FAUST_r's first N test pairs")
    ap.add_argument("--per-class", type=int, default=2, help="TOSCA_r's first N test pairs of each class")
    ap.add_argument("--keep", type=float, default=1.0, help="share of each mesh's vertices in its cloud")
    ap.add_argument("--noise", type=float, default=0.0, help="noise in mean edge lengths")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--geodesics", default="edges", choices=METHODS_GEO, help="PC-GAU's Gaussians' distances")
    ap.add_argument("--sigma", type=float, default=None, help="the Gaussians' amplitude (default: the library's)")
    ap.add_argument(
        "--cloud-neighbours",
        type=int,
        default=None,
        help="k of a cloud's neighbour graph for PC-GAU's Gaussians (default: the library's, 10)",
    )
    ap.add_argument("--evaluation-geodesics", default="edges", choices=METHODS_GEO[1:], help="the AGE's distances")
    ap.add_argument("--out", help="JSON lines to append to")
    ap.add_argument("--summary", nargs="+", metavar="OUT", help="print the table of these outputs and stop")
    args = ap.parse_args()
    if args.summary:
        return summary(args.summary)
    if not (args.out and args.clouds):
        ap.error("--out and --clouds are required to run")
    run(args)


if __name__ == "__main__":
    main()
