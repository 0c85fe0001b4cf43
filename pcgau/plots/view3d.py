"""An interactive 3D view of the maps of a dataset: one self-contained HTML file.

The page draws, for the pair and the method chosen in its selectors, the source coloured by its
normalized coordinates (:func:`~pcgau.plots.meshes.coordinate_colors`), the target coloured
through each basis's point-wise map (every target vertex takes the colour of its matched source
vertex), and, with ground truth, each map's geodesic error on the target: Figure 1's panels, for
every pair and method, with the cameras of all panels linked (turn one, all turn). A failed map
(the caller's ``failed`` tags) is tagged in its panels' titles and in the method selector, for
the pair shown. A browser keeps 16 WebGL
contexts, one per panel: with more than 7 bases, one row of targets shows either the maps or
their errors (a selector on the page), and more than 14 bases do not fit.

The WebGL part is plotly's (``plotly.offline.get_plotlyjs()``, inlined, so the file works
offline). Each mesh is sent once, whatever the number of pairs and methods; each pair sends
only its maps and errors, each once; the arrays are little-endian base64 (float32 coordinates
and errors, the narrowest unsigned integers that hold the indices), decoded by the page. The
page keeps what it shows in ``window.view3dState`` (``pair``, ``method``)::

    html = view3d_html({"a": (VA, FA), "b": (VB, FB)},
                       [{"source": "a", "target": "b", "methods": {
                           "GT": {"maps": {"PC-GAU": gt_pc, "LB": gt_lb}, "errors": {"PC-GAU": e1, "LB": e2}},
                           "NO17": {"maps": {"PC-GAU": no_pc, "LB": no_lb},
                                    "failed": {"PC-GAU": "FAILED (2.4x LB)"}}}}])

A pair given with ``maps`` (``errors``, ``age``, ``failed``) at its top is one method without a
name (no method selector).
"""

import base64
import html
import json
import os

import numpy as np

from .meshes import coordinate_colors, resolve_view, view_frame
from .view3d_page import PAGE, SCRIPT

ERROR_CMAP = "magma_r"  # Figure 1's error colour map: darker is worse
NAN_COLOR = "#cccccc"  # vertices without ground truth


def _b64(a, dtype):
    return base64.b64encode(np.ascontiguousarray(a, dtype=dtype).tobytes()).decode("ascii")


def _index_dtype(n):
    """The narrowest little-endian unsigned type for indices below ``n``."""
    return "<u2" if n <= 1 << 16 else "<u4"


def _encoded_indices(a, n):
    dt = _index_dtype(n)
    return {"dtype": dt[1:], "data": _b64(a, dt)}


def _lut(cmap, size=256):
    from matplotlib import colormaps
    from matplotlib import colors as mcolors

    cm = colormaps[cmap]
    return [mcolors.to_hex(cm(x)) for x in np.linspace(0.0, 1.0, size)]


def _check_mesh(name, mesh):
    V, F = (np.asarray(a) for a in mesh)
    if V.ndim != 2 or V.shape[1] != 3 or len(V) == 0:
        raise ValueError(f"shape {name!r}: V must be (n, 3), got {V.shape}")
    if F.ndim != 2 or F.shape[1] != 3 or not np.issubdtype(F.dtype, np.integer):
        raise ValueError(f"shape {name!r}: F must be (m, 3) integers, got {F.shape} {F.dtype}")
    if len(F) and (F.min() < 0 or F.max() >= len(V)):  # no faces: a point cloud, drawn as markers
        raise ValueError(f"shape {name!r}: F indexes vertices outside 0..{len(V) - 1}")
    return V, F


def _methods_of(pair):
    """A pair's maps by method: its ``methods``, or, given flat (``maps``, ``errors``, ``age``,
    ``failed`` at the top), one method without a name."""
    if "methods" in pair:
        return dict(pair["methods"] or {})
    return {"": {key: pair[key] for key in ("maps", "errors", "age", "failed") if key in pair}}


def _check_maps(where, maps, n_source, n_target):
    for label, p2p in maps.items():
        p2p = np.asarray(p2p)
        ok = p2p.shape == (n_target,) and np.issubdtype(p2p.dtype, np.integer)
        if not ok or p2p.min() < 0 or p2p.max() >= n_source:
            raise ValueError(
                f"{where}, {label}: the map must hold one source vertex (0..{n_source - 1}) "
                f"per target vertex ({n_target})"
            )
        maps[label] = p2p
    return maps


def _check_errors(where, errors, maps, n_target):
    if errors is None:
        return None
    errors = dict(errors)
    for label, e in errors.items():
        if label not in maps:
            raise ValueError(f"{where}: errors of {label!r}, which has no map")
        if e is not None:
            errors[label] = np.asarray(e, dtype=np.float64)
            if errors[label].shape != (n_target,):
                raise ValueError(
                    f"{where}, {label}: errors must be ({n_target},), one per target vertex "
                    f"(NaN where unknown), got {errors[label].shape}"
                )
    return errors


def _check_pair(i, pair, n, labels, methods):
    """``(source, target, {method: (maps, errors, entry)})`` of pair ``i``, checked against the
    shapes' vertex counts ``n``, the first pair's bases ``labels`` and its ``methods``."""
    a, t = pair.get("source"), pair.get("target")
    for role, s in (("source", a), ("target", t)):
        if s not in n:
            raise ValueError(f"pair {i}: {role} {s!r} is not among the shapes")
    given = _methods_of(pair)
    if list(given) != methods:
        raise ValueError(f"pair {i} ({a} -> {t}): methods {list(given)}, the first pair has {methods}")
    out = {}
    for m, entry in given.items():
        where = f"pair {i} ({a} -> {t})" + (f", {m}" if m else "")
        maps = dict(entry.get("maps") or {})
        if list(maps) != labels:
            raise ValueError(f"{where}: maps of {list(maps)}, the first pair has {labels}")
        maps = _check_maps(where, maps, n[a], n[t])
        out[m] = (maps, _check_errors(where, entry.get("errors"), maps, n[t]), entry)
    return a, t, out


def view3d_data(shapes, pairs, title="", up="auto", note=None, colors=None):
    """The page's data (a JSON-ready dict): see :func:`view3d_html` for the arguments."""
    meshes, n = _checked_meshes(shapes)
    labels, methods, checked = _checked_pairs(pairs, n)
    sources = {a for a, _, _ in checked}
    shown = [name for name in meshes if name in sources or name in {t for _, t, _ in checked}]  # the others: not sent
    return {
        "title": str(title),
        "note": note,
        "bases": labels,
        "methods": methods,
        "colors": _hex_colors(colors),
        "shapes": _encoded_shapes(meshes, n, shown, sources, up),
        "pairs": [_encoded_pair(a, t, by_method, n) for a, t, by_method in checked],
        "lut": _lut(ERROR_CMAP),
        "nan_color": NAN_COLOR,
    }


def _checked_meshes(shapes):
    """The meshes of ``shapes`` checked (:func:`_check_mesh`), and their vertex counts.

    Returns
    -------
    meshes : dict, name -> (V (n, 3), F (m, 3)) arrays
    n : dict, name -> number of vertices
    """
    if not shapes:
        raise ValueError("no shape to show")
    meshes = {name: _check_mesh(name, mesh) for name, mesh in shapes.items()}
    return meshes, {name: len(V) for name, (V, _) in meshes.items()}


def _checked_pairs(pairs, n):
    """The pairs checked (:func:`_check_pair`) against the shapes' vertex counts ``n``.

    Returns
    -------
    labels : list of str, the bases (the first pair's first method's maps), at most 14
    methods : list of str, the methods (the first pair's)
    checked : list of (source, target, {method: (maps, errors, entry)}), one per pair
    """
    pairs = list(pairs)
    if not pairs:
        raise ValueError("no pair to show")
    methods = list(_methods_of(pairs[0]))
    first = _methods_of(pairs[0])
    labels = list((first[methods[0]].get("maps") or {}) if methods else [])
    if len(labels) > 14:
        raise ValueError(
            f"{len(labels)} bases: at most 14 fit in one view (a browser keeps 16 WebGL contexts, one per panel)"
        )
    return labels, methods, [_check_pair(i, p, n, labels, methods) for i, p in enumerate(pairs)]


def _encoded_shapes(meshes, n, shown, sources, up):
    """The page's shapes: for each name of ``shown``, its vertex count ``n``, coordinates
    (float32, in the frame of the view) and faces, and for a source its vertices' colours
    (:func:`~pcgau.plots.meshes.coordinate_colors`, bytes)."""
    # one frame for all (a camera turned in one panel shows the others from the same side): the
    # up and depth axes of the figures (resolve_view) for the shapes shown, together
    up, depth = resolve_view(up, [meshes[name] for name in shown])
    out_shapes = {}
    for name in shown:
        V, F = meshes[name]
        entry = {"n": n[name], "V": _b64(view_frame(V, up, depth=depth), "<f4"), "F": _encoded_indices(F, n[name])}
        if name in sources:
            entry["rgb"] = _b64(np.rint(255 * coordinate_colors(V)), "u1")
        out_shapes[name] = entry
    return out_shapes


def _encoded_pair(a, t, by_method, n):
    """The page's pair ``a -> t``: per method (``by_method``: method -> (maps, errors, entry)),
    its maps (basis -> (n_t,) source vertex ids, each once, in the narrowest integers), the
    failed maps' tags (``entry["failed"]``: basis -> text), and if any basis has errors, the
    error range, the errors and the AGEs (``entry["age"]``; :func:`_encoded_errors`)."""
    methods = {}
    for m, (maps, errors, entry) in by_method.items():
        out = {"maps": {b: _encoded_indices(p2p, n[a]) for b, p2p in maps.items()}}
        out["failed"] = {str(b): str(tag) for b, tag in (entry.get("failed") or {}).items() if tag and b in maps}
        if errors is not None and any(e is not None for e in errors.values()):
            out.update(_encoded_errors(maps, errors, entry.get("age") or {}))
        methods[m] = out
    return {"source": a, "target": t, "methods": methods}


def _encoded_errors(maps, errors, given):
    """A pair's error panels: ``vmax``, the 99th percentile of the finite errors of every basis
    (Figure 1's range; 1 if none or not positive), the errors of each basis of ``maps`` (float32,
    None without), and its AGE (:func:`_age`)."""
    finite = np.concatenate([e[np.isfinite(e)] for e in errors.values() if e is not None])
    vmax = float(np.percentile(finite, 99)) if finite.size else 1.0  # Figure 1's range
    return {
        "vmax": vmax if vmax > 0 else 1.0,
        "errors": {b: None if errors.get(b) is None else _b64(errors[b], "<f4") for b in maps},
        "age": {b: _age(b, errors, given) for b in maps},
    }


def _age(b, errors, given):
    """The AGE of basis ``b``: ``given[b]`` if given, else the mean of its finite ``errors[b]``
    (None without errors or finite errors)."""
    if given.get(b) is not None:
        return float(given[b])
    if errors.get(b) is None or not np.isfinite(errors[b]).any():
        return None
    return float(np.nanmean(errors[b]))


def _hex_colors(colors):
    """``colors`` (basis -> any matplotlib colour, or None) as ``#rrggbb`` (or ``#rrggbbaa``)."""
    from matplotlib import colors as mcolors

    return {b: mcolors.to_hex(c) for b, c in (colors or {}).items()}


def view3d_html(shapes, pairs, title="", up="auto", note=None, colors=None):
    """The interactive 3D view of ``pairs`` as one self-contained HTML page (a str).

    Parameters
    ----------
    shapes : dict
        name -> ``(V (n, 3) float, F (m, 3) int)``; the shapes in no pair are left out.
    pairs : list of dict
        one per pair, in the selector's order: ``source`` and ``target`` (names in ``shapes``),
        and ``methods``: method label -> its maps, in the method selector's order (every pair
        the same methods; none: the shapes alone), each a dict of ``maps``: basis label ->
        ``(n_target,) int`` point-wise map (one source vertex per target vertex; every pair and
        method names the same bases, one column each, in the first one's order), and
        optionally ``errors``: basis label -> ``(n_target,) float`` geodesic error per target
        vertex (NaN where unknown) or None, ``age``: basis label -> the map's AGE shown in the
        titles (default: the mean of its errors), and ``failed``: basis label -> the tag of a
        failed map (``"FAILED (2.4x LB)"``), shown in its titles and the method's option. Or,
        for one method without a name, ``maps``, ``errors``, ``age`` and ``failed`` in the pair.
    title : str
        the page's heading.
    up : str
        the vertical axis of the meshes (``x``, ``y``, ``z``, ``-y``, ..., ``auto``: the
        figures' upright rule, :mod:`pcgau.plots.upright`); every shape is shown in the one
        frame :func:`~pcgau.plots.meshes.resolve_view` chooses for the shapes together, as in
        the figures.
    note : str, optional
        a line under the heading (what the maps are).
    colors : dict, optional
        basis label -> colour of its column's titles (any matplotlib colour: ``tab:red``).

    Returns
    -------
    str
        the page: plotly's JavaScript bundle inlined (about 4.8 MB), then the data; it loads
        nothing from the network.
    """
    import plotly.offline

    data = view3d_data(shapes, pairs, title, up, note, colors)
    payload = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    return PAGE.format(
        title=html.escape(str(title) or "3D view"), plotly=plotly.offline.get_plotlyjs(), data=payload, script=SCRIPT
    )


def write_view3d(path, shapes, pairs, **kwargs):
    """Write :func:`view3d_html` to ``path`` (UTF-8); return the path."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(view3d_html(shapes, pairs, **kwargs))
    return path
