"""Partial shapes (issue 27.2): partial ground truth (map -1, vts 0), the coverage, cuts of the
synthetic quadruped (pcgau.synthetic.partial) and the partial method, on small meshes."""

import json

import numpy as np
import pytest

from harness import write_pair
from meshes import N_VERTS, write_ints
from pcgau import pipeline
from pcgau.errors import InputError
from pcgau.evaluation.metrics import orthonormality_error
from pcgau.geometry.correspondence import MISSING, Correspondence, landmark_pairs, read_vts
from pcgau.geometry.mesh import boundary_edges, face_areas, validate_mesh
from pcgau.geometry.shape import load_shape
from pcgau.matching.partial import slanted_path, slanted_size
from pcgau.synthetic import write_off
from pcgau.synthetic.partial import (
    KINDS,
    MIN_OVERLAP,
    REMOVE_RANGE,
    make_partial_dataset,
    partial_pairs,
    write_partial_dataset,
)

Q = 200  # Gaussians of PC-GAU on parts of about 500 vertices


@pytest.fixture(scope="module")
def parts():
    """The synthetic partial dataset: two poses at about 1000 vertices, a cut and holes of each."""
    return make_partial_dataset(seed=0, n_poses=2, resolution=1000)


@pytest.fixture(scope="module")
def folder(parts, tmp_path_factory):
    """:func:`parts` written as files (meshes at the whole's scale, .vts with 0 where removed)."""
    out = tmp_path_factory.mktemp("partial")
    shapes, removed = parts
    for name, (V, F, rows) in shapes.items():
        write_off(out / f"{name}.off", V, F)
        (out / f"{name}.vts").write_text("".join(f"{r + 1}\n" for r in rows))
    return out


def test_a_map_with_minus_one_keeps_the_points_with_a_counterpart(tmp_path):
    ids = np.arange(N_VERTS)
    ids[::4] = MISSING
    corr = Correspondence.from_map(write_ints(tmp_path / "m.txt", ids), N_VERTS, N_VERTS)
    assert np.array_equal(corr.corr_N, np.flatnonzero(ids >= 0)) and np.array_equal(corr.corr_M, ids[ids >= 0])
    assert not corr.full and corr.coverage == 0.75
    assert Correspondence.from_map(write_ints(tmp_path / "f.txt", np.arange(N_VERTS)), N_VERTS, N_VERTS).coverage == 1


def test_partial_ground_truth_with_no_matched_point_is_one_line(tmp_path):
    path = write_ints(tmp_path / "none.txt", np.full(N_VERTS, -1))
    with pytest.raises(InputError, match=r"none.txt: no target vertex has a counterpart \(every entry is -1\)$"):
        Correspondence.from_map(path, N_VERTS, N_VERTS)
    a = write_ints(tmp_path / "a.vts", np.r_[np.arange(1, 51), np.zeros(50, int)])
    b = write_ints(tmp_path / "b.vts", np.r_[np.zeros(50, int), np.arange(1, 51)])
    with pytest.raises(InputError, match=r"b.vts: no template point in common with .*a.vts \(partial ground truth"):
        Correspondence.from_vts(a, b, N_VERTS, N_VERTS)
    with pytest.raises(InputError, match=r"z.vts: no template point on the shape \(every line is 0\)$"):
        read_vts(write_ints(tmp_path / "z.vts", np.zeros(10, int)))


def test_id_files_read_with_a_byte_order_mark_or_as_one_row(tmp_path):
    """A .vts saved by a Windows editor (UTF-8 with a byte-order mark) or as one row of ids reads
    as the same ids; a file of pairs is refused, naming its first line."""
    plain = read_vts(write_ints(tmp_path / "a.vts", np.array([3, 1, 2])))
    (tmp_path / "bom.vts").write_bytes(b"\xef\xbb\xbf3\r\n1\r\n2\r\n")
    (tmp_path / "row.vts").write_text("3 1 2\n")
    assert plain.tolist() == [2, 0, 1]
    assert read_vts(tmp_path / "bom.vts").tolist() == read_vts(tmp_path / "row.vts").tolist() == plain.tolist()
    (tmp_path / "pairs.vts").write_text("3 3\n1 1\n")
    with pytest.raises(InputError, match="line 1 holds 2 values"):
        read_vts(tmp_path / "pairs.vts")


def test_vts_rows_missing_on_either_shape_are_left_out(tmp_path):
    a = write_ints(tmp_path / "a.vts", np.r_[np.arange(1, 81), np.zeros(20, int)])
    b = write_ints(tmp_path / "b.vts", np.r_[np.zeros(10, int), np.arange(11, 101)])
    corr = Correspondence.from_vts(a, b, N_VERTS, N_VERTS)
    assert np.array_equal(corr.rows, np.arange(10, 80)) and corr.n_rows == 100
    assert np.array_equal(corr.corr_M, np.arange(10, 80)) and np.array_equal(corr.corr_N, np.arange(10, 80))
    assert corr.coverage == pytest.approx(70 / 90)  # of the target's 90 rows, 70 are on the source
    with pytest.raises(InputError, match="^landmarks: vts row 5 has no counterpart"):
        corr.landmarks([20, 5])


def test_cli_reads_partial_maps_and_refuses_bad_ones_in_one_line(cli, tmp_path):
    src, tgt = write_pair(tmp_path)
    ids = np.arange(N_VERTS)
    ids[::2] = -1
    good = write_ints(tmp_path / "half.txt", ids)
    code, out, err = cli("match", src, tgt, "--basis", "lb", "--method", "gt", "--correspondence", "map", good)
    assert code == 0, err
    result = json.loads(out.strip().splitlines()[-1])
    assert result["coverage"] == 0.5 and result["age"] < 0.05
    for values, problem in [
        (np.r_[ids[:-1], N_VERTS], f"map indices must be 0-based source vertex ids in 0..{N_VERTS - 1}"),
        (np.r_[ids[:-1], -2], "or -1 for no counterpart (found -2.."),
        (np.full(N_VERTS, -1), "no target vertex has a counterpart (every entry is -1)"),
    ]:
        bad = write_ints(tmp_path / "bad.txt", values)
        code, out, err = cli("match", src, tgt, "--basis", "lb", "--method", "gt", "--correspondence", "map", bad)
        lines = err.strip().splitlines()
        assert code == 2 and out == "" and lines[-1].startswith(f"pcgau: error: {bad}: ") and problem in lines[-1]
        assert sum(line.startswith("pcgau: error:") for line in lines) == 1 and "Traceback" not in err


def test_cuts_remove_20_to_60_percent_and_keep_the_ground_truth(parts):
    shapes, removed = parts
    assert sorted(removed) == ["pose0-cut", "pose0-holes", "pose1-cut", "pose1-holes"]
    for name, share in removed.items():
        V, F, rows = shapes[name]
        W, G, whole_rows = shapes[name.split("-")[0]]
        assert REMOVE_RANGE[0] <= share <= REMOVE_RANGE[1]
        assert share == pytest.approx(1 - face_areas(V, F).sum() / face_areas(W, G).sum())
        assert face_areas(W, G).sum() == pytest.approx(1.0)  # the whole at unit area, the part at its scale
        kept = rows >= 0
        assert 0.3 < kept.mean() < 0.85
        # a kept template point is at the same position as on the whole shape
        assert np.allclose(V[rows[kept]], W[whole_rows[kept]])
        assert len(boundary_edges(F)) > 0
        validate_mesh(V, F, name)  # a cut's boundary is accepted


def test_bases_on_a_cut_are_orthonormal_in_its_mass(folder):
    S = load_shape(folder / "pose0-cut.off", scale="file", warn=False)
    whole = load_shape(folder / "pose0.off", scale="file", warn=False)
    assert S.mass.sum() == pytest.approx(1 - 0.4713, abs=1e-3) and whole.mass.sum() == pytest.approx(1.0)
    assert load_shape(folder / "pose0-cut.off", warn=False).mass.sum() == pytest.approx(1.0)  # unit area by default
    for kind, params in (("pcgau", {"q": Q}), ("lb", {})):
        Phi = pipeline.basis(S, kind, k=30, **params)
        assert orthonormality_error(Phi, S.mass) < 1e-8


def test_pairs_stay_within_a_class_and_overlap():
    names = ["dog0", "dog1", "cat0", "cat1", "cat2"]
    R = np.arange(100)
    rows = {
        f"{n}-{k}": np.where(R < 60, R, -1) if k == "cut" else np.where(R >= 30, R, -1) for n in names for k in KINDS
    }
    rows["cat1-holes"] = np.where(R >= 90, R, -1)  # 10 points: it shares too few with a cut (and a cut with it)
    pairs = partial_pairs(names, rows)
    assert ("dog1", "dog0-cut") in pairs["full"] and ("cat0", "cat2-holes") in pairs["full"]
    assert len(pairs["full"]) == 10 and all(a[:3] == b[:3] for case in pairs.values() for a, b in case)
    # a cut has 30 of a hole's 70 points (43%): the next cut instead; a hole has 30 of a cut's 60 (50%)
    assert ("dog0-cut", "dog1-cut") in pairs["partial"] and ("dog0-holes", "dog1-cut") in pairs["partial"]
    assert len(pairs["partial"]) == 9 and "cat1-holes" not in [a for a, _ in pairs["partial"]]
    for a, b in pairs["partial"]:
        on_b = rows[b] >= 0
        assert np.mean(rows[a][on_b] >= 0) >= MIN_OVERLAP


def test_slanted_sizes_follow_the_area_ratio():
    assert slanted_size(60, 0.5) == (30, 60) and slanted_size(60, 2.0) == (60, 30) and slanted_size(60, 1) == (60, 60)
    path = slanted_path((10, 20), (30, 60))
    assert path[-1] == (30, 60) and len(path) == 40
    assert all(0 <= b[0] - a[0] <= 1 and b[1] - a[1] == 1 for a, b in zip([(10, 20)] + path, path))


def test_partial_method_beats_the_square_methods_on_a_synthetic_cut(folder):
    M = load_shape(folder / "pose1.off", scale="file", warn=False)
    N = load_shape(folder / "pose0-cut.off", scale="file", warn=False)
    corr = Correspondence.from_vts(folder / "pose1.vts", folder / "pose0-cut.vts", M.n, N.n)
    lm = landmark_pairs({"fps": 6}, corr, M, N)
    for kind, params in (("pcgau", {"q": Q}), ("lb", {})):
        PM, PN = pipeline.basis(M, kind, k=30, **params), pipeline.basis(N, kind, k=30, **params)
        age = {}
        for m in ("no17", "partial"):
            C, p2p = pipeline.match(M, N, PM, PN, m, corr=corr, landmarks=lm, k=30, k0=10, n_lb=50)
            age[m] = pipeline.evaluate(M, p2p, corr)[1]
        rows = slanted_size(30, N.mass.sum() / M.mass.sum())[0]
        print(kind, age)
        assert not C[rows:].any() and C[:rows].any()  # the slanted block only
        assert age["partial"] < age["no17"]


def test_write_partial_dataset_writes_meshes_ground_truth_and_pairs(tmp_path, parts):
    shapes, _ = parts
    whole = {n: shapes[n] for n in ("pose0", "pose1")}
    names = write_partial_dataset(tmp_path, whole, seed=1)
    assert len(names) == 6 and (tmp_path / "pairs_all.txt").read_text().count("\n") == 8
    rows = read_vts(tmp_path / "pose1-holes.vts")
    assert (rows == MISSING).any() and len(rows) == len(shapes["pose1"][2])


def test_the_workflow_plans_a_partial_dataset_at_its_files_scale(folder):
    from harness import merged
    from pcgau import workflow as wfc

    ds = {"meshes": str(folder / "*.off"), "correspondence": "vts", "scale": "file", "methods": ["gt", "partial"]}
    ds["pairs"] = [["pose1", "pose0-cut"], ["pose0-cut", "pose1-holes"]]
    config = {"bases": {"pcgau": {"q": Q}}, "k": 30, "datasets": {"synthetic": {"enabled": False}, "p": ds}}
    plan = wfc.make_plan(merged(config))
    assert plan.datasets["p"].scale == "file" and plan.datasets["p"].methods == ["gt", "partial"]
    with pytest.raises(wfc.ConfigError) as exc:
        wfc.make_plan(merged(dict(config, datasets={"synthetic": {"enabled": False}, "p": dict(ds, scale="x")})))
    assert "datasets.p.scale" in str(exc.value) and "\n" not in str(exc.value)


def test_gt_on_two_overlapping_parts_is_fitted_on_the_source(folder):
    from pcgau.matching import fmaps
    from pcgau.matching.p2p import p2p_from_fmap

    M = load_shape(folder / "pose0-cut.off", scale="file", warn=False)
    N = load_shape(folder / "pose1-holes.off", scale="file", warn=False)
    corr = Correspondence.from_vts(folder / "pose0-cut.vts", folder / "pose1-holes.vts", M.n, N.n)
    assert corr.partial and corr.coverage < 0.9
    PM, PN = pipeline.basis(M, "lb", k=30), pipeline.basis(N, "lb", k=30)
    C, p2p = pipeline.match(M, N, PM, PN, "gt", corr=corr, k=30)
    assert np.allclose(C, fmaps.fmap_from_pairs_on_source(corr.corr_M, corr.corr_N, PM, PN))
    target_side = p2p_from_fmap(fmaps.fmap_from_pairs(corr.corr_M, corr.corr_N, PM, PN), PM, PN)
    print(pipeline.evaluate(M, p2p, corr)[1], pipeline.evaluate(M, target_side, corr)[1])
    assert pipeline.evaluate(M, p2p, corr)[1] < pipeline.evaluate(M, target_side, corr)[1]


def _exact_map(corr, n_N):
    """The ground truth of a part matched to its whole as a point-wise map N -> M (every vertex of
    N has its counterpart)."""
    p2p = np.full(n_N, -1)
    p2p[corr.corr_N] = corr.corr_M
    assert (p2p >= 0).all()
    return p2p


@pytest.mark.parametrize("part", ["pose0-cut", "pose0-holes"])
def test_overlap_indicator_is_high_on_the_part_and_low_off_it(folder, part):
    from pcgau.geometry.laplacian import mass_vector
    from pcgau.matching.partial import overlap_indicator

    M = load_shape(folder / "pose1.off", scale="file", warn=False)
    N = load_shape(folder / f"{part}.off", scale="file", warn=False)
    corr = Correspondence.from_vts(folder / "pose1.vts", folder / f"{part}.vts", M.n, N.n)
    on = np.zeros(M.n, bool)
    on[corr.corr_M] = True
    assert 0.3 < on.mean() < 0.7  # the synthetic whole's vertices all carry a template point
    for kind, params in (("pcgau", {"q": Q}), ("lb", {})):
        v = overlap_indicator(_exact_map(corr, N.n), pipeline.basis(M, kind, k=30, **params), N.mass)
        a = mass_vector(M.mass)
        print(kind, v[on].mean(), v[~on].mean(), (a * v).sum() / mass_vector(N.mass).sum())
        assert v.min() >= 0 and v.max() <= 1
        assert v[on].mean() > 0.85 and v[~on].mean() < 0.1  # measured: 0.88-0.91 and 0.03-0.08
        assert np.mean(v[on] > 0.5) > 0.9 and np.mean(v[~on] < 0.5) > 0.9
        assert abs((a * v).sum() / mass_vector(N.mass).sum() - 1) < 0.1  # about N's area


def test_the_indicator_option_changes_the_map_and_keeps_the_slanted_block(folder):
    M = load_shape(folder / "pose1.off", scale="file", warn=False)
    N = load_shape(folder / "pose0-cut.off", scale="file", warn=False)
    corr = Correspondence.from_vts(folder / "pose1.vts", folder / "pose0-cut.vts", M.n, N.n)
    lm = landmark_pairs({"fps": 6}, corr, M, N)
    paper = pipeline.BASIS_PRESETS["paper"]  # a basis where the indicator moves the map (measured)
    PM, PN = pipeline.basis(M, "pcgau", k=30, q=Q, **paper), pipeline.basis(N, "pcgau", k=30, q=Q, **paper)
    args = dict(corr=corr, landmarks=lm, k=30, k0=10, n_lb=50)
    C0, p0 = pipeline.match(M, N, PM, PN, "partial", **args)
    assert np.array_equal(p0, pipeline.match(M, N, PM, PN, "partial", indicator=0, **args)[1])
    C2, p2 = pipeline.match(M, N, PM, PN, "partial", indicator=2, **args)
    rows = slanted_size(30, N.mass.sum() / M.mass.sum())[0]
    assert not C2[rows:].any() and C2[:rows].any()
    assert (p2 != p0).sum() > 0.05 * N.n
    with pytest.raises(InputError, match="indicator"):
        pipeline.match(M, N, PM, PN, "partial", indicator=-1, **args)


# a generated partial dataset through the workflow: a part matched to a whole, two parts
CUTS = {
    "datasets": {
        "synthetic": {"enabled": False},
        "cuts": {
            "generate": {"partial": True, "seed": 0, "n_poses": 2, "resolution": 1000},
            "landmarks": {"fps": 6},
            "pairs": [["pose1", "pose0-cut"], ["pose0-cut", "pose1-holes"]],
            "methods": ["partial"],
        },
    },
    "bases": {"pcgau": {"q": 150, "sigma": 0.05, "normalize": True}},
    "k": 20,
    "no17": {"n_lb": 40, "icp": 2, "start": "own"},
    "figures": {"atoms": [1, 2, 5]},
}


def test_a_generated_partial_dataset_is_planned_with_its_parts_at_file_scale():
    from harness import merged
    from pcgau import workflow as wfc

    config = merged(dict(CUTS, datasets={"synthetic": {"enabled": False}, "cuts": {"generate": {"partial": True}}}))
    ds = wfc.make_plan(config, check_meshes=False).datasets["cuts"]
    assert ds.shapes == sorted([f"pose{i}{k}" for i in range(4) for k in ("", "-cut", "-holes")])
    assert ds.scale == "file" and ds.generate["n_remeshed"] == 0
    assert ds.pairs[:2] == [("pose1", "pose0-cut"), ("pose1", "pose0-holes")] and len(ds.pairs) == 8
    bad = {"synthetic": {"enabled": False}, "cuts": {"generate": {"partial": True, "n_remeshed": 1}}}
    with pytest.raises(wfc.ConfigError, match=r"datasets.cuts.generate.n_remeshed"):
        wfc.make_plan(merged(dict(CUTS, datasets=bad)), check_meshes=False)


@pytest.mark.slow
def test_workflow_runs_a_generated_partial_dataset_to_the_tables_and_the_report(tmp_path):
    from harness import check_ok, run_snakemake
    from pcgau.io import tablefiles

    check_ok(run_snakemake(tmp_path, CUTS))
    check_ok(run_snakemake(tmp_path, CUTS, "--report", "report.html"))
    # the coverage of each pair from the generated ground truth: the target's template points on the source too
    meshes = tmp_path / "results/cuts/meshes"
    coverage = {}
    for a, b in CUTS["datasets"]["cuts"]["pairs"]:
        rows_a, rows_b = (read_vts(meshes / f"{s}.vts") for s in (a, b))
        coverage[(a, b)] = np.mean(rows_a[rows_b != MISSING] != MISSING)
    assert coverage[("pose1", "pose0-cut")] == 1 and 0.5 < coverage[("pose0-cut", "pose1-holes")] < 0.9
    pairs = tablefiles.read_csv(tmp_path / "results/tables/pairs.csv")
    assert sorted((r["basis"], r["source"], r["target"]) for r in pairs if r["method"] == "partial") == sorted(
        (b, a, t) for b in ("pcgau", "lb") for a, t in coverage
    )
    for r in pairs:
        assert r["coverage"] == pytest.approx(coverage[(r["source"], r["target"])], abs=1e-12)
        assert np.isfinite(r["age"]) and 0 < r["age"] < 0.3  # measured: 0.04-0.16 (unit area of the whole)
    t2 = tablefiles.read_csv(tmp_path / "results/tables/table2.csv")
    assert [(r["method"], r["pairs"]) for r in t2] == [("partial", 2)]
    columns = list(t2[0])
    assert columns[columns.index("coverage") + 1] == "age_pcgau"  # beside the error
    assert t2[0]["coverage"] == pytest.approx(np.mean(list(coverage.values())))
    for b in ("pcgau", "lb"):
        assert t2[0][f"age_{b}"] == pytest.approx(np.mean([r["age"] for r in pairs if r["basis"] == b]))
    page = (tmp_path / "results/tables/table2.html").read_text()
    assert page.index("<th>coverage</th>") < page.index("<th>age_pcgau</th>")
    assert "table2.html" in (tmp_path / "report.html").read_text()
    _check_the_cut_figure(tmp_path)


def _check_the_cut_figure(run):
    """The "Atoms at a cut" figure is drawn from the run's files: both targets have a rim, LB's residual is
    highest at it, and the figure's numbers are those of the library on the same files."""
    import os

    from harness import merged
    from pcgau import registry
    from pcgau import workflow as wfc
    from pcgau.evaluation.span import atom_residuals, slanted_rank
    from pcgau.figures.cut import residuals
    from pcgau.io.artifacts import read_basis, read_shape
    from pcgau.io.store import read_artifact

    assert (run / "results/figures/cuts/cut.png").stat().st_size > 10_000
    here = os.getcwd()
    os.chdir(run)
    try:
        plan = wfc.make_plan(merged(CUTS), check_meshes=False)
        inp, f = registry.figure("cut").inputs(plan, "cuts"), plan.figure_params("cuts")
        per_atom, bands, bounded = residuals(inp, f)
        assert bounded == 2 and set(per_atom) == set(bands) == {"PC-GAU", "LB"}
        assert np.isfinite(bands["LB"][0]) and bands["LB"][0] == np.nanmax(bands["LB"])
        rows = []
        for i in range(2):
            M, N = read_shape(inp["sources"][i]), read_shape(inp["targets"][i])
            gt = read_artifact(inp["gt"][i])[0]
            PM, PN = (read_basis(inp[f"{side}_lb"][i], 20)[0] for side in ("src", "tgt"))
            r = slanted_rank(20, M.mass.sum(), N.mass.sum())
            rows.append(atom_residuals(PM, PN, gt["corr_M"], gt["corr_N"], N.mass, r).per_atom)
        assert len(rows[0]) < 20  # a part to a whole: r below k
        n = min(map(len, rows))
        np.testing.assert_allclose(per_atom["LB"][:n], np.mean([x[:n] for x in rows], axis=0), rtol=1e-12)
    finally:
        os.chdir(here)


def test_a_part_keeps_the_rows_its_whole_lacks_missing():
    from pcgau.synthetic.partial import partial_vts

    # the whole (3 vertices) lacks template row 1; the part drops vertex 0 and keeps 1 and 2
    rows = partial_vts(np.array([2, MISSING, 0]), np.array([1, 2]), 3)
    assert rows.tolist() == [1, MISSING, MISSING]  # row 1 is not the part's last vertex
