"""An interactive 3D view of the maps of a dataset: one self-contained HTML file.

The page draws, for the pair chosen in its selector, the source coloured by its normalized
coordinates (:func:`~pcgau.plots.meshes.coordinate_colors`), the target coloured through each
basis's point-wise map (every target vertex takes the colour of its matched source vertex),
and, with ground truth, each map's geodesic error on the target: Figure 1's panels, for every
pair, with the cameras of all panels linked (turn one, all turn). A browser keeps 16 WebGL
contexts, one per panel: with more than 7 bases, one row of targets shows either the maps or
their errors (a selector on the page), and more than 14 bases do not fit.

The WebGL part is plotly's (``plotly.offline.get_plotlyjs()``, inlined, so the file works
offline). Each mesh is sent once, each pair sends only its maps and errors; the arrays are
little-endian base64 (float32 coordinates and errors, the narrowest unsigned integers that
hold the indices), decoded by the page::

    html = view3d_html({"a": (VA, FA), "b": (VB, FB)},
                       [{"source": "a", "target": "b", "maps": {"PC-GAU": p2p_pc, "LB": p2p_lb},
                         "errors": {"PC-GAU": err_pc, "LB": err_lb}}])
"""

import base64
import html
import json
import os

import numpy as np

from .meshes import coordinate_colors, resolve_view, view_frame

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
    if F.ndim != 2 or F.shape[1] != 3 or len(F) == 0 or not np.issubdtype(F.dtype, np.integer):
        raise ValueError(f"shape {name!r}: F must be (m, 3) integers, got {F.shape} {F.dtype}")
    if F.min() < 0 or F.max() >= len(V):
        raise ValueError(f"shape {name!r}: F indexes vertices outside 0..{len(V) - 1}")
    return V, F


def _check_pair(i, pair, n, labels):
    a, t = pair.get("source"), pair.get("target")
    for role, s in (("source", a), ("target", t)):
        if s not in n:
            raise ValueError(f"pair {i}: {role} {s!r} is not among the shapes")
    maps, errors = dict(pair.get("maps") or {}), pair.get("errors")
    if list(maps) != labels:
        raise ValueError(f"pair {i} ({a} -> {t}): maps of {list(maps)}, the first pair has {labels}")
    for label, p2p in maps.items():
        p2p = np.asarray(p2p)
        if p2p.shape != (n[t],) or not np.issubdtype(p2p.dtype, np.integer) or p2p.min() < 0 or p2p.max() >= n[a]:
            raise ValueError(
                f"pair {i} ({a} -> {t}), {label}: the map must hold one source vertex (0..{n[a] - 1}) "
                f"per target vertex ({n[t]})"
            )
        maps[label] = p2p
    if errors is not None:
        errors = dict(errors)
        for label, e in errors.items():
            if label not in maps:
                raise ValueError(f"pair {i} ({a} -> {t}): errors of {label!r}, which has no map")
            if e is not None:
                errors[label] = np.asarray(e, dtype=np.float64)
                if errors[label].shape != (n[t],):
                    raise ValueError(
                        f"pair {i} ({a} -> {t}), {label}: errors must be ({n[t]},), one per target vertex "
                        f"(NaN where unknown), got {errors[label].shape}"
                    )
    return a, t, maps, errors


def view3d_data(shapes, pairs, title="", up="auto", note=None, colors=None):
    """The page's data (a JSON-ready dict): see :func:`view3d_html` for the arguments."""
    if not shapes:
        raise ValueError("no shape to show")
    meshes = {name: _check_mesh(name, mesh) for name, mesh in shapes.items()}
    n = {name: len(V) for name, (V, _) in meshes.items()}
    pairs = list(pairs)
    if not pairs:
        raise ValueError("no pair to show")
    labels = list((pairs[0].get("maps") or {}))
    if len(labels) > 14:
        raise ValueError(
            f"{len(labels)} bases: at most 14 fit in one view (a browser keeps 16 WebGL contexts, one per panel)"
        )
    checked = [_check_pair(i, p, n, labels) for i, p in enumerate(pairs)]
    sources = {a for a, _, _, _ in checked}
    shown = [
        name for name in meshes if name in sources or name in {t for _, t, _, _ in checked}
    ]  # the others: not sent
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
    pair_ages = {i: p.get("age") for i, p in enumerate(pairs)}
    out_pairs = []
    for i, (a, t, maps, errors) in enumerate(checked):
        entry = {"source": a, "target": t, "maps": {b: _encoded_indices(p2p, n[a]) for b, p2p in maps.items()}}
        if errors is not None and any(e is not None for e in errors.values()):
            finite = np.concatenate([e[np.isfinite(e)] for e in errors.values() if e is not None])
            entry["vmax"] = float(np.percentile(finite, 99)) if finite.size else 1.0  # Figure 1's range
            entry["vmax"] = entry["vmax"] if entry["vmax"] > 0 else 1.0
            entry["errors"] = {b: None if errors.get(b) is None else _b64(errors[b], "<f4") for b in maps}
            given = pair_ages.get(i) or {}
            entry["age"] = {
                b: float(given[b])
                if given.get(b) is not None
                else None
                if errors.get(b) is None or not np.isfinite(errors[b]).any()
                else float(np.nanmean(errors[b]))
                for b in maps
            }
        out_pairs.append(entry)
    from matplotlib import colors as mcolors

    colors = {b: mcolors.to_hex(c) for b, c in (colors or {}).items()}
    return {
        "title": str(title),
        "note": note,
        "bases": labels,
        "colors": colors,
        "shapes": out_shapes,
        "pairs": out_pairs,
        "lut": _lut(ERROR_CMAP),
        "nan_color": NAN_COLOR,
    }


def view3d_html(shapes, pairs, title="", up="auto", note=None, colors=None):
    """The interactive 3D view of ``pairs`` as one self-contained HTML page (a str).

    Parameters
    ----------
    shapes : dict
        name -> ``(V (n, 3) float, F (m, 3) int)``; the shapes in no pair are left out.
    pairs : list of dict
        one per pair, in the selector's order: ``source`` and ``target`` (names in ``shapes``),
        ``maps``: basis label -> ``(n_target,) int`` point-wise map (one source vertex per
        target vertex; every pair names the same bases, one column each, in the first pair's
        order; none: the shapes alone), and optionally ``errors``: basis label ->
        ``(n_target,) float`` geodesic error per target vertex (NaN where unknown) or None, and
        ``age``: basis label -> the map's AGE shown in the error panel's title (default: the
        mean of its errors).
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
    return _PAGE.format(
        title=html.escape(str(title) or "3D view"), plotly=plotly.offline.get_plotlyjs(), data=payload, script=_SCRIPT
    )


def write_view3d(path, shapes, pairs, **kwargs):
    """Write :func:`view3d_html` to ``path`` (UTF-8); return the path."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(view3d_html(shapes, pairs, **kwargs))
    return path


_PAGE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{title}</title>
<style>
body {{ font-family: sans-serif; margin: 8px 12px; color: #222; }}
h1 {{ font-size: 17px; margin: 4px 0; }}
#controls {{ display: flex; flex-wrap: wrap; gap: 6px 18px; align-items: center; font-size: 14px; margin: 6px 0; }}
#note {{ font-size: 13px; color: #555; }}
#legend {{ display: flex; align-items: center; gap: 6px; font-size: 13px; }}
#legend .bar {{ width: 160px; height: 12px; border: 1px solid #999; }}
#view {{ width: 100%; }}
</style>
<script>{plotly}</script>
</head>
<body>
<h1 id="title">{title}</h1>
<div id="note"></div>
<div id="controls">
<label>pair <select id="pair"></select></label>
<label id="rows" hidden>show <select id="row"><option value="transfer">the maps</option>
<option value="error">their errors</option></select></label>
<span id="legend"></span>
</div>
<div id="view"></div>
<script type="application/json" id="view3d-data">{data}</script>
<script>{script}</script>
</body>
</html>
"""

# The page's code: decode the arrays, build one plotly figure of 1 + B columns (source, then the
# target through each basis's map) and a second row of error maps when there is ground truth.
_SCRIPT = r"""
"use strict";
(function () {
  const D = JSON.parse(document.getElementById("view3d-data").textContent);
  const TYPES = {u1: Uint8Array, u2: Uint16Array, u4: Uint32Array, f4: Float32Array};
  function decode(b64, type) {
    const bin = atob(b64), bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return new TYPES[type](bytes.buffer);
  }
  const cache = {};
  function mesh(name) {  // coordinates (display frame, z up), faces, per-vertex colour strings
    if (cache[name]) return cache[name];
    const s = D.shapes[name], V = decode(s.V, "f4"), F = decode(s.F.data, s.F.dtype);
    const m = {x: new Float32Array(s.n), y: new Float32Array(s.n), z: new Float32Array(s.n),
               i: new Uint32Array(F.length / 3), j: new Uint32Array(F.length / 3), k: new Uint32Array(F.length / 3)};
    for (let v = 0; v < s.n; v++) { m.x[v] = V[3 * v]; m.y[v] = V[3 * v + 1]; m.z[v] = V[3 * v + 2]; }
    for (let f = 0; f < m.i.length; f++) { m.i[f] = F[3 * f]; m.j[f] = F[3 * f + 1]; m.k[f] = F[3 * f + 2]; }
    if (s.rgb) {
      const c = decode(s.rgb, "u1");
      m.rgb = Array.from({length: s.n}, (_, v) => "rgb(" + c[3 * v] + "," + c[3 * v + 1] + "," + c[3 * v + 2] + ")");
    }
    m.box = extent(m);
    return (cache[name] = m);
  }
  const LIGHT = {ambient: 0.55, diffuse: 0.7, specular: 0.08, roughness: 0.7, fresnel: 0.05};
  function trace(m, scene, colors, hover) {
    const t = {type: "mesh3d", x: m.x, y: m.y, z: m.z, i: m.i, j: m.j, k: m.k, scene: scene,
               lighting: LIGHT, lightposition: {x: -1e4, y: -3e4, z: 2e4}, showscale: false, flatshading: false};
    if (colors) t.vertexcolor = colors; else t.color = "#bbbbbb";
    if (hover) { t.text = hover; t.hovertemplate = "%{text}<extra></extra>"; } else t.hoverinfo = "skip";
    return t;
  }
  function errorColors(e, vmax) {
    const lut = D.lut, n = lut.length;
    return Array.from(e, x => Number.isFinite(x) ? lut[Math.min(n - 1, Math.max(0, Math.round(x / vmax * (n - 1))))] : D.nan_color);
  }
  const bases = D.bases, ncol = 1 + bases.length;
  const hasErrors = D.pairs.some(p => p.errors);
  // a browser keeps 16 WebGL contexts (one per scene): with more bases than the two rows fit,
  // one row of targets shows the maps or their errors, as the "show" selector says
  const MAX_SCENES = 15, both = hasErrors && 1 + 2 * bases.length <= MAX_SCENES;
  const nrow = both ? 2 : 1;
  const rowChoice = document.getElementById("row");
  if (hasErrors && !both) document.getElementById("rows").hidden = false;
  const TOP = 0.07;  // the part of a row above its scene, for the panel's title
  const scenes = [];
  const gd = document.getElementById("view");
  function sceneName(row, col) { const i = row * ncol + col + 1; return i === 1 ? "scene" : "scene" + i; }
  function extent(m) {
    const e = [m.x, m.y, m.z].map(a => { let lo = Infinity, hi = -Infinity; for (const v of a) { if (v < lo) lo = v; if (v > hi) hi = v; } return hi - lo; });
    const top = Math.max(...e, 1e-12);
    return e.map(v => Math.max(v / top, 1e-3));  // the scene's box: the longest side 1
  }
  // The camera that shows every mesh whole in a scene of w x h pixels: plotly draws a scene's
  // box as [-a/2, a/2] (a: its aspect ratio) under a vertical field of view of 2 atan(0.443);
  // the camera looks along +y, from a little above.
  const TAN = 0.443, FILL = 0.9, ELEV = 8 * Math.PI / 180;
  function fitCamera(meshes, w, h) {
    let d = 0;
    for (const m of meshes) {
      const a = m.box;
      d = Math.max(d, a[1] / 2 + Math.max(a[2], a[0] * h / w) / (2 * TAN * FILL));
    }
    return {eye: {x: 0, y: -d * Math.cos(ELEV), z: d * Math.sin(ELEV)}, up: {x: 0, y: 0, z: 1}, center: {x: 0, y: 0, z: 0}};
  }
  function layout(annotations, meshes) {
    // rows as tall as the shapes need at the page's width, within the window's height
    const w = Math.max(gd.clientWidth - 30, 300) / ncol;
    const ratio = Math.min(1.8, Math.max(0.5, Math.max(...meshes.map(m => m.box[2] / m.box[0]))));
    const rowh = Math.round(Math.min(Math.max(w * ratio / (1 - TOP), 240), Math.max(window.innerHeight - 90, 240) / (nrow > 1 ? 1.6 : 1)));
    gd.style.height = (nrow * rowh) + "px";
    const camera = fitCamera(meshes, w, rowh * (1 - TOP));
    const L = {margin: {l: 0, r: 30, t: 0, b: 0}, height: nrow * rowh, showlegend: false, annotations: annotations,
               paper_bgcolor: "#ffffff", modebar: {orientation: "v"}};
    const axis = {visible: false, showspikes: false};
    for (let r = 0; r < nrow; r++) for (let c = 0; c < ncol; c++) {
      const s = sceneName(r, c), m = c === 0 ? meshes[0] : meshes[meshes.length - 1];
      L[s] = {domain: {x: [c / ncol, (c + 1) / ncol], y: [1 - (r + 1) / nrow, 1 - (r + TOP) / nrow]},
              xaxis: axis, yaxis: axis, zaxis: axis, aspectmode: "manual", aspectratio: {x: m.box[0], y: m.box[1], z: m.box[2]},
              camera: JSON.parse(JSON.stringify(camera)), dragmode: "turntable"};
    }
    return L;
  }
  function title(text, r, c, color) {
    return {text: text, x: (c + 0.5) / ncol, y: 1 - r / nrow, xref: "paper", yref: "paper", xanchor: "center",
            yanchor: "top", showarrow: false, font: {size: 13, color: color || "#222"}};
  }
  function fmt(x) { return x === null || x === undefined ? "n/a" : Number(x).toPrecision(3); }
  function draw(index) {
    const p = D.pairs[index], M = mesh(p.source), N = mesh(p.target);
    const traces = [trace(M, "scene", M.rgb)], notes = [title("source " + p.source, 0, 0)];
    scenes.length = 0; scenes.push("scene");
    const mapRow = both || rowChoice.value === "transfer" ? 0 : -1;
    const errorRow = both ? 1 : hasErrors && rowChoice.value === "error" ? 0 : -1;
    if (mapRow >= 0) bases.forEach((b, c) => {
      const p2p = decode(p.maps[b].data, p.maps[b].dtype), s = sceneName(mapRow, c + 1);
      traces.push(trace(N, s, Array.from(p2p, v => M.rgb[v])));
      notes.push(title("target " + p.target + ", " + b, mapRow, c + 1, D.colors[b]));
      scenes.push(s);
    });
    if (!bases.length) {
      traces.push(trace(N, sceneName(0, 1), null));
      notes.push(title("target " + p.target, 0, 1));
      scenes.push(sceneName(0, 1));
    }
    const legend = document.getElementById("legend");
    legend.innerHTML = "";
    if (errorRow >= 0) {
      bases.forEach((b, c) => {
        const s = sceneName(errorRow, c + 1);
        if (p.errors && p.errors[b]) {
          const e = decode(p.errors[b], "f4");
          traces.push(trace(N, s, errorColors(e, p.vmax), Array.from(e, x => Number.isFinite(x) ? "error " + x.toPrecision(3) : "no ground truth")));
          notes.push(title("error, " + b + " (AGE " + fmt(p.age[b]) + ")", errorRow, c + 1, D.colors[b]));
          scenes.push(s);
        } else {
          notes.push(title(b + ": no ground truth", errorRow, c + 1));
        }
      });
      if (p.errors) {
        const stops = D.lut.filter((_, i) => i % 32 === 0 || i === D.lut.length - 1).join(",");
        legend.innerHTML = "geodesic error 0 <span class='bar' style='background: linear-gradient(to right," + stops +
          ")'></span> " + fmt(p.vmax) + " (99th percentile; grey: no ground truth)";
      }
    }
    return Plotly.react(gd, traces, layout(notes, [M, N]), {responsive: true, displaylogo: false});
  }
  // linked cameras: a camera change in one scene is copied to the others while it turns, and
  // to every scene when it stops (to the one turned too: after Plotly.react plotly no longer
  // records its camera in the layout, and a later relayout would turn it back)
  let syncing = false;
  function link(ev, done) {
    if (syncing) return;
    const key = Object.keys(ev).find(k => /^scene\d*\.camera$/.test(k));
    if (!key) return;
    const update = {};
    for (const s of scenes) if (done || s + ".camera" !== key) update[s + ".camera"] = ev[key];
    syncing = true;
    Plotly.relayout(gd, update).finally(() => { syncing = false; });
  }
  document.getElementById("title").textContent = D.title || document.title;
  document.getElementById("note").textContent = D.note || "";
  const select = document.getElementById("pair");
  D.pairs.forEach((p, i) => select.add(new Option(p.source + " \u2192 " + p.target, String(i))));
  select.addEventListener("change", () => { window.view3dReady = draw(Number(select.value)); });
  rowChoice.addEventListener("change", () => { window.view3dReady = draw(Number(select.value)); });
  window.view3dReady = draw(0).then(() => {
    gd.on("plotly_relayouting", ev => link(ev, false));
    gd.on("plotly_relayout", ev => link(ev, true));
  });
})();
"""
