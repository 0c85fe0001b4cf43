"""The paper's figures with matplotlib (Agg backend: no display needed).

Meshes are drawn as shaded triangle collections coloured per vertex value (or per vertex
RGB). Every function takes arrays, writes one PNG and returns the (closed) matplotlib Figure;
the data preparation that averages per-vertex values over shapes sharing a template is in
:func:`template_mean` and :func:`template_to_vertices`.

Every figure draws every basis it is given, in the given order. A basis's label and colour are
looked up in :mod:`pcgau.registry` when the figure is drawn (:func:`basis_label`,
:func:`basis_colors`); a name that is not registered is shown as itself, in the next colour of
matplotlib's cycle. The mesh figures take dicts keyed by label::

    plot_atoms(V, F, {"PC-GAU": Phi_pcgau, "LB": Phi_lb}, [1, 2, 3, 5], "atoms.png")
"""

import math
import os
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import colors as mcolors  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

from . import registry  # noqa: E402

AXES = {"x": 0, "y": 1, "z": 2}


# ----- labels and colours of the bases ------------------------------------------------------

def basis_label(name):
    """The registered label of basis ``name``, or the name itself when it is not registered."""
    return registry.basis(name).label if name in registry.basis_names() else name


def _cycle_fill(keys, known):
    """``known`` (key -> colour or None) completed: a key without a colour gets the next colour
    of matplotlib's cycle that no other key has."""
    taken = {mcolors.to_hex(c) for c in known.values() if c is not None}
    cycle = [c for c in plt.rcParams["axes.prop_cycle"].by_key().get("color", []) if mcolors.to_hex(c) not in taken]
    cycle = cycle or ["0.4"]
    out, i = {}, 0
    for key in dict.fromkeys(keys):
        if known.get(key) is not None:
            out[key] = known[key]
        else:
            out[key] = cycle[i % len(cycle)]
            i += 1
    return out


def basis_colors(names):
    """Colour of each basis name (dict, in the given order): the registry's colour, or, for a
    name that is not registered, the next colour of matplotlib's cycle not already used."""
    registered = registry.basis_names()
    return _cycle_fill(names, {n: registry.basis(n).color if n in registered else None for n in names})


def label_colors(labels, colors=None):
    """Colour of each basis label (dict, in the given order): ``colors[label]`` when given, else
    the colour of the registered basis with that label, else matplotlib's cycle."""
    by_label = {b.label: b.color for b in registry.bases()}
    return _cycle_fill(labels, {lb: (colors or {}).get(lb) or by_label.get(lb) for lb in labels})


def _and(labels):
    """``A``, ``A and B``, ``A, B and C``."""
    labels = list(labels)
    return " and ".join(labels) if len(labels) < 3 else ", ".join(labels[:-1]) + " and " + labels[-1]


# ----- mesh rendering ---------------------------------------------------------------------

def view_frame(V, up="auto"):
    """Coordinates for display (n, 3) with the third column pointing up.

    ``up``: ``x``, ``y``, ``z`` (optionally ``-``-prefixed), or ``auto``: y or z, whichever
    has the larger extent (meshes are usually stored y-up or z-up). The view looks along the
    thinner of the two remaining axes, so the broad side of the shape faces the camera.
    """
    V = np.asarray(V, dtype=np.float64)
    ext = V.max(0) - V.min(0)
    if up == "auto":
        up = "y" if ext[1] >= ext[2] else "z"
    u = AXES[up.lstrip("-")]
    e_up = np.eye(3)[u] * (-1.0 if up.startswith("-") else 1.0)
    depth = min((a for a in range(3) if a != u), key=lambda a: ext[a])
    e_depth = -np.eye(3)[depth]  # the camera sits on the +depth side (FAUST faces +z)
    e_side = np.cross(e_depth, e_up)  # (side, depth, up) is right-handed: no mirror image
    X = V - 0.5 * (V.max(0) + V.min(0))
    return X @ np.column_stack([e_side, e_depth, e_up])


def _shade(P, F):
    n = np.cross(P[F[:, 1]] - P[F[:, 0]], P[F[:, 2]] - P[F[:, 0]])
    n /= np.linalg.norm(n, axis=1, keepdims=True) + 1e-300
    light = np.array([0.3, -0.8, 0.5])
    light /= np.linalg.norm(light)
    return 0.55 + 0.45 * np.abs(n @ light)


def draw_mesh(ax, V, F, values=None, rgb=None, cmap="viridis", vmin=None, vmax=None, norm=None, up="auto", title=None):
    """Draw a mesh on a 3-D axis, coloured by per-vertex ``values`` (NaN: grey) or ``rgb``.

    Returns the ScalarMappable for a colour bar (None with ``rgb``).
    """
    P = view_frame(V, up)
    F = np.asarray(F)
    sm = None
    if rgb is not None:
        fc = np.asarray(rgb, dtype=np.float64)[F].mean(axis=1)
        fc = np.column_stack([fc, np.ones(len(F))])
    else:
        vals = np.asarray(values, dtype=np.float64)[F].mean(axis=1)
        if norm is None:
            finite = vals[np.isfinite(vals)]
            lo = vmin if vmin is not None else (finite.min() if finite.size else 0.0)
            hi = vmax if vmax is not None else (finite.max() if finite.size else 1.0)
            norm = mcolors.Normalize(lo, hi if hi > lo else lo + 1e-12)
        cm = plt.get_cmap(cmap)
        fc = cm(norm(np.where(np.isfinite(vals), vals, norm.vmin)))
        fc[~np.isfinite(vals)] = (0.8, 0.8, 0.8, 1.0)
        sm = plt.cm.ScalarMappable(norm=norm, cmap=cm)
    fc[:, :3] *= _shade(P, F)[:, None]
    # painter's order: far faces first (the camera looks along +y of the display frame)
    order = np.argsort(-P[F].mean(axis=1)[:, 1])
    ax.add_collection3d(Poly3DCollection(P[F[order]], facecolors=fc[order], edgecolors="none", linewidths=0))
    lo, hi = P.min(0), P.max(0)
    ext = np.maximum(hi - lo, 1e-3 * (hi - lo).max())
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(tuple(ext), zoom=1.1)
    ax.view_init(elev=8, azim=-90)
    ax.set_axis_off()
    ax.set_proj_type("ortho")
    if title:
        ax.set_title(title, fontsize=9)
    return sm


def mesh_figure(panels, path, ncols=None, title=None, panel_size=2.6, colorbars=True):
    """Write a grid of mesh panels to ``path``.

    ``panels``: list of dicts with keys ``V``, ``F`` and ``values`` or ``rgb``, and optionally
    ``title``, ``cmap``, ``vmin``, ``vmax``, ``norm``, ``up``, ``label`` (colour bar label),
    or a ``text`` panel; None leaves a cell empty. Returns the Figure.
    """
    ncols = ncols or len(panels)
    nrows = int(np.ceil(len(panels) / ncols))
    aspects = []
    for p in panels:
        if p is not None and "V" in p:
            ext = np.ptp(view_frame(p["V"], p.get("up", "auto")), axis=0)
            aspects.append(ext[2] / max(ext[0], 1e-12))
    aspect = float(np.clip(np.median(aspects), 0.75, 1.8)) if aspects else 1.0
    extra = 0.9 if colorbars else 0.5  # inches for each panel's title and colour bar
    height = (panel_size * aspect + extra) * nrows + (0.7 if title else 0.1)
    fig = plt.figure(figsize=(panel_size * ncols, height))
    for i, p in enumerate(panels):
        if p is None:
            continue
        ax = fig.add_subplot(nrows, ncols, i + 1, projection="3d")
        if p.get("text"):
            ax.set_axis_off()
            ax.text2D(0.5, 0.5, p["text"], ha="center", va="center", transform=ax.transAxes, fontsize=9, wrap=True)
            continue
        sm = draw_mesh(ax, p["V"], p["F"], p.get("values"), p.get("rgb"), p.get("cmap", "viridis"), p.get("vmin"),
                       p.get("vmax"), p.get("norm"), p.get("up", "auto"), p.get("title"))
        if colorbars and sm is not None and p.get("colorbar", True):
            cb = fig.colorbar(sm, ax=ax, orientation="horizontal", shrink=0.7, pad=0.0, fraction=0.05, aspect=25)
            cb.ax.tick_params(labelsize=7)
            cb.ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(4))
    if title:
        fig.suptitle("\n".join(textwrap.wrap(title, int(11 * panel_size * ncols))), fontsize=10)
    fig.subplots_adjust(left=0.01, right=0.97, bottom=0.15 / height, top=1 - (0.75 if title else 0.3) / height,
                        wspace=0.05, hspace=0.3)
    return _save(fig, path)


def _save(fig, path):
    """Write ``fig`` to ``path`` (PNG), close it and return it (its artists stay readable)."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return fig


def coordinate_colors(V):
    """Per-vertex RGB in [0.1, 0.95] from the normalized coordinates (for colour transfer)."""
    V = np.asarray(V, dtype=np.float64)
    X = (V - V.min(0)) / np.maximum(V.max(0) - V.min(0), 1e-300)
    return 0.1 + 0.85 * X


def robust_range(*arrays, lo=2, hi=98):
    """Common (vmin, vmax) of several arrays from percentiles, ignoring NaN."""
    vals = np.concatenate([np.ravel(a)[np.isfinite(np.ravel(a))] for a in arrays if a is not None] or [np.zeros(1)])
    if vals.size == 0:
        return 0.0, 1.0
    a, b = np.percentile(vals, [lo, hi])
    return float(a), float(b if b > a else a + 1e-12)


# ----- the paper's figures ------------------------------------------------------------------

def plot_atoms(V, F, bases, atoms, path, up="auto"):
    """Figure 2: the atoms ``atoms`` of each basis (dict label -> (n, k) Phi), one row each,
    in the dict's order. Returns the Figure."""
    atoms = list(atoms)
    panels = []
    for label, Phi in bases.items():
        for j in atoms:
            if j >= Phi.shape[1]:
                panels.append({"text": f"{label}: atom {j} > k"})
                continue
            f = Phi[:, j]
            m = np.abs(f).max() or 1.0
            panels.append({"V": V, "F": F, "values": f, "cmap": "RdBu_r", "vmin": -m, "vmax": m, "up": up,
                           "title": f"{label} atom {j}", "colorbar": False})
    return mesh_figure(panels, path, ncols=max(len(atoms), 1), title=f"First atoms of {_and(bases)}", panel_size=2.2)


def plot_dirichlet(energies, path, title="Dirichlet energy (frequency) of the atoms", colors=None):
    """Figure 4: Dirichlet energy per atom (dict label -> (k,) energies), one line per basis in
    the dict's order, coloured by :func:`label_colors` (``colors``: dict label -> colour, e.g.
    from the workflow's figure parameters). Returns the Figure."""
    fig, ax = plt.subplots(figsize=(6, 3.6))
    col = label_colors(energies, colors)
    for label, e in energies.items():
        ax.plot(np.arange(len(e)), e, "o-", ms=2.5, lw=1, label=label, color=col[label])
    ax.set_xlabel("atom index")
    ax.set_ylabel("Dirichlet energy")
    ax.set_yscale("symlog", linthresh=1.0)
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


def plot_metric_maps(meshes, metrics, path, title):
    """Per-vertex metric maps, one row per metric and one column per basis (in the dicts' order).

    ``meshes``: (V, F, up) used for every panel, or a dict metric -> (V, F, up);
    ``metrics``: list of (metric label, dict basis label -> (n,) values or None, cmap), each
    row with a common colour range (2nd-98th percentiles). Missing values: a text panel.
    Returns the Figure.
    """
    panels, ncols = [], max(len(m[1]) for m in metrics)
    for label, values, cmap in metrics:
        V, F, up = meshes[label] if isinstance(meshes, dict) else meshes
        present = [v for v in values.values() if v is not None]
        vmin, vmax = robust_range(*present) if present else (0, 1)
        for basis, v in values.items():
            if v is None:
                panels.append({"text": f"{label}\n{basis}: not available"})
            else:
                panels.append({"V": V, "F": F, "values": v, "cmap": cmap, "vmin": vmin, "vmax": vmax, "up": up,
                               "title": f"{label}: {basis} (mean {np.nanmean(v):.3g})", "label": label})
        panels += [None] * (ncols - len(values))
    return mesh_figure(panels, path, ncols=ncols, title=title, panel_size=3.0)


def plot_transfer(source, target, p2p, errors, path, title, up="auto"):
    """Figure 1: a correspondence shown by colour transfer, with its error maps.

    ``source``, ``target``: (V, F); ``p2p``: dict basis label -> (n_N,) map target -> source,
    one column per basis in the dict's order; ``errors``: dict basis label -> (n_N,)
    per-target-vertex error (NaN where unknown) or None, drawn in a second row.
    Returns the Figure.
    """
    VM, FM = source
    VN, FN = target
    col = coordinate_colors(VM)
    labels = list(p2p)
    panels = [{"V": VM, "F": FM, "rgb": col, "title": "source", "up": up}]
    panels += [{"V": VN, "F": FN, "rgb": col[p2p[b]], "title": f"target, {b}", "up": up} for b in labels]
    errs = [e for e in (errors or {}).values() if e is not None]
    if errs:
        vmax = robust_range(*errs, lo=0, hi=99)[1]
        panels.append(None)
        for b in labels:
            e = errors.get(b)
            panels.append({"text": f"{b}: no ground truth"} if e is None else
                          {"V": VN, "F": FN, "values": e, "cmap": "magma_r", "vmin": 0, "vmax": vmax, "up": up,
                           "title": f"error, {b} (AGE {np.nanmean(e):.3g})", "label": "geodesic error"})
    return mesh_figure(panels, path, ncols=len(labels) + 1, title=title, panel_size=2.8)


# ----- sweeps ---------------------------------------------------------------------------------

def same_value(value, reference):
    """Whether a table cell equals a reference parameter value: floats within a relative
    tolerance of 1e-9, bools as bools (``1`` is ``True``), anything else with ``==``; None
    (an empty cell) equals only None."""
    if value is None or reference is None:
        return value is None and reference is None
    if isinstance(reference, bool) or isinstance(value, bool):
        return isinstance(value, (bool, int)) and isinstance(reference, (bool, int)) and bool(value) == bool(reference)
    if isinstance(reference, (int, float)) and isinstance(value, (int, float)):
        return math.isclose(float(value), float(reference), rel_tol=1e-9, abs_tol=0.0)
    return value == reference


def _at(row, params):
    """Whether ``row`` has every parameter of ``params`` at its value (:func:`same_value`)."""
    return all(same_value(row.get(name), value) for name, value in params.items())


def sweep_rows(rows, sweep):
    """The pair rows a sweep figure draws (in their order).

    ``sweep``: ``{"basis": name or None, "param": name, "reference": {basis: {param: value}},
    "k": k}`` (``reference``: every basis's first setting; ``k``: the first k). For a sweep of
    a basis's parameter: that basis's rows with its other parameters at their reference and k
    at the reference k (any value of the swept one), and every other basis's rows at its
    reference setting and the reference k. For k (``basis`` None): every basis's rows at its
    reference setting, any k. Rows of a basis that ``reference`` does not name are left out.
    """
    swept, param, reference = sweep.get("basis"), sweep["param"], sweep["reference"]
    out = []
    for r in rows:
        b = r.get("basis")
        if b not in reference:
            continue
        fixed = {n: v for n, v in reference[b].items() if not (b == swept and n == param)}
        if swept is not None or param != "k":
            fixed["k"] = sweep["k"]
        if _at(r, fixed) and (b != swept or r.get(param) is not None):
            out.append(r)
    return out


# marker and line style of each (dataset, method) line; dash pattern of each horizontal line
_GROUP_MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*")
_GROUP_LINES = ("-", "--", "-.", ":")
_GROUP_DASHES = ((0, (5, 2)), (0, (2, 2)), (0, (6, 2, 1, 2)), (0, (8, 3)), (0, (3, 1, 1, 1, 1, 1)))


def plot_sweep(rows, sweep, path):
    """AGE against one swept parameter: the mean over the pairs, one line per basis, dataset and
    method; colour: the basis's (:func:`basis_colors`), marker and line style: the dataset and
    method.

    ``rows``: :func:`sweep_rows` of the pairs table (rows without an AGE are left out);
    ``sweep``: as for :func:`sweep_rows`. In a sweep of a basis's parameter, every other basis,
    which does not depend on it, is a dashed horizontal line at its mean (at its reference
    setting and the reference k). Bases are drawn in the order of ``sweep["reference"]``.
    Returns the Figure.
    """
    swept, param = sweep.get("basis"), sweep["param"]
    rows = [r for r in rows if r.get("age") is not None and not (isinstance(r["age"], float) and math.isnan(r["age"]))]
    names = [b for b in sweep["reference"] if any(r["basis"] == b for r in rows)]
    names += [b for b in dict.fromkeys(r["basis"] for r in rows) if b not in names]
    col = basis_colors(names)
    groups = sorted({(r["dataset"], r["method"]) for r in rows})
    fig, ax = plt.subplots(figsize=(6.8, 4.2))
    xs_all = []
    for b in names:
        for i, (d, m) in enumerate(groups):
            sel = [r for r in rows if r["dataset"] == d and r["method"] == m and r["basis"] == b]
            if not sel:
                continue
            text = f"{d} {m} {basis_label(b)}"
            if swept is not None and b != swept:
                ax.axhline(np.mean([r["age"] for r in sel]), color=col[b], lw=1.2,
                           ls=_GROUP_DASHES[i % len(_GROUP_DASHES)], label=f"{text} (does not depend on {param})")
                continue
            xs = sorted({_num(r[param]) for r in sel})
            ys = [np.mean([r["age"] for r in sel if _num(r[param]) == x]) for x in xs]
            xs_all += [r[param] for r in sel]
            ax.plot(xs, ys, color=col[b], marker=_GROUP_MARKERS[i % len(_GROUP_MARKERS)],
                    ls=_GROUP_LINES[i % len(_GROUP_LINES)], ms=4, label=text)
    if xs_all and all(isinstance(x, bool) for x in xs_all):
        ax.set_xticks([0, 1], ["false", "true"])
    what = param if swept is None else f"{basis_label(swept)} {param}"
    ax.set_xlabel(what)
    ax.set_ylabel("mean AGE")
    ax.grid(alpha=0.3)
    if groups:
        ax.legend(fontsize=7)
    else:
        ax.text(0.5, 0.5, "no pair with ground truth", ha="center", transform=ax.transAxes)
    ax.set_title(f"Average geodesic error against {what}", fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


# ----- relative error ---------------------------------------------------------------------------

def _setting_text(row, own=True):
    """A basis setting of a comparison row as ``q=1000 sigma=0.05 normalize=true`` (the
    registered parameters present in the row), or its slug, wrapped to fit under a column;
    with ``own`` False, always the slug (the row's parameters are another basis's)."""
    b = row["basis"]
    names = [p.name for p in registry.basis(b).params] if own and b in registry.basis_names() else []
    parts = [f"{n}={_cell(row[n])}" for n in names if row.get(n) is not None]
    return textwrap.fill(" ".join(parts) or str(row.get("setting", b)), 20, break_on_hyphens=False)


def _cell(v):
    """A parameter value as text: ``true``/``false``, ``0.05``, ``1000``."""
    if isinstance(v, bool):
        return "true" if v else "false"
    return f"{v:g}" if isinstance(v, float) else str(v)


def plot_relative_errors(comparisons, path, title, fail_ratio, reference=None):
    """The per-pair relative error of each basis against a reference basis,
    ``RE = (AGE - AGE_ref) / AGE_ref``: one column per method, k, basis and setting (in the
    order of the rows), one point per pair over a box of the quartiles, a diamond at the mean
    over the pairs with ``AGE_ref > 0`` (Table 2's mre), a line at 0 and neutral dashed lines at
    the failure thresholds (the compared basis failed above ``fail_ratio - 1``, the reference
    below ``1 / fail_ratio - 1``). Failed maps are drawn in the failed basis's colour
    (:func:`basis_colors`) and labelled ``source -> target``; an infinite RE
    (AGE_ref = 0 < AGE) is drawn as a triangle at the top of the axis.

    ``comparisons``: :func:`pcgau.tables.pair_comparisons` rows (of one dataset, typically):
    method, k, basis, setting, source, target, age, age_reference, re, failed (None or a basis
    name), the basis's parameters and optionally reference_setting (a column per reference
    setting when there are several); ``reference``: the reference basis's name (default: the
    rows' ``reference``). Returns the Figure.
    """
    comparisons = list(comparisons)
    if reference is None:
        reference = comparisons[0]["reference"] if comparisons else "reference"
    key = lambda r: (r["method"], r["k"], r["basis"], r.get("setting", r["basis"]), r.get("reference_setting"))
    groups = list(dict.fromkeys(key(r) for r in comparisons))
    names = list(dict.fromkeys([g[2] for g in groups] + [reference] + [r["failed"] for r in comparisons if r["failed"]]))
    col = basis_colors(names)
    ref_label = basis_label(reference)
    several_k = len({g[1] for g in groups}) > 1
    several = {b for b in names if len({g[3] for g in groups if g[2] == b}) > 1}
    several_ref = len({g[4] for g in groups}) > 1

    def column_label(g, sel):
        text = f"{g[0]}\n{basis_label(g[2])}"
        if g[2] in several:
            text += f"\n{_setting_text(sel[0])}"
        if several_ref:
            text += f"\nvs {_setting_text(dict(sel[0], basis=reference, setting=g[4]), own=False)}"
        return text + (f"\nk={g[1]}" if several_k else "")

    hi_th, lo_th = fail_ratio - 1.0, 1.0 / fail_ratio - 1.0
    finite = [r["re"] for r in comparisons if np.isfinite(r["re"])]
    top = max(finite + [hi_th]) + 0.15 * (max(finite + [hi_th]) - min(finite + [lo_th]))
    bottom = min(finite + [lo_th]) - 0.08 * (top - min(finite + [lo_th]))
    lines = max([column_label(g, [r for r in comparisons if key(r) == g]).count("\n") - 1 for g in groups] + [0])
    fig, ax = plt.subplots(figsize=(max(4.5, 1.6 * len(groups) + 1.5) + 2.6, 4.4 + 0.15 * lines))
    ax.axhline(0.0, color="0.3", lw=1)
    ax.axhline(hi_th, color="0.45", lw=1, ls="--", label=f"basis failed above:\nAGE > {fail_ratio:g} AGE_ref")
    ax.axhline(lo_th, color="0.45", lw=1, ls=(0, (2, 2)), label=f"reference ({ref_label}) failed below:\nAGE_ref > {fail_ratio:g} AGE")
    ticks, labelled = [], set()
    for i, g in enumerate(groups):
        sel = [r for r in comparisons if key(r) == g]
        vals = [r["re"] for r in sel if np.isfinite(r["re"])]
        if vals:
            ax.boxplot(vals, positions=[i], widths=0.5, whis=(0, 100), showfliers=False, patch_artist=True, manage_ticks=False,
                       boxprops={"facecolor": "0.92", "edgecolor": "0.6"}, medianprops={"color": "0.3"},
                       whiskerprops={"color": "0.6"}, capprops={"color": "0.6"})
        mean = [r["re"] for r in sel if r["age_reference"] > 0]
        if mean:
            ax.plot([i + 0.3], [np.mean(mean)], "D", color="0.2", ms=5, label=None if "mean" in labelled else "mean (Table 2 mre)")
            labelled.add("mean")
        offsets = np.linspace(-0.18, 0.18, len(sel)) if len(sel) > 1 else [0.0]
        n_labels = 0
        for dx, r in zip(offsets, sel):
            y = r["re"] if np.isfinite(r["re"]) else top
            if r["failed"]:
                c = col[r["failed"]]
                ax.plot([i + dx], [y], "^" if not np.isfinite(r["re"]) else "o", ms=8, color=c,
                        mec="black", mew=0.8, zorder=4)
                labelled.add(("failed", r["failed"]))
                txt = f"{r['source']} \u2192 {r['target']}" + ("" if np.isfinite(r["re"]) else " (RE = inf)")
                n_labels += 1  # labels beside the point, away from the column's centre, alternately above and below
                ax.annotate(txt, (i + dx, y), xytext=(6 if dx >= 0 else -6, (-3 if y >= top else 4) if n_labels % 2 else -10),
                            textcoords="offset points", ha="left" if dx >= 0 else "right", fontsize=7, color=c)
            else:
                ax.plot([i + dx], [y], "o", ms=4.5, color="0.15", alpha=0.8, zorder=3)
                labelled.add("pair")
        n_b = sum(r["failed"] == g[2] for r in sel)
        n_ref = sum(r["failed"] == reference for r in sel)
        ticks.append(f"{column_label(g, sel)}\n{len(sel)} pairs\nfailed: {basis_label(g[2])} {n_b}, {ref_label} {n_ref}")
    ax.set_xticks(range(len(groups)), ticks, fontsize=8)
    ax.set_xlim(-0.75, len(groups) - 0.25)
    ax.set_ylim(bottom, top + 0.04 * (top - bottom))
    ax.yaxis.set_major_formatter(matplotlib.ticker.PercentFormatter(xmax=1.0))
    ax.set_ylabel(f"RE = (AGE \u2212 AGE_ref) / AGE_ref\n(ref = {ref_label})")
    ax.grid(axis="y", alpha=0.3)
    if groups:
        from matplotlib.lines import Line2D

        handles = ax.get_legend_handles_labels()
        marks = [("pair", Line2D([], [], ls="", marker="o", ms=4.5, color="0.15"), "pair")]
        marks += [(("failed", b), Line2D([], [], ls="", marker="o", ms=8, color=col[b], mec="black", mew=0.8),
                   f"failed map ({basis_label(b)})") for b in names]
        marks = [(h, t) for k, h, t in marks if k in labelled]
        ax.legend(handles[0] + [h for h, _ in marks], handles[1] + [t for _, t in marks],
                  fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    else:
        ax.set_xticks([])
        ax.text(0.5, 0.5, f"no pair with an AGE for a basis and the reference ({ref_label})", ha="center",
                transform=ax.transAxes)
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


def _num(v):
    """A parameter value as a float on an axis (a bool as 0 or 1)."""
    return float(v) if not isinstance(v, bool) else float(int(v))


def plot_times(records, path):
    """Time per stage: total and mean wall-clock seconds of each rule's jobs.

    ``records``: list of (rule, seconds) from the rules' benchmark files. Returns the Figure.
    """
    by = {}
    for rule, s in records:
        by.setdefault(rule, []).append(float(s))
    rules = sorted(by, key=lambda r: sum(by[r]))
    fig, ax = plt.subplots(figsize=(7, 0.35 * max(len(rules), 3) + 1.2))
    tot = [sum(by[r]) for r in rules]
    ax.barh(rules, tot, color="tab:gray")
    for i, r in enumerate(rules):
        ax.text(tot[i], i, f"  {tot[i]:.1f} s, {len(by[r])} job{'s' if len(by[r]) > 1 else ''}, "
                f"{np.mean(by[r]):.2f} s each", va="center", fontsize=7)
    ax.set_xlabel("total wall-clock seconds (sum over the rule's jobs)")
    ax.set_xlim(0, 1.6 * max(tot) if tot else 1)
    ax.set_title("Time per stage (from the benchmark files)", fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


# ----- averaging over shapes that share a template ---------------------------------------------

def template_mean(values, rows):
    """Mean over shapes (or pairs) of per-vertex values read at template rows.

    ``values``: list of (n_i,) arrays; ``rows``: list of (R,) vertex ids, the vertex of each
    template point on that shape (``arange(n)`` for identity, the .vts rows for vts).
    Returns (R,) float64.
    """
    return np.mean([np.asarray(v, dtype=np.float64)[np.asarray(r)] for v, r in zip(values, rows)], axis=0)


def template_to_vertices(values_R, rows_ref, V_ref):
    """Per-template-point values (R,) shown on a reference mesh: each vertex of the reference
    gets the mean over the template points on it, or, if none is, the value of the nearest
    vertex that has one. Returns (n_ref,) float64."""
    from scipy.spatial import cKDTree

    rows_ref = np.asarray(rows_ref)
    n = V_ref.shape[0]
    s = np.bincount(rows_ref, weights=values_R, minlength=n)
    c = np.bincount(rows_ref, minlength=n)
    out = np.full(n, np.nan)
    hit = c > 0
    out[hit] = s[hit] / c[hit]
    if not hit.all():
        _, j = cKDTree(V_ref[hit]).query(V_ref[~hit])
        out[~hit] = out[hit][j]
    return out


def on_vertices(values, rows, n):
    """Per-point values (R,) at vertex ids ``rows`` of a mesh with ``n`` vertices; NaN elsewhere."""
    out = np.full(n, np.nan)
    out[np.asarray(rows)] = values
    return out
