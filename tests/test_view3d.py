"""The interactive 3D view (:mod:`pcgau.plots.view3d`): what the page holds and refuses."""

import base64
import json
import re

import numpy as np
import pytest
from meshes import lumpy_torus, torus

from pcgau.plots import coordinate_colors, view_frame
from pcgau.plots.view3d import view3d_data, view3d_html, write_view3d

TYPES = {"u1": np.uint8, "u2": "<u2", "u4": "<u4", "f4": "<f4"}


def decode(data, dtype):
    return np.frombuffer(base64.b64decode(data), dtype=TYPES[dtype])


def two_tori():
    """Shapes ``a``, ``b`` (a stretched copy, same connectivity) and an unused one; pairs a -> b
    and b -> a with an exact map ("PC-GAU", zero error) and one shifted along the ring ("LB",
    errors with NaN where the ground truth is unknown; none on the second pair)."""
    V, F = lumpy_torus()
    W, G = lumpy_torus(stretch=(1.3, 0.8, 1.1))
    n = len(V)
    exact, shifted = np.arange(n), np.roll(np.arange(n), 5 * 18)  # five rings along
    err_shift = np.linalg.norm(V - V[shifted], axis=1)
    err_shift[:40] = np.nan
    shapes = {"a": (V, F), "b": (W, G), "unused": torus(8, 6)}
    pairs = [{"source": "a", "target": "b", "maps": {"PC-GAU": exact, "LB": shifted},
              "errors": {"PC-GAU": np.zeros(n), "LB": err_shift}},
             {"source": "b", "target": "a", "maps": {"PC-GAU": exact, "LB": shifted}, "errors": {"PC-GAU": np.zeros(n), "LB": None}}]
    return shapes, pairs


def test_each_mesh_is_sent_once_and_each_pair_its_maps():
    shapes, pairs = two_tori()
    d = view3d_data(shapes, pairs, title="tori", up="z")
    assert set(d["shapes"]) == {"a", "b"} and d["bases"] == ["PC-GAU", "LB"]  # "unused" is in no pair
    ext = np.max([np.ptp(shapes[s][0], axis=0) for s in "ab"], axis=0)
    for name, (V, F) in shapes.items():
        if name == "unused":
            continue
        s = d["shapes"][name]
        assert s["n"] == len(V) and s["F"]["dtype"] == "u2"  # 540 vertices: 16-bit indices
        assert np.array_equal(decode(s["V"], "f4").reshape(-1, 3), view_frame(V, "z", ext).astype(np.float32))
        assert np.array_equal(decode(s["F"]["data"], "u2").reshape(-1, 3), F)
        assert np.array_equal(decode(s["rgb"], "u1").reshape(-1, 3), np.rint(255 * coordinate_colors(V)))
    first, second = d["pairs"]
    assert np.array_equal(decode(first["maps"]["LB"]["data"], "u2"), pairs[0]["maps"]["LB"])
    lb = decode(first["errors"]["LB"], "f4")
    assert np.isnan(lb[:40]).all() and np.allclose(lb[40:], pairs[0]["errors"]["LB"][40:], rtol=1e-6)
    finite = pairs[0]["errors"]["LB"][40:]
    assert first["vmax"] == pytest.approx(np.percentile(np.concatenate([np.zeros(len(lb)), finite]), 99))
    assert first["age"] == {"PC-GAU": 0.0, "LB": pytest.approx(finite.mean())}
    assert second["errors"]["LB"] is None and second["age"]["LB"] is None
    # a shape that is only a target gets no colours; no errors at all: no error row
    one = view3d_data(shapes, [{"source": "a", "target": "b", "maps": pairs[0]["maps"]}])
    assert "rgb" not in one["shapes"]["b"] and "errors" not in one["pairs"][0]
    # more than 65536 vertices: 32-bit indices
    big = view3d_data({"g": (np.random.default_rng(0).random((70000, 3)), np.array([[0, 1, 69999]]))},
                      [{"source": "g", "target": "g", "maps": {"X": np.arange(70000)}}])
    assert big["shapes"]["g"]["F"]["dtype"] == "u4" and big["pairs"][0]["maps"]["X"]["dtype"] == "u4"


@pytest.mark.parametrize("change, message", [
    (lambda s, p: p[0].update(source="nope"), "pair 0: source 'nope' is not among the shapes"),
    (lambda s, p: p[1]["maps"].pop("LB"), "pair 1 (b -> a): maps of ['PC-GAU'], the first pair has ['PC-GAU', 'LB']"),
    (lambda s, p: p[0]["maps"].update(LB=np.arange(10)), "pair 0 (a -> b), LB: the map must hold one source vertex"),
    (lambda s, p: p[0]["maps"].update(LB=np.full(540, 540)), "pair 0 (a -> b), LB: the map must hold one source vertex (0..539)"),
    (lambda s, p: p[0]["errors"].update(LB=np.zeros(3)), "pair 0 (a -> b), LB: errors must be (540,)"),
    (lambda s, p: p[0]["errors"].update(ZO=np.zeros(540)), "pair 0 (a -> b): errors of 'ZO', which has no map"),
    (lambda s, p: s.update(a=(s["a"][0], s["a"][1] + 1000)), "shape 'a': F indexes vertices outside 0..539"),
    (lambda s, p: p.clear(), "no pair to show"),
])
def test_bad_input_is_refused_with_one_line(change, message):
    shapes, pairs = two_tori()
    change(shapes, pairs)
    with pytest.raises(ValueError) as exc:
        view3d_data(shapes, pairs)
    assert str(exc.value).startswith(message) and "\n" not in str(exc.value)


def test_the_page_is_self_contained(tmp_path):
    shapes, pairs = two_tori()
    page = view3d_html(shapes, pairs, title="tori <&>", note="a note")
    assert "<title>tori &lt;&amp;&gt;</title>" in page
    assert not re.search(r"<script[^>]*\bsrc=|<link\b|<iframe\b|@import", page)  # nothing loaded from elsewhere
    data = re.search(r'<script type="application/json" id="view3d-data">(.*?)</script>', page, re.S).group(1)
    assert json.loads(data) == json.loads(json.dumps(view3d_data(shapes, pairs, title="tori <&>", note="a note")))
    path = write_view3d(tmp_path / "sub" / "v.html", shapes, pairs)
    assert path.read_text(encoding="utf-8").startswith("<!DOCTYPE html>")
