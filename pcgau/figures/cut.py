"""Atoms at a cut: what of each target's atoms the ground truth cannot carry from the source's
atoms, per atom and by distance to the target's boundary, one line per basis
(:mod:`pcgau.evaluation.span`), over the dataset's first :data:`PAIRS` pairs. On a partial
dataset it shows where a cut changes a basis; on whole shapes, how far each basis's atoms
survive the pose."""

import numpy as np

from ..evaluation.span import BANDS, banded, pair_residuals
from ..io.artifacts import read_basis, read_shape
from ..io.store import read_artifact
from ..registry import Figure, register
from .common import as_list, caption, map_files, shape_file

PAIRS = 20
"""At most this many pairs (the dataset's first) are read."""


def inputs(plan, dataset):
    ds = plan.datasets[dataset]
    pairs = [tuple(p) for p in ds.pairs[:PAIRS]]
    errs = {k: v for k, v in map_files(plan, dataset, pairs).items() if k.startswith("err_")}
    if not (ds.has_gt and errs and pairs):
        return {}
    out = {"sources": [shape_file(plan, dataset, a) for a, _ in pairs]}
    out["targets"] = [shape_file(plan, dataset, t) for _, t in pairs]
    out["gt"] = next(iter(errs.values()))  # any basis's pair metrics: the ground-truth pairs
    for b, st in plan.first_settings().items():
        out[f"src_{b}"] = [plan.basis_file(dataset, a, st.slug) for a, _ in pairs]
        out[f"tgt_{b}"] = [plan.basis_file(dataset, t, st.slug) for _, t in pairs]
    return out


def residuals(inp, f):
    """``(per_atom, bands, bounded)``: each basis label's mean per-atom residual over the pairs
    (the pairs' ``r`` may differ: atom j averages the pairs that have it), its residual per band
    of distance to the boundary, and how many targets have a boundary."""
    from ..geometry.geodesics import boundary_distance

    k = f["k"]
    shapes = {}

    def shape(path):
        if path not in shapes:
            S = read_shape(path)
            shapes[path] = (S, boundary_distance(S.V, S.F))  # inf everywhere on a closed mesh or a cloud
        return shapes[path]

    gts = [read_artifact(p, required=("corr_M", "corr_N"))[0] for p in as_list(inp["gt"])]
    pairs = list(zip(as_list(inp["sources"]), as_list(inp["targets"]), gts))
    per_atom, bands = {}, {}
    for b in f["bases"]:
        rows, dists, res = [], [], []
        for i, (src, tgt, gt) in enumerate(pairs):
            (M, _), (N, dist) = shape(src), shape(tgt)
            PM = read_basis(as_list(inp[f"src_{b['name']}"])[i], k)[0]
            PN = read_basis(as_list(inp[f"tgt_{b['name']}"])[i], k)[0]
            res.append(pair_residuals(M, N, PM, PN, gt["corr_M"], gt["corr_N"], k))
            dists.append(dist)
            rows.append(res[-1].per_atom)
        atom = np.concatenate([np.arange(len(x)) for x in rows])  # atom j of each pair that has it
        per_atom[b["label"]] = np.bincount(atom, np.concatenate(rows)) / np.bincount(atom)
        bands[b["label"]] = banded(dists, res)
    bounded = sum(bool(np.isfinite(shape(t)[1]).any()) for t in set(as_list(inp["targets"])))
    return per_atom, bands, bounded


def draw(inp, out, f):
    from .. import plots

    colors = {b["label"]: b.get("color") for b in f["bases"]}
    if not inp.get("gt"):
        plots.plot_cut({}, {}, BANDS, out, f"Atoms at a cut ({f['dataset']}): no ground truth", dpi=f.get("dpi"))
        return
    per_atom, bands, bounded = residuals(inp, f)
    n = len(as_list(inp["targets"]))
    title = f"What the ground truth cannot carry of the targets' atoms ({f['dataset']}, {n} pairs, k={f['k']})"
    plots.plot_cut(per_atom, bands if bounded else {}, BANDS, out, title, colors=colors, dpi=f.get("dpi"))


register(Figure("cut", "Atoms at a cut", inputs, draw, caption("cut")))
