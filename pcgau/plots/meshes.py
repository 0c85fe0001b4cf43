"""Meshes drawn as shaded triangles coloured per vertex value (or per vertex RGB), and the
figures made of them: the atoms (Figure 2), per-vertex metric maps, the colour transfer of a
correspondence (Figure 1); with the data preparation that averages per-vertex values over shapes
sharing a template (:func:`template_mean`, :func:`template_to_vertices`).

A mesh is projected orthographically (:func:`project`: upright by :func:`view_frame`, seen from
slightly above) and drawn as a 2-D collection of triangles (a point cloud: as point sprites), far
ones first, rasterized in PDF and SVG files (the text and colour bars stay vectors). Each panel's limits are the mesh's
projected extent plus a margin (:data:`MARGIN`), so nothing is clipped; :func:`mesh_figure`
lays the panels out to the inch (:mod:`.layout`), with no empty cell and one labelled colour
bar per row (or per figure).
"""

import numpy as np
from matplotlib import colors as mcolors

from ..geometry.cloud import is_cloud
from .common import _and, _save, draw_faces, draw_points, plt
from .layout import MeshGrid
from .upright import as_direction, upright_axis, view_depth

AXES = {"x": 0, "y": 1, "z": 2}
ELEVATION = 8.0  # degrees: the camera looks slightly down on the mesh
MARGIN = 0.03  # blank space around a mesh in its panel, a fraction of its larger projected extent
METRIC_LABELS = {  # colour bar labels: the quantity drawn and its unit
    "error": "geodesic error on the source (unit-area mesh)",
    "error_mean": "geodesic error on the source (unit-area meshes; mean of the pairs)",
    "dis": "Dis = embedding / geodesic distance (unit-area mesh)",
    "dis_mean": "Dis = embedding / geodesic distance (unit-area meshes; mean of the shapes)",
    "egdc": "EGDC: correlation of embedding and geodesic distances (1 is ideal)",
    "mgd": "MGD: ratio of mean geodesic distances (1 is ideal)",
    "atom": "atom value / its largest |value|",
}


def check_up(up):
    """``up`` if it is ``auto``, an axis (``x``, ``-y``, ...) or a nonzero 3-vector (what ``auto``
    resolves to for a mesh standing askew in its coordinates), else a ValueError."""
    if isinstance(up, str):
        if up != "auto" and (up.lstrip("-") not in AXES or up.count("-") > 1):
            raise ValueError(f"up must be auto, x, y, z, -x, -y or -z, not {up!r}")
        return up
    u = np.asarray(up, dtype=np.float64) if np.ndim(up) == 1 and np.size(up) == 3 else None
    if u is None or not np.isfinite(u).all() or not np.linalg.norm(u) > 0:
        raise ValueError(f"up must be auto, x, y, z, -x, -y or -z (or a nonzero 3-vector), not {up!r}")
    return tuple(float(x) for x in u)


def resolve_view(up, meshes, depth=None):
    """``(up, depth)`` for the meshes ``[(V, F), ...]`` drawn together (one frame for all of
    them): ``up``, or for ``auto`` the direction :func:`pcgau.plots.upright.upright_axis` chooses
    (an axis name, or a 3-vector for meshes standing askew), and ``depth``, or when None the
    direction the camera looks along, :func:`pcgau.plots.upright.view_depth` (an axis name
    ``x``, ``y``, ``z`` or a 3-vector, across up)."""
    meshes = list(meshes)
    up = check_up(up)
    up = upright_axis(meshes) if up == "auto" else up
    if depth is None:
        depth = view_depth(meshes, up)
    bad = ValueError(f"the view's depth axis must be x, y or z other than up ({up}), not {depth!r}")
    if isinstance(depth, str) and depth not in AXES:
        raise bad
    try:
        depth = depth if isinstance(depth, str) else check_up(depth)  # a 3-vector: finite, nonzero
    except ValueError:
        raise bad from None
    if abs(as_direction(depth) @ as_direction(up)) > 0.99:
        raise bad
    return up, depth


def view_frame(V, up="auto", F=None, depth=None):
    """Coordinates for display (n, 3): columns (side, depth, up), centred on the bounding box.

    ``up``: ``x``, ``y``, ``z`` (optionally ``-``-prefixed), a 3-vector, or ``auto``: the
    direction :func:`pcgau.plots.upright.upright_axis` chooses (the figure standing on its feet).
    ``depth``: the axis (or 3-vector) the camera looks along, by default the one across which the
    mesh is thinnest (:func:`pcgau.plots.upright.view_depth`), so that its broad side faces the
    camera (a human from the front, an animal from the side); a 3-vector is made square to up.
    ``auto`` and the default depth need the faces ``F``.
    """
    V = np.asarray(V, dtype=np.float64)
    if (check_up(up) == "auto" or depth is None) and F is None:
        raise ValueError("up='auto' and the default depth need the faces F (pcgau.plots.upright)")
    up, depth = resolve_view(up, [(V, np.asarray(F))] if F is not None else [], depth)
    e_up = as_direction(up)
    e_depth = as_direction(depth)
    e_depth = -(e_depth - (e_depth @ e_up) * e_up) / np.linalg.norm(e_depth - (e_depth @ e_up) * e_up)
    e_side = np.cross(e_depth, e_up)  # (side, depth, up) is right-handed: no mirror image
    R = np.column_stack([e_side, e_depth, e_up])  # the camera sits on the +depth side (FAUST faces +z)
    X = V @ R
    return X - 0.5 * (X.max(0) + X.min(0))


def project(V, up="auto", F=None, elevation=ELEVATION, depth=None):
    """The orthographic view of a mesh: ``(xy, distance, P)``, its 2-D screen coordinates (n, 2),
    the distance of each vertex from the camera (n,) (larger: farther) and the display frame
    ``P = view_frame(V, up, F, depth)``; the camera looks along the depth axis, ``elevation``
    degrees down."""
    P = view_frame(V, up, F, depth)
    e = np.radians(elevation)
    xy = np.column_stack([P[:, 0], P[:, 1] * np.sin(e) + P[:, 2] * np.cos(e)])
    return xy, P[:, 1] * np.cos(e) - P[:, 2] * np.sin(e), P


def projected_aspect(V, F, up, depth=None):
    """Height over width of a mesh's panel: its projected extent with the margins."""
    xy = project(V, up, F, depth=depth)[0]
    ext = np.ptp(xy, axis=0)
    pad = 2 * MARGIN * ext.max()
    return float((ext[1] + pad) / max(ext[0] + pad, 1e-12))


def draw_mesh(
    ax, V, F, values=None, rgb=None, cmap="viridis", vmin=None, vmax=None, norm=None, up="auto", title=None, depth=None
):
    """Draw a mesh on a 2-D axis, coloured by per-vertex ``values`` (NaN: grey) or ``rgb``.

    The axis's limits are the projected extent plus :data:`MARGIN` on every side, widened to the
    axis's shape at equal scale (never narrowed: nothing is clipped; place the axis first).
    Returns the ScalarMappable for a colour bar (None with ``rgb``).
    """
    F = np.asarray(F)
    xy, distance, P = project(V, up, F, depth=depth)
    cloud = is_cloud(F)
    at = np.arange(len(V))[:, None] if cloud else F  # what is drawn: the points, or the faces
    sm = None
    if rgb is not None:
        fc = np.asarray(rgb, dtype=np.float64)[at].mean(axis=1)
        fc = np.column_stack([fc, np.ones(len(at))])
    else:
        vals = np.asarray(values, dtype=np.float64)[at].mean(axis=1)
        if norm is None:
            finite = vals[np.isfinite(vals)]
            lo = vmin if vmin is not None else (finite.min() if finite.size else 0.0)
            hi = vmax if vmax is not None else (finite.max() if finite.size else 1.0)
            norm = mcolors.Normalize(lo, hi if hi > lo else lo + 1e-12)
        cm = plt.get_cmap(cmap)
        fc = cm(norm(np.where(np.isfinite(vals), vals, norm.vmin)))
        fc[~np.isfinite(vals)] = (0.8, 0.8, 0.8, 1.0)
        sm = plt.cm.ScalarMappable(norm=norm, cmap=cm)
    order = np.argsort(-distance[at].mean(axis=1), kind="stable")  # painter's order: far ones first
    if cloud:
        draw_points(ax, xy[order], fc[order])
    else:
        draw_faces(ax, xy, P, F, fc, order)
    _fit(ax, xy)
    ax.set_axis_off()
    if title:
        ax.set_title(title, fontsize=8, pad=2)
    return sm


def _fit(ax, xy):
    """Limits of ``ax``: the extent of the points ``xy`` plus :data:`MARGIN`, the shorter side
    widened (centred) so that x and y have one scale in the axis's box as placed."""
    lo, hi = xy.min(0), xy.max(0)
    pad = MARGIN * (hi - lo).max()
    lo, hi = lo - pad, hi + pad
    box = ax.get_position()
    width, height = ax.figure.get_size_inches() * (box.width, box.height)
    span = hi - lo
    if span[1] / span[0] < height / width:
        span[1] = span[0] * height / width
    else:
        span[0] = span[1] * width / height
    centre = 0.5 * (lo + hi)
    ax.set_xlim(centre[0] - span[0] / 2, centre[0] + span[0] / 2)
    ax.set_ylim(centre[1] - span[1] / 2, centre[1] + span[1] / 2)


def mesh_figure(panels, path, ncols=None, title=None, panel_size=2.6, colorbar="row", dpi=None):
    """Write a grid of mesh panels to ``path`` (a file or a list of files: PNG, PDF, SVG).

    ``panels``, in rows of ``ncols`` cells of ``panel_size**2`` square inches (shaped as the
    meshes' median projected extent): dicts with keys ``V``, ``F`` and ``values`` or ``rgb``,
    and optionally ``title``, ``cmap``, ``vmin``, ``vmax``, ``norm``, ``up``, ``depth``, ``label`` (the
    colour bar's label: the quantity and its unit) and ``rows`` (2: the panel also takes the cell
    below it), or a ``text`` panel; None leaves a cell empty. ``colorbar``: ``"row"``, one colour
    bar at the right of each row with values (its panels share one range: that of its first
    value panel), ``"figure"``, one for the whole figure, or None. Returns the Figure.
    """
    ncols = ncols or len(panels)
    grid = MeshGrid(panels, ncols)
    aspects = [
        projected_aspect(p["V"], p["F"], p.get("up", "auto"), p.get("depth"))
        for p in panels
        if p is not None and "V" in p
    ]
    aspect = float(np.clip(np.median(aspects), 0.4, 2.5)) if aspects else 1.0
    # cells of the same area whatever the shape: a standing human narrower and taller than a wolf
    fig = grid.figure(panel_size / np.sqrt(aspect), panel_size * np.sqrt(aspect), title, colorbar)
    mappables = {}
    for p, ax, row in grid.axes(fig):
        if p.get("text"):
            ax.set_axis_off()
            ax.text(0.5, 0.5, p["text"], ha="center", va="center", transform=ax.transAxes, fontsize=8, wrap=True)
            continue
        sm = draw_mesh(
            ax,
            p["V"],
            p["F"],
            p.get("values"),
            p.get("rgb"),
            p.get("cmap", "viridis"),
            p.get("vmin"),
            p.get("vmax"),
            p.get("norm"),
            p.get("up", "auto"),
            grid.title(p),
            p.get("depth"),
        )
        if colorbar and sm is not None and p.get("colorbar", True):
            mappables.setdefault(row if colorbar == "row" else 0, (sm, p.get("label", "")))
    grid.colorbars(fig, mappables, colorbar)
    return _save(fig, path, dpi, tight=False)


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


def plot_atoms(V, F, bases, atoms, path, up="auto", dpi=None, depth=None):
    """Figure 2: the atoms ``atoms`` of each basis (dict label -> (n, k) Phi), one row each,
    in the dict's order, each atom divided by its largest absolute value (one colour bar for
    all). ``up``, ``depth``: the view (:func:`view_frame`). Returns the Figure."""
    atoms = list(atoms)
    up, depth = resolve_view(up, [(V, F)], depth)
    panels = []
    for label, Phi in bases.items():
        for j in atoms:
            if j >= Phi.shape[1]:
                panels.append({"text": f"{label}: atom {j} > k"})
                continue
            f = Phi[:, j]
            panels.append(
                {
                    "V": V,
                    "F": F,
                    "values": f / (np.abs(f).max() or 1.0),
                    "cmap": "RdBu_r",
                    "vmin": -1.0,
                    "vmax": 1.0,
                    "up": up,
                    "depth": depth,
                    "title": f"{label} atom {j}",
                    "label": METRIC_LABELS["atom"],
                }
            )
    return mesh_figure(
        panels,
        path,
        ncols=max(len(atoms), 1),
        title=f"First atoms of {_and(bases)}",
        panel_size=2.0,
        colorbar="figure",
        dpi=dpi,
    )


def plot_metric_maps(meshes, metrics, path, title, dpi=None):
    """Per-vertex metric maps, one row per metric and one column per basis (in the dicts' order).

    ``meshes``: (V, F, up) or (V, F, up, depth) used for every panel, or a dict metric -> such a
    tuple;
    ``metrics``: list of (metric label, dict basis label -> (n,) values or None, cmap) or
    (metric label, values, cmap, colour bar label: the quantity and its unit), each row with a
    common colour range (2nd-98th percentiles) and one colour bar. Missing values: a text
    panel. ``up`` ``auto`` and the depth (when not given) are resolved once for all the meshes.
    Returns the Figure.
    """
    frames = [meshes] if not isinstance(meshes, dict) else list(meshes.values())
    given = {(f[2], f[3] if len(f) > 3 else None) for f in frames}  # (up, depth) as given
    views = {(up, depth): resolve_view(up, [(f[0], f[1]) for f in frames], depth) for up, depth in given}
    panels, ncols = [], max(len(m[1]) for m in metrics)
    for label, values, cmap, *unit in metrics:
        V, F, *view = meshes[label] if isinstance(meshes, dict) else meshes
        up, depth = views[(view[0], view[1] if len(view) > 1 else None)]
        present = [v for v in values.values() if v is not None]
        vmin, vmax = robust_range(*present) if present else (0, 1)
        for basis, v in values.items():
            if v is None:
                panels.append({"text": f"{label}\n{basis}: not available"})
            else:
                panels.append(
                    {
                        "V": V,
                        "F": F,
                        "values": v,
                        "cmap": cmap,
                        "vmin": vmin,
                        "vmax": vmax,
                        "up": up,
                        "depth": depth,
                        "title": f"{label}: {basis} (mean {np.nanmean(v):.3g})",
                        "label": unit[0] if unit else label,
                    }
                )
        panels += [None] * (ncols - len(values))
    return mesh_figure(panels, path, ncols=ncols, title=title, panel_size=2.6, dpi=dpi)


def plot_transfer(source, target, p2p, errors, path, title, up="auto", dpi=None, depth=None, ages=None):
    """Figure 1: a correspondence shown by colour transfer, with its error maps.

    ``source``, ``target``: (V, F); ``p2p``: dict basis label -> (n_N,) map target -> source,
    one column per basis in the dict's order; ``errors``: dict basis label -> (n_N,)
    per-target-vertex error (NaN where unknown) or None, drawn in a second row under the
    targets (the source then spans both rows), with one colour bar. ``ages``: dict basis label
    -> the map's AGE (the mean over the corresponded points, as the tables give it), printed
    in the error panel's title; without it the title gives the mean over the coloured vertices,
    which differs where a vertex holds several ground-truth points or none (``vts``). The view
    (``up``, ``depth``: :func:`view_frame`) is resolved once for both meshes. Returns the Figure.
    """
    VM, FM = source
    VN, FN = target
    view = dict(zip(("up", "depth"), resolve_view(up, [source, target], depth)))
    col = coordinate_colors(VM)
    labels = list(p2p)
    errs = [e for e in (errors or {}).values() if e is not None]
    panels = [{"V": VM, "F": FM, "rgb": col, "title": "source", "rows": 2 if errs else 1, **view}]
    panels += [{"V": VN, "F": FN, "rgb": col[p2p[b]], "title": f"target, {b}", **view} for b in labels]
    if errs:
        vmax = robust_range(*errs, lo=0, hi=99)[1]
        for b in labels:
            e = errors.get(b)
            panels.append(
                {"text": f"{b}: no ground truth"}
                if e is None
                else {
                    "V": VN,
                    "F": FN,
                    "values": e,
                    "cmap": "magma_r",
                    "vmin": 0,
                    "vmax": vmax,
                    **view,
                    "title": f"error, {b} (AGE {ages[b]:.3g})"
                    if ages and b in ages
                    else f"error, {b} (mean {np.nanmean(e):.3g})",
                    "label": METRIC_LABELS["error"],
                }
            )
    return mesh_figure(panels, path, ncols=len(labels) + 1, title=title, panel_size=2.4, dpi=dpi)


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
