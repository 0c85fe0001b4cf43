"""Meshes drawn as shaded triangle collections coloured per vertex value (or per vertex RGB), and
the figures made of them: the atoms (Figure 2), per-vertex metric maps, the colour transfer of a
correspondence (Figure 1); with the data preparation that averages per-vertex values over shapes
sharing a template (:func:`template_mean`, :func:`template_to_vertices`)."""

import textwrap

import matplotlib.ticker
import numpy as np
from matplotlib import colors as mcolors
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from .common import _and, _save, plt

AXES = {"x": 0, "y": 1, "z": 2}


def view_frame(V, up="auto", ext=None):
    """Coordinates for display (n, 3) with the third column pointing up.

    ``up``: ``x``, ``y``, ``z`` (optionally ``-``-prefixed), or ``auto``: y or z, whichever
    has the larger extent (meshes are usually stored y-up or z-up). The view looks along the
    thinner of the two remaining axes, so the broad side of the shape faces the camera.
    ``ext``: the (3,) extents that choose the axes, default ``V``'s own; give several shapes
    the same (their largest, say) to show them all in one frame.
    """
    V = np.asarray(V, dtype=np.float64)
    ext = V.max(0) - V.min(0) if ext is None else np.asarray(ext, dtype=np.float64)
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
