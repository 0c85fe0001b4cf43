"""The 3D view's page: its HTML template and the JavaScript that draws the meshes with plotly
(:func:`pcgau.plots.view3d.view3d_html` fills them in)."""

# ruff: noqa: E501 (the page's JavaScript, sent as written: a few long lines)

PAGE = """<!DOCTYPE html>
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
<label id="methods" hidden>method <select id="method"></select></label>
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
# target through each basis's map, by the method chosen) and a second row of error maps when
# there is ground truth.
SCRIPT = r"""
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
    if (!m.i.length) {  // a point cloud: its points as markers
      const t = {type: "scatter3d", mode: "markers", x: m.x, y: m.y, z: m.z, scene: scene,
                 marker: {size: 2, color: colors || "#bbbbbb"}};
      if (hover) { t.text = hover; t.hovertemplate = "%{text}<extra></extra>"; } else t.hoverinfo = "skip";
      return t;
    }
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
  const bases = D.bases, ncol = 1 + bases.length, methods = D.methods;
  const hasErrors = D.pairs.some(p => Object.values(p.methods).some(q => q.errors));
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
  const FAILED = "#c00000";  // a failed map's titles: white on red
  function title(text, r, c, color, failed) {
    const a = {text: text, x: (c + 0.5) / ncol, y: 1 - r / nrow, xref: "paper", yref: "paper", xanchor: "center",
               yanchor: "top", showarrow: false, font: {size: 13, color: color || "#222"}};
    if (failed) { a.text = text + " " + failed; a.bgcolor = FAILED; a.font.color = "#ffffff"; }
    return a;
  }
  function fmt(x) { return x === null || x === undefined ? "n/a" : Number(x).toPrecision(3); }
  function named(b, m, q) {  // "PC-GAU, NO17 (AGE 0.0123)"
    return b + (m ? ", " + m : "") + (q.age && q.age[b] !== null && q.age[b] !== undefined ? " (AGE " + fmt(q.age[b]) + ")" : "");
  }
  function draw(index, method) {
    const p = D.pairs[index], M = mesh(p.source), N = mesh(p.target);
    const q = p.methods[method] || {maps: {}, failed: {}}, failed = q.failed || {};
    window.view3dState = {pair: index, method: method};
    const traces = [trace(M, "scene", M.rgb)], notes = [title("source " + p.source, 0, 0)];
    scenes.length = 0; scenes.push("scene");
    const mapRow = both || rowChoice.value === "transfer" ? 0 : -1;
    const errorRow = both ? 1 : hasErrors && rowChoice.value === "error" ? 0 : -1;
    if (mapRow >= 0) bases.forEach((b, c) => {
      const p2p = decode(q.maps[b].data, q.maps[b].dtype), s = sceneName(mapRow, c + 1);
      traces.push(trace(N, s, Array.from(p2p, v => M.rgb[v])));
      notes.push(title("target " + p.target + ", " + named(b, method, q), mapRow, c + 1, D.colors[b], failed[b]));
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
        if (q.errors && q.errors[b]) {
          const e = decode(q.errors[b], "f4");
          traces.push(trace(N, s, errorColors(e, q.vmax), Array.from(e, x => Number.isFinite(x) ? "error " + x.toPrecision(3) : "no ground truth")));
          notes.push(title("error, " + named(b, method, q), errorRow, c + 1, D.colors[b], failed[b]));
          scenes.push(s);
        } else {
          notes.push(title(named(b, method, {}) + ": no ground truth", errorRow, c + 1));
        }
      });
      if (q.errors) {
        const stops = D.lut.filter((_, i) => i % 32 === 0 || i === D.lut.length - 1).join(",");
        legend.innerHTML = "geodesic error 0 <span class='bar' style='background: linear-gradient(to right," + stops +
          ")'></span> " + fmt(q.vmax) + " (99th percentile; grey: no ground truth)";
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
  const select = document.getElementById("pair"), methodChoice = document.getElementById("method");
  D.pairs.forEach((p, i) => select.add(new Option(p.source + " \u2192 " + p.target, String(i))));
  methods.forEach(m => methodChoice.add(new Option(m, m)));
  if (methods.length > 1) document.getElementById("methods").hidden = false;
  function relabel(index) {  // each method's option names its failed maps on the pair shown
    methods.forEach((m, i) => {
      const failed = bases.filter(b => (D.pairs[index].methods[m].failed || {})[b]);
      methodChoice.options[i].text = m + (failed.length ? " \u2014 FAILED: " + failed.join(", ") : "");
    });
  }
  function redraw() { relabel(Number(select.value)); window.view3dReady = draw(Number(select.value), methodChoice.value); }
  select.addEventListener("change", redraw);
  methodChoice.addEventListener("change", redraw);
  rowChoice.addEventListener("change", redraw);
  relabel(0);
  window.view3dReady = draw(0, methods.length ? methods[0] : null).then(() => {
    gd.on("plotly_relayouting", ev => link(ev, false));
    gd.on("plotly_relayout", ev => link(ev, true));
  });
})();
"""
