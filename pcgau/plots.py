"""The paper's figures with matplotlib (Agg backend: no display needed).

Meshes are drawn as shaded triangle collections coloured per vertex value (or per vertex
RGB). Every function takes arrays and writes one PNG; the data preparation that averages
per-vertex values over shapes sharing a template is in :func:`template_mean` and
:func:`template_to_vertices`.

    plot_atoms(V, F, {"PC-GAU": Phi_pcgau, "LB": Phi_lb}, [1, 2, 3, 5], "atoms.png")
"""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import colors as mcolors  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

from . import registry  # noqa: E402

BASIS_LABELS = {b.name: b.label for b in registry.bases()}  # the bases registered at import
BASIS_COLORS = {b.name: b.color for b in registry.bases()}
AXES = {"x": 0, "y": 1, "z": 2}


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
    ``title``, ``cmap``, ``vmin``, ``vmax``, ``norm``, ``up``, ``label`` (colour bar label);
    None leaves a cell empty.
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
        import textwrap

        fig.suptitle("\n".join(textwrap.wrap(title, int(11 * panel_size * ncols))), fontsize=10)
    fig.subplots_adjust(left=0.01, right=0.97, bottom=0.15 / height, top=1 - (0.75 if title else 0.3) / height,
                        wspace=0.05, hspace=0.3)
    _save(fig, path)


def _save(fig, path):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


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
    """Figure 2: the atoms ``atoms`` of each basis (dict label -> (n, k) Phi), one row each."""
    atoms = list(atoms)
    panels = []
    for label, Phi in bases.items():
        for j in atoms:
            if j >= Phi.shape[1]:
                panels.append({"text": f"atom {j} > k"})
                continue
            f = Phi[:, j]
            m = np.abs(f).max() or 1.0
            panels.append({"V": V, "F": F, "values": f, "cmap": "RdBu_r", "vmin": -m, "vmax": m, "up": up,
                           "title": f"{label} atom {j}", "colorbar": False})
    mesh_figure(panels, path, ncols=len(atoms), title="First atoms of PC-GAU and LB", panel_size=2.2)


def plot_dirichlet(energies, path, title="Dirichlet energy (frequency) of the atoms"):
    """Figure 4: Dirichlet energy per atom (dict label -> (k,) energies)."""
    fig, ax = plt.subplots(figsize=(6, 3.6))
    for label, e in energies.items():
        key = {v: k for k, v in BASIS_LABELS.items()}.get(label, label)
        ax.plot(np.arange(len(e)), e, "o-", ms=2.5, lw=1, label=label, color=BASIS_COLORS.get(key))
    ax.set_xlabel("atom index")
    ax.set_ylabel("Dirichlet energy")
    ax.set_yscale("symlog", linthresh=1.0)
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    _save(fig, path)


def plot_metric_maps(meshes, metrics, path, title):
    """Per-vertex metric maps, one row per metric and one column per basis.

    ``meshes``: (V, F, up) used for every panel, or a dict metric -> (V, F, up);
    ``metrics``: list of (metric label, dict basis label -> (n,) values or None, cmap), each
    row with a common colour range (2nd-98th percentiles). Missing values: a text panel.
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
    mesh_figure(panels, path, ncols=ncols, title=title, panel_size=3.0)


def plot_transfer(source, target, p2p, errors, path, title, up="auto"):
    """Figure 1: a correspondence shown by colour transfer, with its error maps.

    ``source``, ``target``: (V, F); ``p2p``: dict basis label -> (n_N,) map target -> source;
    ``errors``: dict basis label -> (n_N,) per-target-vertex error (NaN where unknown) or None.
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
            panels.append({"text": "no ground truth"} if e is None else
                          {"V": VN, "F": FN, "values": e, "cmap": "magma_r", "vmin": 0, "vmax": vmax, "up": up,
                           "title": f"error, {b} (AGE {np.nanmean(e):.3g})", "label": "geodesic error"})
    mesh_figure(panels, path, ncols=len(labels) + 1, title=title, panel_size=2.8)


def plot_sweep(rows, param, path):
    """AGE against one swept parameter: mean over pairs, one line per dataset and method.

    ``rows``: dicts with dataset, method, basis, age and the parameters (pairs.csv rows, the
    other parameters already fixed by the caller). LB, which does not depend on q, sigma or
    normalize, is drawn as a dashed line at its mean.
    """
    rows = [r for r in rows if r.get("age") is not None]
    groups = sorted({(r["dataset"], r["method"]) for r in rows})
    fig, ax = plt.subplots(figsize=(6.4, 4))
    cmap = plt.get_cmap("tab10")
    for i, (d, m) in enumerate(groups):
        color = cmap(i % 10)
        for basis, style in (("pcgau", "o-"), ("lb", "s--")):
            sel = [r for r in rows if r["dataset"] == d and r["method"] == m and r["basis"] == basis]
            if not sel:
                continue
            if basis == "lb" and param != "k":
                ax.axhline(np.mean([r["age"] for r in sel]), color=color, ls="--", lw=1, label=f"{d} {m} LB")
                continue
            xs = sorted({_num(r[param]) for r in sel})
            ys = [np.mean([r["age"] for r in sel if _num(r[param]) == x]) for x in xs]
            ax.plot(xs, ys, style, color=color, ms=4, label=f"{d} {m} {BASIS_LABELS[basis]}")
    ax.set_xlabel(param)
    ax.set_ylabel("mean AGE")
    ax.grid(alpha=0.3)
    if groups:
        ax.legend(fontsize=7)
    else:
        ax.text(0.5, 0.5, "no pair with ground truth", ha="center", transform=ax.transAxes)
    ax.set_title(f"Average geodesic error against {param}", fontsize=10)
    fig.tight_layout()
    _save(fig, path)


def plot_relative_errors(comparisons, path, title, fail_ratio):
    """The per-pair relative error ``RE = (AGE_pcgau - AGE_lb) / AGE_lb``, one column per method
    (and setting): one point per pair over a box of the quartiles, a diamond at the mean over
    the pairs with ``AGE_lb > 0`` (Table 2's mre), a line at 0 and dashed lines at the failure
    thresholds (PC-GAU failed above ``fail_ratio - 1``, LB failed below ``1 / fail_ratio - 1``).
    Failed maps are drawn in their basis's colour and labelled ``source -> target``; an infinite
    RE (AGE_lb = 0 < AGE_pcgau) is drawn as a triangle at the top of the axis.

    ``comparisons``: :func:`pcgau.tables.pair_comparisons` rows (of one dataset, typically).
    """
    groups = []
    for r in comparisons:
        g = (r["method"], r["k"], r["q"], r["sigma"], r["normalize"])
        if g not in groups:
            groups.append(g)
    several = len({g[1:] for g in groups}) > 1
    label = lambda g: g[0] + (f"\nk={g[1]} q={g[2]} s={g[3]:g} n={int(bool(g[4]))}" if several else "")
    hi_th, lo_th = fail_ratio - 1.0, 1.0 / fail_ratio - 1.0
    finite = [r["re"] for r in comparisons if np.isfinite(r["re"])]
    top = max(finite + [hi_th]) + 0.15 * (max(finite + [hi_th]) - min(finite + [lo_th]))
    bottom = min(finite + [lo_th]) - 0.08 * (top - min(finite + [lo_th]))
    fig, ax = plt.subplots(figsize=(max(4.5, 1.6 * len(groups) + 1.5) + 2.6, 4.4))
    ax.axhline(0.0, color="0.3", lw=1)
    ax.axhline(hi_th, color=BASIS_COLORS["pcgau"], lw=1, ls="--",
               label=f"PC-GAU failed above:\nAGE_PC-GAU > {fail_ratio:g} AGE_LB")
    ax.axhline(lo_th, color=BASIS_COLORS["lb"], lw=1, ls="--",
               label=f"LB failed below:\nAGE_LB > {fail_ratio:g} AGE_PC-GAU")
    ticks, labelled = [], set()
    for i, g in enumerate(groups):
        sel = [r for r in comparisons if (r["method"], r["k"], r["q"], r["sigma"], r["normalize"]) == g]
        vals = [r["re"] for r in sel if np.isfinite(r["re"])]
        if vals:
            ax.boxplot(vals, positions=[i], widths=0.5, whis=(0, 100), showfliers=False, patch_artist=True, manage_ticks=False,
                       boxprops={"facecolor": "0.92", "edgecolor": "0.6"}, medianprops={"color": "0.3"},
                       whiskerprops={"color": "0.6"}, capprops={"color": "0.6"})
        mean = [r["re"] for r in sel if r["age_lb"] > 0]
        if mean:
            ax.plot([i + 0.3], [np.mean(mean)], "D", color="0.2", ms=5, label=None if "mean" in labelled else "mean (Table 2 mre)")
            labelled.add("mean")
        offsets = np.linspace(-0.18, 0.18, len(sel)) if len(sel) > 1 else [0.0]
        n_labels = 0
        for dx, r in zip(offsets, sel):
            y = r["re"] if np.isfinite(r["re"]) else top
            if r["failed"]:
                ax.plot([i + dx], [y], "^" if not np.isfinite(r["re"]) else "o", ms=8, color=BASIS_COLORS[r["failed"]],
                        mec="black", mew=0.8, zorder=4)
                labelled.add(r["failed"])
                txt = f"{r['source']} \u2192 {r['target']}" + ("" if np.isfinite(r["re"]) else " (RE = inf)")
                n_labels += 1  # labels beside the point, away from the column's centre, alternately above and below
                ax.annotate(txt, (i + dx, y), xytext=(6 if dx >= 0 else -6, (-3 if y >= top else 4) if n_labels % 2 else -10),
                            textcoords="offset points", ha="left" if dx >= 0 else "right", fontsize=7,
                            color=BASIS_COLORS[r["failed"]])
            else:
                ax.plot([i + dx], [y], "o", ms=4.5, color="0.15", alpha=0.8, zorder=3)
                labelled.add("pair")
        n_pc = sum(r["failed"] == "pcgau" for r in sel)
        n_lb = sum(r["failed"] == "lb" for r in sel)
        ticks.append(f"{label(g)}\n{len(sel)} pairs\nfailed: PC-GAU {n_pc}, LB {n_lb}")
    ax.set_xticks(range(len(groups)), ticks, fontsize=8)
    ax.set_xlim(-0.75, len(groups) - 0.25)
    ax.set_ylim(bottom, top + 0.04 * (top - bottom))
    ax.yaxis.set_major_formatter(matplotlib.ticker.PercentFormatter(xmax=1.0))
    ax.set_ylabel("RE = (AGE_PC-GAU \u2212 AGE_LB) / AGE_LB")
    ax.grid(axis="y", alpha=0.3)
    if groups:
        from matplotlib.lines import Line2D

        handles = ax.get_legend_handles_labels()
        marks = [("pair", Line2D([], [], ls="", marker="o", ms=4.5, color="0.15"), "pair")]
        marks += [(b, Line2D([], [], ls="", marker="o", ms=8, color=BASIS_COLORS[b], mec="black", mew=0.8),
                   f"failed map ({BASIS_LABELS[b]})") for b in ("pcgau", "lb")]
        marks = [(h, t) for key, h, t in marks if key in labelled]
        ax.legend(handles[0] + [h for h, _ in marks], handles[1] + [t for _, t in marks],
                  fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    else:
        ax.set_xticks([])
        ax.text(0.5, 0.5, "no pair with an AGE for both bases", ha="center", transform=ax.transAxes)
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    _save(fig, path)


def _num(v):
    return float(v) if not isinstance(v, bool) else float(int(v))


def plot_times(records, path):
    """Time per stage: total and mean wall-clock seconds of each rule's jobs.

    ``records``: list of (rule, seconds) from the rules' benchmark files.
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
    _save(fig, path)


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
