"""Meshes with stray pieces (issue 25, item 1): a mesh whose other components hold at most 2% of
its vertices and of its area is used on its largest component, with one warning, in the library,
the command line and the workflow; its ground truth, landmarks and maps go through the kept
vertex ids, so its AGE is that of the same mesh without the stray piece, whether the piece's
vertices come at the end of the file or at its start (then every id shifts). Comparable
components (two bodies) are still refused with one line.
"""

import contextlib
import json

import numpy as np
import pytest

from harness import FAST_BASIS, check_ok, run_pcgau, run_snakemake
from meshes import N_VERTS, torus, write_ints, write_off
from pcgau.errors import InputError, MeshWarning
from pcgau.geometry.correspondence import Correspondence, landmark_pairs
from pcgau.geometry.load import load_mesh
from pcgau.geometry.mesh import keep_body
from pcgau.geometry.shape import load_shape, map_from_file, map_to_file
from pcgau.io import tablefiles

FAN = 5  # triangles of the stray fan: FAN + 1 vertices
STRAY = "1 stray piece of 6 vertices dropped"


def fan(V, size=0.01):
    """A small flat triangle fan beside the mesh ``V``: (FAN + 1, 3) vertices, (FAN, 3) faces."""
    extent = V.max(0) - V.min(0)
    centre = V.max(0) + 0.3 * extent
    t = np.linspace(0, 2 * np.pi, FAN, endpoint=False)
    P = np.vstack([centre, centre + size * np.linalg.norm(extent) * np.column_stack([np.cos(t), np.sin(t), 0 * t])])
    return P, np.array([[0, 1 + i, 1 + (i + 1) % FAN] for i in range(FAN)])


def with_stray(V, F, where, size=0.01):
    """The mesh with a stray fan appended ``"end"`` or ``"start"``; and the shift of its ids."""
    P, T = fan(V, size)
    if where == "end":
        return np.vstack([V, P]), np.vstack([F, T + len(V)]), 0
    return np.vstack([P, V]), np.vstack([T, F + len(P)]), len(P)


def write_variants(folder, name, V, F, vts=None):
    """``name.off`` and ``name_end.off``, ``name_start.off`` (with a stray fan), each with its
    ``.vts`` (``vts``, 0-based, shifted with the ids; default every vertex)."""
    vts = np.arange(len(V)) if vts is None else np.asarray(vts)
    out = {}
    for where in ("", "end", "start"):
        V2, F2, shift = (V, F, 0) if not where else with_stray(V, F, where)
        stem = f"{name}_{where}" if where else name
        out[where] = write_off(folder / f"{stem}.off", V2, F2)
        write_ints(folder / f"{stem}.vts", vts + shift + 1)
    return out


# ----- the threshold ---------------------------------------------------------------------------


def test_a_few_stray_vertices_are_dropped_and_the_ids_kept():
    V, F = torus()
    for where in ("end", "start"):
        V2, F2, shift = with_stray(V, F, where)
        V3, F3, kept, note = keep_body(V2, F2, "m.off")
        assert np.array_equal(V3, V) and np.array_equal(F3, F)  # the body exactly, in its order
        assert np.array_equal(kept, np.arange(N_VERTS) + shift)
        assert note.startswith(STRAY) and "\n" not in note
    assert keep_body(V, F)[2:] == (None, None)


def test_comparable_components_are_refused_in_one_line_unless_forced():
    V, F = torus()
    V2, F2 = torus(10, 8)  # 80 vertices: 14% of the vertices
    both = np.vstack([V, V2 + [5.0, 0, 0]]), np.vstack([F, F2 + N_VERTS])
    with pytest.raises(InputError) as exc:
        keep_body(*both, "two.off")
    msg = str(exc.value)
    assert msg.startswith("two.off: mesh is disconnected (2 components of 500, 80 vertices)") and "\n" not in msg
    assert "more than the 2% dropped as stray pieces" in msg
    assert len(keep_body(*both, "two.off", force=True)[2]) == N_VERTS
    # few vertices (1.2%) but a large area (the fan's radius is the torus's size): not a stray piece
    V3, F3, _ = with_stray(V, F, "end", size=0.5)
    with pytest.raises(InputError, match="1.2% of the vertices and"):
        keep_body(V3, F3, "big.off")


def test_load_shape_warns_once_and_largest_true_or_false(tmp_path):
    V, F = torus()
    mesh = write_off(tmp_path / "s.off", *with_stray(V, F, "start")[:2])
    with pytest.warns(MeshWarning) as record:
        S = load_shape(mesh)
    assert [str(w.message) for w in record] == [f"{mesh}: {STRAY} (1.2% of the vertices and 0.025% of the area); "
                                               f"its largest component ({N_VERTS} vertices) is used"]  # fmt: skip
    assert (S.n, S.n_file) == (N_VERTS, N_VERTS + FAN + 1) and np.array_equal(S.kept, np.arange(6, 506))
    assert np.array_equal(S.V, load_shape(write_off(tmp_path / "p.off", V, F)).V)
    with pytest.raises(InputError, match="mesh is disconnected"):
        load_shape(mesh, largest=False)
    assert load_shape(mesh, largest=True, warn=False).n == N_VERTS


# ----- correspondences, landmarks and maps through the kept ids --------------------------------


def test_correspondence_rows_and_landmarks_on_the_kept_ids(tmp_path):
    V, F = torus()
    M = load_shape(write_off(tmp_path / "m.off", V, F))
    with pytest.warns(MeshWarning):
        N = load_shape(write_off(tmp_path / "n.off", *with_stray(V, F, "start")[:2]))
    # vts: row r is vertex r of M and vertex r + 6 of N; two more rows land on N's stray fan
    vm = write_ints(tmp_path / "m.vts", np.r_[np.arange(N_VERTS), 0, 1] + 1)
    vn = write_ints(tmp_path / "n.vts", np.r_[np.arange(N_VERTS) + 6, 0, 3] + 1)
    corr = Correspondence.from_vts(vm, vn, M.n_file, N.n_file).on(M, N)
    assert np.array_equal(corr.corr_M, np.arange(N_VERTS)) and np.array_equal(corr.corr_N, np.arange(N_VERTS))
    assert np.array_equal(corr.rows, np.arange(N_VERTS)) and corr.full
    lm_M, lm_N = corr.landmarks([3, 499])
    assert lm_M.tolist() == [3, 499] and lm_N.tolist() == [3, 499]
    with pytest.raises(
        InputError, match="^landmarks: vts row 501 has no counterpart: it is not on the source or target"
    ):
        corr.landmarks([3, 501])
    # a map file (the target's file ids -> the source's): landmarks are the target file's ids
    mapfile = write_ints(tmp_path / "m_n.map", np.r_[np.zeros(6, int), np.arange(N_VERTS)])
    corr = Correspondence.from_map(mapfile, M.n_file, N.n_file).on(M, N)
    assert corr.full and np.array_equal(corr.corr_M, np.arange(N_VERTS))
    assert corr.landmarks([6, 505])[0].tolist() == [0, 499]
    with pytest.raises(InputError, match="^landmarks: target vertex 2 lies on a stray piece"):
        corr.landmarks([2])
    assert landmark_pairs({"M": [0, 7], "N": [7, 505]}, None, M, N)[1].tolist() == [1, 499]
    with pytest.raises(InputError, match="^landmarks: target vertex 5 lies on a stray piece"):
        landmark_pairs({"M": [0], "N": [5]}, None, M, N)
    # a map in the shapes' ids to the files' and back: -1 on the dropped target vertices
    p2p = np.arange(N_VERTS)[::-1].copy()
    in_files = map_to_file(p2p, M, N)
    assert in_files[:6].tolist() == [-1] * 6 and np.array_equal(in_files[6:], p2p)
    assert np.array_equal(map_from_file(in_files, M, N), p2p)
    assert np.array_equal(map_to_file(p2p, N, M), p2p + 6)  # the source N's file ids


def test_cli_matches_through_the_kept_ids_with_one_warning(cli, tmp_path):
    """A torus and a bent copy, the copy also with a stray fan at the end or at the start: the
    same GT AGE, one warning, the map in the file's ids (-1 on the fan)."""
    V, F = torus()
    src = write_off(tmp_path / "src.off", V, F)
    write_ints(tmp_path / "src.vts", np.arange(N_VERTS) + 1)
    tgt = write_variants(tmp_path, "tgt", torus(bend=0.15)[0], F)
    ages, maps = {}, {}
    for where, path in tgt.items():
        out = tmp_path / f"map{where}.txt"
        args = ["match", src, path, "--basis", "lb", "--k", "5", "--method", "gt", "--landmarks", "1,2", "-o", out]
        code, stdout, stderr = cli(*args, "--correspondence", src.with_suffix(".vts"), path.with_suffix(".vts"))
        assert code == 0, stderr
        warnings = [ln for ln in stderr.splitlines() if "warning" in ln.lower()]
        assert warnings == ([f"pcgau: warning: {path}: {STRAY} (1.2% of the vertices and 0.025% of the area); "
                             f"its largest component ({N_VERTS} vertices) is used"] if where else [])  # fmt: skip
        ages[where] = json.loads(stdout.splitlines()[-1])["age"]
        maps[where] = np.loadtxt(out, dtype=np.int64)
    assert ages["end"] == ages[""] and ages["start"] == ages[""] and ages[""] > 0
    assert np.array_equal(maps["end"], np.r_[maps[""], [-1] * 6])
    assert np.array_equal(maps["start"], np.r_[[-1] * 6, maps[""]])
    # the stray mesh as the source: the map's values are its file's ids, shifted by 6
    specs = tgt["start"].with_suffix(".vts"), src.with_suffix(".vts")
    args = ["match", tgt["start"], src, "--basis", "lb", "--k", "5", "--method", "gt", "--correspondence", *specs]
    code, stdout, stderr = cli(*args, "-o", tmp_path / "back.txt")
    assert code == 0, stderr
    back = np.loadtxt(tmp_path / "back.txt", dtype=np.int64)
    assert back.min() >= 6 and len(back) == N_VERTS
    code, stdout, stderr = cli("basis", tgt["start"], *FAST_BASIS, "-o", tmp_path / "b.h5")
    assert code == 0 and f"n={N_VERTS}," in stdout, stderr


def test_workflow_plan_accepts_a_stray_mesh_warns_once_and_checks_landmarks(tmp_path, capsys):
    """The plan (before any job): the mesh with a stray fan at its start is accepted with one
    warning line, also from the cache; a landmark vertex on the fan, or two bodies, stop it in one line."""
    from pcgau import workflow as wfc

    V, F = torus()
    folder = tmp_path / "m"
    folder.mkdir()
    write_off(folder / "a.off", V, F)
    mesh = write_off(folder / "b.off", *with_stray(torus(bend=0.1)[0], F, "start")[:2])
    base = {"bases": {"pcgau": {"q": 50}}, "k": 10, "methods": ["gt"]}
    ds = {"meshes": str(folder / "*.off"), "correspondence": "none", "landmarks": {"a": [0, 9], "b": [6, 15]}}
    cfg = dict(base, datasets={"synthetic": {"enabled": False}, "d": ds})
    for _ in range(2):  # loaded, then from the cache
        plan = wfc.make_plan(cfg, cache_file=tmp_path / "meshes.json")
        err = capsys.readouterr().err
        assert err.splitlines() == [f"pcgau warning: {mesh}: {STRAY} (1.2% of the vertices and 0.025% of the area); "
                                    f"its largest component ({N_VERTS} vertices) is used"]  # fmt: skip
        d = plan.datasets["d"]
        assert d.n == {"a": N_VERTS, "b": N_VERTS + 6} and d.used("b") == N_VERTS and d.dropped["b"] == list(range(6))
    ds["landmarks"] = {"a": [0, 9], "b": [5, 15]}
    with pytest.raises(wfc.ConfigError) as exc:
        wfc.make_plan(cfg, cache_file=tmp_path / "meshes.json")
    assert str(exc.value) == f"config datasets.d.landmarks: vertex 5 lies on a stray piece dropped from {mesh}"
    V2, F2 = torus(10, 8)
    write_off(folder / "c.off", np.vstack([V, V2 + [5.0, 0, 0]]), np.vstack([F, F2 + N_VERTS]))
    ds.pop("landmarks")
    with pytest.raises(InputError) as exc:
        wfc.make_plan(cfg, cache_file=tmp_path / "meshes.json")
    assert str(exc.value).startswith(f"{folder}/c.off: mesh is disconnected (2 components of 500, 80 vertices)")
    assert "\n" not in str(exc.value)


# ----- real meshes: the library, the command line and the workflow ----------------------------

SOURCE, TARGET = "tr_reg_080", "tr_reg_088"  # two FAUST_r test shapes without self-contact
LANDMARKS = [400, 1200, 2000, 2800, 3600, 4400]  # .vts rows


@pytest.fixture(scope="module")
def faust_stray(data_dir, tmp_path_factory):
    """The two FAUST_r shapes with their .vts, and the target also with a stray fan at the end
    and at the start of its file; {"": path, "end": path, "start": path} of the target."""
    folder = tmp_path_factory.mktemp("faust_stray")
    for name in (SOURCE, TARGET):
        V, F = load_mesh(data_dir / "faust_r" / f"{name}.off")
        vts = np.loadtxt(data_dir / "faust_r" / f"{name}.vts", dtype=np.int64) - 1
        paths = write_variants(folder, name, V, F, vts)
    return folder, paths


def test_library_gt_age_equals_that_without_the_stray_piece(faust_stray):
    from pcgau import pipeline

    folder, paths = faust_stray
    M = load_shape(folder / f"{SOURCE}.off")
    ages = {}
    for where, path in paths.items():
        with pytest.warns(MeshWarning) if where else contextlib.nullcontext():
            N = load_shape(path)
        corr = Correspondence.from_vts(folder / f"{SOURCE}.vts", path.with_suffix(".vts"), M.n_file, N.n_file)
        corr = corr.on(M, N)
        for S, T in ((M, N), (N, M)):
            c = corr if S is M else Correspondence.from_vts(path.with_suffix(".vts"), folder / f"{SOURCE}.vts",
                                                              N.n_file, M.n_file).on(N, M)  # fmt: skip
            PS, PT = pipeline.basis(S, "pcgau", k=30, q=200), pipeline.basis(T, "pcgau", k=30, q=200)
            _, p2p = pipeline.match(S, T, PS, PT, "gt", c, k=30)
            ages[where, S is M] = pipeline.evaluate(S, p2p, c)[1]
    print("library GT AGE (PC-GAU q=200, k=30):", ages)
    for forward in (True, False):
        assert ages["end", forward] == ages["", forward] == ages["start", forward] > 0


def test_cli_gt_age_and_map_equal_those_without_the_stray_piece(faust_stray):
    folder, paths = faust_stray
    ages, maps = {}, {}
    for where, path in paths.items():
        out = folder / f"cli{where}.txt"
        proc = run_pcgau("match", folder / f"{SOURCE}.off", path, "--q", "200", "--k", "30", "--method", "gt",
                         "--correspondence", folder / f"{SOURCE}.vts", path.with_suffix(".vts"), "-o", out)  # fmt: skip
        assert proc.returncode == 0, proc.stderr
        assert sum("stray piece" in ln for ln in proc.stderr.splitlines()) == (1 if where else 0)
        ages[where], maps[where] = json.loads(proc.stdout.splitlines()[-1])["age"], np.loadtxt(out, dtype=np.int64)
    print("CLI GT AGE (PC-GAU q=200, k=30):", ages)
    assert ages["end"] == ages[""] == ages["start"] > 0
    assert np.array_equal(maps["start"], np.r_[[-1] * (FAN + 1), maps[""]])


def test_workflow_runs_a_dataset_with_stray_pieces_to_its_figures(faust_stray, tmp_path):
    """One vts dataset of the source, the target and its two stray variants: the plan warns once
    per stray mesh, GT, NO17 and ZoomOut run, every AGE of a pair with a stray mesh equals that of
    the same pair without it, the maps are in the files' ids, and the figures are drawn."""
    folder, _ = faust_stray
    tgt = [TARGET, f"{TARGET}_end", f"{TARGET}_start"]
    cfg = {
        "datasets": {
            "synthetic": {"enabled": False},
            "stray": {
                "meshes": str(folder / "*.off"),
                "correspondence": "vts",
                "landmarks": LANDMARKS,
                "pairs": [[SOURCE, t] for t in tgt] + [[t, SOURCE] for t in tgt],
            },
        },
        "bases": {"pcgau": {"q": 200}},
        "k": 30,
        "no17": {"n_lb": 40, "icp": 2},
        "zoomout": {"k0": 10},
        "figures": {"pairs": 2, "format": ["png"]},
    }
    # source variants are in the folder too: only the pairs listed run
    proc = check_ok(run_snakemake(tmp_path, cfg))
    warned = [ln for ln in proc.stderr.splitlines() if "pcgau warning" in ln]
    assert len(warned) == 4 and all(STRAY in ln for ln in warned), warned  # both variants of both shapes
    pairs = tablefiles.read_csv(tmp_path / "results/tables/pairs.csv")
    age = {(r["source"], r["target"], r["basis"], r["method"]): r["age"] for r in pairs}
    assert len(age) == 6 * 2 * 3
    for basis in ("pcgau", "lb"):
        for method in ("gt", "no17", "zoomout"):
            for variant in tgt[1:]:
                assert age[SOURCE, variant, basis, method] == age[SOURCE, TARGET, basis, method] > 0
                assert age[variant, SOURCE, basis, method] == age[TARGET, SOURCE, basis, method] > 0
    print("workflow AGE:", {k: v for k, v in age.items() if k[1] == TARGET or k[0] == TARGET})
    from pcgau.io.store import read_artifact

    maps = tmp_path / "results/stray/maps"
    plain = read_artifact(maps / f"{SOURCE}__{TARGET}/lb_gt_k30.h5")[0]["p2p"]
    start = read_artifact(maps / f"{SOURCE}__{TARGET}_start/lb_gt_k30.h5")[0]["p2p"]
    assert np.array_equal(start, np.r_[[-1] * (FAN + 1), plain])
    back = read_artifact(maps / f"{TARGET}_start__{SOURCE}/lb_gt_k30.h5")[0]["p2p"]
    assert back.min() >= FAN + 1  # the source's file ids
    assert (tmp_path / "results/figures/stray/fig5_spatial.png").is_file()
    assert (tmp_path / "results/figures/stray/view3d.html").is_file()
