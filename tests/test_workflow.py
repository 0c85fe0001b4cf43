"""The Snakemake workflow: config checks, tables, and end-to-end runs in temporary folders.

Each run calls ``python -m snakemake --snakefile <repo>/Snakefile --directory <tmp>`` with a
small config (:func:`harness.run_snakemake`), so the repository itself is never written to.
Runs on the real meshes use the ``data_dir`` fixture (``PCGAU_DATA``; skipped when missing
unless ``PCGAU_REQUIRE_DATA=1``).
"""

import base64
import html
import json
import math
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
import yaml
from PIL import Image

from harness import DEFAULT_CONFIG, REPO, SNAKEFILE, TABLES, check_ok, merged, run_snakemake
from pcgau import workflow as wfc
from pcgau.errors import InputError
from pcgau.evaluation import relative, tables
from pcgau.io import tablefiles
from pcgau.workflow.report import job_stats

# A tiny synthetic experiment: 3 shapes of ~1000 vertices, 2 pairs, all three methods.
TINY = {
    "datasets": {
        "synthetic": {
            "generate": {"seed": 0, "n_poses": 2, "n_remeshed": 1, "resolution": 1000},
            "landmarks": {"fps": 6},
            "pairs": [["pose0", "pose1"], ["pose1", "remesh0"]],
        }
    },
    "bases": {"pcgau": {"q": 150, "sigma": 0.05, "normalize": True}},
    "k": 20,
    "no17": {"n_lb": 40, "icp": 2, "start": "own"},  # the auto paths: test_second_path_auto_reruns_...
    "zoomout": {"k0": 10, "upsample": "own", "init": "k0"},
    "figures": {"atoms": [1, 2, 5]},
}


def planned_jobs(workdir, config):
    """Rule -> job count of a dry run (the "Job stats" table), {} when nothing is to be done."""
    proc = check_ok(run_snakemake(workdir, config, "--dry-run", "--quiet", "rules"))
    return job_stats(proc.stdout + proc.stderr)


def with_datasets(base, **datasets):
    """``base`` with the default synthetic dataset switched off and ``datasets`` added."""
    cfg = {k: v for k, v in base.items() if k != "datasets"}
    cfg["datasets"] = {"synthetic": {"enabled": False}, **datasets}
    return cfg


# ----- the plan, without Snakemake ---------------------------------------------------------------


@pytest.fixture(scope="module")
def tiny_meshes(tmp_path_factory):
    """Three small synthetic meshes with .vts files, as a user would bring them."""
    from pcgau.synthetic import write_dataset

    out = tmp_path_factory.mktemp("meshes")
    write_dataset(out, seed=1, n_poses=2, n_remeshed=1, resolution=1000)
    return out


def test_default_plan_is_the_synthetic_experiment():
    plan = wfc.make_plan(DEFAULT_CONFIG)
    assert list(plan.datasets) == ["synthetic"]
    ds = plan.datasets["synthetic"]
    assert ds.kind == "synthetic" and ds.correspondence == "vts"
    assert ds.methods == ["gt", "no17", "zoomout"]
    assert any(t.startswith("remesh") for _, t in ds.pairs) and any(s.startswith("remesh") for s, _ in ds.pairs)
    assert (
        [st.slug for st in plan.bases["pcgau"]] == ["pcgau_q1000_s0.03_n1"]
        and plan.ks == [60]
        and plan.lb_k("synthetic") == 200
    )
    assert plan.basis_slugs() == ["pcgau_q1000_s0.03_n1", "lb"] and plan.display_order == ["pcgau", "lb"]
    assert (
        plan.reference_basis == "lb"
        and plan.basis_file("synthetic", "pose0", "lb") == "results/synthetic/bases/pose0/lb_k200.h5"
    )
    assert "results/tables/table2.csv" in plan.targets()


def test_sigma_only_config_changes_sigma_only():
    a, b = wfc.make_plan(DEFAULT_CONFIG), wfc.make_plan(merged({"bases": {"pcgau": {"sigma": 0.07}}}))
    assert [p.params["sigma"] for p in b.bases["pcgau"]] == [0.07] and [p.params["q"] for p in b.bases["pcgau"]] == [
        1000
    ]
    assert a.ks == b.ks and a.datasets["synthetic"].pairs == b.datasets["synthetic"].pairs
    # the files of every stage upstream of PC-GAU keep their paths
    assert a.basis_file("synthetic", "pose0", "lb") == b.basis_file("synthetic", "pose0", "lb")
    assert a.basis_file("synthetic", "pose0", a.bases["pcgau"][0].slug) != b.basis_file(
        "synthetic", "pose0", b.bases["pcgau"][0].slug
    )


def test_figure_files_formats_and_pairs():
    """Every figure is a PNG and, per figures.format, a PDF or SVG beside it (outputs of the same
    job); Figure 1 is one file per pair, for the first figures.pairs pairs (default 6) or all."""
    plan = wfc.make_plan(DEFAULT_CONFIG)
    pairs = plan.datasets["synthetic"].pairs
    assert plan.figure_formats == ["png", "pdf"] and plan.figure_dpi == 200 and plan.figure_pairs("synthetic") == pairs
    files = plan.figure_files()
    fig1 = [f for f in files if "/fig1_transfer" in f]
    assert fig1 == [
        f"results/figures/synthetic/fig1_transfer_{a}__{t}.{ext}" for a, t in pairs for ext in ("png", "pdf")
    ]
    assert (
        all(f[:-4] + ".pdf" in files for f in files if f.endswith(".png"))
        and len(files) == 2 * (len(pairs) + 5 + 1 + 1) + 1  # Figures 2, 4, 5, locality, the cut; 2 of the rules
    )
    assert files[-1] == "results/figures/synthetic/view3d.html"  # the 3D view: one HTML file, no other format
    outputs = plan.dataset_figure_outputs(
        "synthetic"
    )  # the rule's: the PNG under the item's key, the PDF under <key>_pdf
    assert [(k, p) for k, p, *_ in outputs][:2] == [
        ("fig1_transfer_0", "results/figures/{dataset}/fig1_transfer_pose0__pose1.png"),
        ("fig1_transfer_0_pdf", "results/figures/{dataset}/fig1_transfer_pose0__pose1.pdf"),
    ]
    params = plan.figure_params("synthetic")
    assert params["items"][0] == ["fig1_transfer_0", "fig1_transfer", list(pairs[0])] and params["dpi"] == 200
    inputs = plan.dataset_figure_inputs("synthetic")
    assert inputs["fig1_transfer_3__target"] == plan.path("shape", dataset="synthetic", shape=pairs[3][1])
    two = wfc.make_plan(merged({"figures": {"pairs": 2, "format": "svg", "dpi": 300}}))
    assert two.figure_pairs("synthetic") == pairs[:2] and two.figure_formats == ["png", "svg"] and two.figure_dpi == 300
    assert [f for f in two.figure_files() if "/fig1_transfer" in f] == [
        f"results/figures/synthetic/fig1_transfer_{a}__{t}.{ext}" for a, t in pairs[:2] for ext in ("png", "svg")
    ]
    png_only = wfc.make_plan(merged({"figures": {"format": ["png"], "pairs": "all"}}))
    assert [f for f in png_only.figure_files() if not f.endswith(".png")] == ["results/figures/synthetic/view3d.html"]
    assert png_only.figure_pairs("synthetic") == pairs


def test_figure_1_and_the_3d_view_read_the_maps_of_every_method_of_the_dataset():
    """Figure 1 and the 3D view get the maps (and errors) of each method the dataset runs, in its
    order, named from the registry; a dataset that runs fewer methods gets those alone."""
    plan = wfc.make_plan(DEFAULT_CONFIG)
    pairs = plan.datasets["synthetic"].pairs
    pc = plan.bases["pcgau"][0].slug
    assert plan.figure_methods("synthetic") == [
        {"name": "gt", "label": "GT"},
        {"name": "no17", "label": "NO17"},
        {"name": "zoomout", "label": "ZoomOut"},
    ]
    assert plan.figure_params("synthetic")["methods"] == plan.view3d_params("synthetic")["methods"]
    inputs = plan.dataset_figure_inputs("synthetic")
    for m in ("gt", "no17", "zoomout"):
        for kind, prefix in (("fmap", "map"), ("pair_metrics", "err")):
            for b, slug in (("pcgau", pc), ("lb", "lb")):
                path = dict(dataset="synthetic", source=pairs[1][0], target=pairs[1][1], basis=slug, method=m, k=60)
                assert inputs[f"fig1_transfer_1__{m}__{prefix}_{b}"] == plan.path(kind, **path)
                assert plan.view3d_inputs("synthetic")[f"{m}__{prefix}_{b}"] == [
                    plan.path(kind, **dict(path, source=a, target=t)) for a, t in pairs
                ]
    one = wfc.make_plan(merged({"datasets": {"synthetic": {"methods": ["zoomout"]}}}))
    assert [m["name"] for m in one.view3d_params("synthetic")["methods"]] == ["zoomout"]
    assert {k.split("__")[0] for k in one.view3d_inputs("synthetic") if k != "shapes"} == {"zoomout"}
    # the 3D view's memory grows with its maps: every basis by every method
    assert one.view3d_mem_mb("synthetic") < plan.view3d_mem_mb("synthetic")


def test_figures_are_named_as_their_captions_name_them():
    """Each figure's label in the report (a registered figure's title, or the workflow's
    RULE_FIGURES) is the bold head of its caption, up to its colon; every figure of the run has one."""
    from pcgau import registry
    from pcgau.workflow.figures import RULE_FIGURES

    titles = dict(RULE_FIGURES, **{f.name: f.title for f in registry.figures()})
    assert set(titles) == {"fig1_transfer", "fig2_atoms", "fig4_dirichlet", "fig5_spatial", "locality", "cut"} | set(
        RULE_FIGURES
    )
    for name, title in titles.items():
        caption = REPO / (registry.figure(name).caption if name not in RULE_FIGURES else f"reports/captions/{name}.rst")
        head = re.search(r"\*\*(.+?)\*\*", caption.read_text(), re.S).group(1)
        assert re.sub(r"\s+", " ", head).startswith(title.split(":")[0].replace(" {param}", "")), (name, head)


@pytest.mark.slow
def test_grid_and_pairs(tiny_meshes):
    cfg = with_datasets(
        {
            "bases": {"pcgau": {"q": [100, 200], "sigma": [0.03, 0.05], "normalize": True}},
            "k": [10, 20],
            "zoomout": {"k0": 10},
        },
        mine={"meshes": str(tiny_meshes / "*.off"), "correspondence": "vts", "pairs": {"random": 3, "seed": 1}},
    )
    plan = wfc.make_plan(cfg)
    assert len(plan.bases["pcgau"]) == 4 and plan.kmax == 20 and set(plan.swept()) == {"q", "sigma", "k"}
    assert plan.sweep_params("sigma") == {
        "basis": "pcgau",
        "param": "sigma",
        "k": 10,
        "reference": {"pcgau": {"q": 100, "sigma": 0.03, "normalize": True, "geodesics": "auto"}, "lb": {}},
    }
    ds = plan.datasets["mine"]
    assert len(ds.pairs) == 3 and len(set(ds.pairs)) == 3 and all(a != b for a, b in ds.pairs)
    # no landmarks: NO17 and ZoomOut from WKS alone, with a note
    assert ds.n["pose0"] > 200 and ds.methods == ["gt", "no17", "zoomout"]
    assert any("NO17 and ZoomOut without landmarks" in n for n in ds.notes)
    assert len(plan.map_files("mine")) == 3 * 5 * 3 * 2
    all_pairs = wfc.make_plan(
        with_datasets(
            {"bases": {"pcgau": {"q": 100}}, "k": 20},
            mine={"meshes": str(tiny_meshes / "*.off"), "correspondence": "vts"},
        )
    )
    assert len(all_pairs.datasets["mine"].pairs) == 6
    # a shape in no pair gets no basis, no per-shape metrics and no place in the figures
    shapes = all_pairs.datasets["mine"].shapes
    one = wfc.make_plan(
        with_datasets(
            {"bases": {"pcgau": {"q": 100}}, "k": 20},
            mine={"meshes": str(tiny_meshes / "*.off"), "correspondence": "vts", "pairs": [[shapes[2], shapes[1]]]},
        )
    )
    metric_shapes = {Path(p).parent.name for p in one.shape_metric_files("mine")}
    assert metric_shapes == {shapes[1], shapes[2]} and len(one.shape_metric_files("mine")) == 2 * 2
    assert one.reference_shape("mine") == shapes[1]
    assert one.datasets["mine"].template_files() == [one.datasets["mine"].vts(s) for s in shapes[1:]]
    assert not any(f"/{shapes[0]}/" in str(v) for v in one.dataset_figure_inputs("mine").values())


@pytest.mark.parametrize(
    "change, message",
    [
        ({"k": 200, "bases": {"pcgau": {"q": 100}}}, "config k: k=200 exceeds q=100"),
        ({"zoomout": {"k0": 90}}, "config zoomout.k0"),
        ({"datasets": {"mine": {"meshes": "/nonexistent/*.off", "correspondence": "identity"}}}, "matches no file"),
        (
            {"datasets": {"mine": {"meshes": "MESHES", "correspondence": "identity"}}},
            "identity needs the same vertices on every shape",
        ),
        (
            {"datasets": {"mine": {"meshes": "MESHES", "correspondence": "vts", "pairs": [["pose0", "nope"]]}}},
            "unknown shape 'nope'",
        ),
        (
            {
                "datasets": {
                    "mine": {"meshes": "MESHES", "correspondence": "map", "maps": "/nonexistent/{source}_{target}"}
                }
            },
            "no map file",
        ),
        (
            {"datasets": {"mine": {"meshes": "MESHES", "correspondence": "none", "landmarks": {"fps": 4}}}},
            "needs a correspondence",
        ),
        (
            {"datasets": {"mine": {"meshes": "MESHES", "correspondence": "none", "landmarks": [5, 100000]}}},
            "out of range",
        ),
        ({"datasets": {"mine": {"meshes": "MESHES"}}}, "correspondence: missing"),
        ({"datasets": {"synthetic": {"enabled": False}}}, "no dataset enabled"),
    ],
)
def test_bad_configs_raise_one_line(tiny_meshes, change, message):
    change = yaml.safe_load(yaml.safe_dump(change).replace("MESHES", str(tiny_meshes / "*.off")))
    with pytest.raises(wfc.ConfigError) as exc:
        wfc.make_plan(merged(change))
    assert message in str(exc.value) and "\n" not in str(exc.value)


def test_identity_needs_one_connectivity(tmp_path):
    """Equal vertex counts, other triangles: refused, naming both files (it gave a meaningless
    ground-truth AGE of about 0.26 with no warning); reordered faces are the same connectivity."""
    from meshes import torus, torus_renumbered, write_off

    V, F = torus()
    a = write_off(tmp_path / "a.off", V, F)
    write_off(tmp_path / "b.off", torus(bend=0.1)[0], np.roll(F[::-1], 1, axis=1))
    cfg = with_datasets(
        {"bases": {"pcgau": {"q": 100}}, "k": 20},
        mine={"meshes": str(tmp_path / "*.off"), "correspondence": "identity"},
    )
    assert wfc.make_plan(cfg, cache_file=tmp_path / "cache.json").datasets["mine"].pairs == [("a", "b"), ("b", "a")]
    c = write_off(tmp_path / "c.off", *torus_renumbered())
    with pytest.raises(wfc.ConfigError) as exc:
        wfc.make_plan(cfg, cache_file=tmp_path / "cache.json")
    assert str(exc.value) == (
        f"config datasets.mine.correspondence: identity needs one connectivity: {a} and {c} have "
        "500 vertices each but share 0% of their triangles; give vts or map files instead"
    )
    # a few triangles more (non-manifold fins) on the same vertices: accepted, with a note
    from meshes import write_odd_mesh

    (tmp_path / "c.off").unlink()
    fins = write_odd_mesh(tmp_path, "fins")
    plan = wfc.make_plan(
        with_datasets(
            {"bases": {"pcgau": {"q": 100}}, "k": 20},
            mine={"meshes": str(tmp_path / "*.off"), "correspondence": "identity"},
        ),
        cache_file=tmp_path / "cache.json",
        warn=False,
    )
    assert any(note.startswith(f"identity: {fins} shares 99.") for note in plan.datasets["mine"].notes), plan.datasets[
        "mine"
    ].notes
    fins.unlink()
    # unequal counts name the files too
    write_off(tmp_path / "c.off", *torus(20, 15))
    with pytest.raises(wfc.ConfigError, match=f"{a} has 500, {c} has 300"):
        wfc.make_plan(cfg, cache_file=tmp_path / "cache.json")


def test_mesh_names_all_bad_ones_in_one_line_and_any_alphabet(tmp_path):
    """A space, '__' or a leading '_' in mesh names is refused for all of them at once (they were
    refused one at a time); letters of other alphabets are names, through Snakemake too."""
    from meshes import torus, write_off

    for name in ("a b", "x__y", "_lead", "löwe", "кот", "ok"):
        write_off(tmp_path / f"{name}.off", *torus())
    cfg = with_datasets(
        {"bases": {"pcgau": {"q": 100}}, "k": 20},
        mine={"meshes": str(tmp_path / "*.off"), "correspondence": "identity"},
    )
    with pytest.raises(wfc.ConfigError) as exc:
        wfc.make_plan(cfg, check_meshes=False)
    msg = str(exc.value)
    assert msg.startswith("config datasets.mine.meshes: mesh names ") and "\n" not in msg
    assert all(f"{n!r} ({tmp_path / (n + '.off')})" in msg for n in ("a b", "x__y", "_lead")), msg
    assert "löwe" not in msg and "кот" not in msg and "no '__'" in msg
    for name in ("a b", "x__y", "_lead"):
        (tmp_path / f"{name}.off").unlink()
    assert wfc.make_plan(cfg, check_meshes=False).datasets["mine"].shapes == ["löwe", "ok", "кот"]  # file-name order
    work = tmp_path / "run"
    targets = [f"results/mine/shapes/{n}.h5" for n in ("löwe", "кот")]
    check_ok(run_snakemake(work, cfg, *targets))
    assert all((work / t).is_file() for t in targets)


def test_random_pairs_are_drawn_among_the_usable_meshes(tmp_path):
    """With unusable meshes left out (--keep-going), {random: N} draws its N pairs among the
    meshes left; before, it drew among all of them and lost the pairs of the broken one."""
    from meshes import torus, write_off

    for i in range(3):
        write_off(tmp_path / f"t{i}.off", *torus(bend=0.05 * i))
    (tmp_path / "broken.off").write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")  # truncated
    cfg = with_datasets(
        {"bases": {"pcgau": {"q": 100}}, "k": 20},
        mine={"meshes": str(tmp_path / "*.off"), "correspondence": "none", "pairs": {"random": 6, "seed": 0}},
    )
    ds = wfc.make_plan(cfg, bad_meshes="collect").datasets["mine"]
    assert sorted(ds.pairs) == sorted((a, b) for a in ("t0", "t1", "t2") for b in ("t0", "t1", "t2") if a != b)
    cfg["datasets"]["mine"]["pairs"]["random"] = 9  # more than the 6 left: all of them
    assert len(wfc.make_plan(cfg, bad_meshes="collect").datasets["mine"].pairs) == 6


def test_broken_mesh_is_reported_at_parse_time(tmp_path, tiny_meshes):
    (tmp_path / "a.off").write_text((tiny_meshes / "pose0.off").read_text())
    (tmp_path / "b.off").write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")  # truncated
    cfg = with_datasets({}, mine={"meshes": str(tmp_path / "*.off"), "correspondence": "none"})
    with pytest.raises(InputError) as exc:
        wfc.make_plan(cfg)
    assert "b.off" in str(exc.value)


def test_schema_error_line():
    text = (
        "Error validating config file.\nValidationError: Additional properties are not allowed ('b' was unexpected)\n\n"
        "Failed validating 'additionalProperties' in schema['properties']['sub']:\n    {'type': 'object'}\n\n"
        "On instance['datasets']['mine']:\n    {'b': 2}"
    )
    assert (
        wfc.schema_error_line(text)
        == "config datasets.mine: Additional properties are not allowed ('b' was unexpected)"
    )


def test_a_job_prints_to_its_log_and_its_error_also_to_the_terminal(tmp_path):
    """pcgau.workflow.job.one_line_errors with a log: what the job prints (Python's or a
    library's, on file descriptors 1 and 2) goes to the log; an InputError is one line on the
    terminal and in the log, exit status 1; a clean job leaves the terminal silent."""
    script = tmp_path / "job.py"
    script.write_text(
        "import os, sys\n"
        "from pcgau.errors import InputError\n"
        "from pcgau.workflow.job import one_line_errors\n"
        "with one_line_errors('demo', [sys.argv[1]]):\n"
        "    print('to stdout'); print('to stderr', file=sys.stderr); os.write(2, b'from C\\n')\n"
        "    if sys.argv[2] == 'fail':\n"
        "        raise InputError('x.h5', 'broken')\n"
    )
    for outcome in ("ok", "fail"):
        log = tmp_path / outcome / "job.log"
        env = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"}  # stdout to a pipe: block-buffered
        proc = subprocess.run(
            [sys.executable, str(script), str(log), outcome], capture_output=True, text=True, timeout=120, env=env
        )
        printed = ["to stdout", "to stderr", "from C"]
        if outcome == "ok":
            assert (proc.returncode, proc.stdout, proc.stderr) == (0, "", "")
            assert log.read_text().splitlines() == printed
        else:
            assert (proc.returncode, proc.stdout, proc.stderr) == (1, "", "pcgau demo: x.h5: broken\n")
            assert log.read_text().splitlines() == printed + ["pcgau demo: x.h5: broken"]


def test_evaluation_geodesics_above_the_threshold_are_computed_on_demand(tmp_path, tiny_meshes):
    from pcgau.geometry.shape import load_shape
    from pcgau.io.artifacts import evaluation_geodesics, write_evalgeo

    shape = load_shape(tiny_meshes / "remesh0.off")
    write_evalgeo(tmp_path / "full.h5", shape, max_n=shape.n)
    write_evalgeo(tmp_path / "rows.h5", shape, max_n=shape.n - 1)
    D = evaluation_geodesics(tmp_path / "full.h5", shape)
    assert D.shape == (shape.n, shape.n) and D.dtype == np.float32
    assert evaluation_geodesics(tmp_path / "rows.h5", shape) is None
    # without the matrix, the per-shape metrics come from bounded searches: the same values
    from pcgau.evaluation.metrics import embedding_metrics
    from pcgau.geometry.laplacian import lb_basis

    Phi = lb_basis(shape.V, shape.F, 20, shape.mass, shape.stiffness)[1]
    stored, searched = embedding_metrics(Phi, D), embedding_metrics(Phi, None, mesh=(shape.V, shape.F))
    for name in stored:
        assert np.array_equal(searched[name], stored[name]), name  # the same float32 distances


# ----- tables ----------------------------------------------------------------------------------


def test_tables_compare_each_pcgau_setting_with_lb():
    pc = {"basis": "pcgau", "q": 100, "sigma": 0.05, "normalize": True, "geodesics": "edges", "k": 20, "dataset": "d"}
    pc["method"] = "gt"
    lb = {"basis": "lb", "k": 20, "dataset": "d", "method": "gt"}
    pairs = [
        dict(pc, source="a", target="b", age=1.0),
        dict(lb, source="a", target="b", age=2.0),
        dict(pc, source="b", target="a", age=3.0),
        dict(lb, source="b", target="a", age=3.0),
        dict(pc, sigma=0.1, source="a", target="b", age=4.0),
    ]
    t2 = tables.table2(tables.pair_rows(pairs))
    row = [r for r in t2 if r["sigma"] == 0.05][0]
    assert row["pairs"] == 2 and row["age_pcgau"] == 2.0 and row["age_lb"] == 2.5
    assert math.isclose(row["mre"], ((1 - 2) / 2 + 0) / 2)
    assert [r for r in t2 if r["sigma"] == 0.1][0]["pairs"] == 1
    shapes = [dict(pc, shape="a", egdc=0.8, mgd=1.1, dis=9.0), dict(lb, shape="a", egdc=0.7, mgd=1.4, dis=5.0)]
    t1 = tables.table1(tables.shape_rows(shapes))
    assert t1 == [
        {
            "dataset": "d",
            "k": 20,
            "q": 100,
            "sigma": 0.05,
            "normalize": True,
            "geodesics": "edges",
            "shapes": 1,
            "egdc_pcgau": 0.8,
            "egdc_lb": 0.7,
            "mgd_pcgau": 1.1,
            "mgd_lb": 1.4,
            "dis_pcgau": 9.0,
            "dis_lb": 5.0,
        }
    ]


def test_per_pair_rows():
    """One row per pair, in the given order: the AGE of each basis (at its given setting) and
    method at k, None where missing; the Figure 1 file or None."""
    pc = {"dataset": "d", "basis": "pcgau", "setting": "pcgau_a", "k": 20}
    ab = dict(pc, source="a", target="b")
    rows = [
        dict(ab, method="gt", age=1.0),
        dict(ab, method="zoomout", age=2.0),
        dict(ab, method="gt", age=9.0, setting="pcgau_other"),
        dict(ab, method="gt", age=8.0, k=30),  # not the figures'
        {
            "dataset": "d",
            "basis": "lb",
            "setting": "lb",
            "k": 20,
            "source": "b",
            "target": "a",
            "method": "gt",
            "age": 3.0,
        },
    ]
    pairs = [("d", "b", "a", None), ("d", "a", "b", "fig.png")]
    out, columns = tables.per_pair_rows(rows, pairs, {"pcgau": "pcgau_a", "lb": "lb"}, 20)
    assert columns == (
        "dataset",
        "source",
        "target",
        "age_pcgau_gt",
        "age_pcgau_zoomout",
        "age_lb_gt",
        "age_lb_zoomout",
        "figure1",
    )
    assert out == [
        {
            "dataset": "d",
            "source": "b",
            "target": "a",
            "figure1": None,
            "age_pcgau_gt": None,
            "age_pcgau_zoomout": None,
            "age_lb_gt": 3.0,
            "age_lb_zoomout": None,
        },
        {
            "dataset": "d",
            "source": "a",
            "target": "b",
            "figure1": "fig.png",
            "age_pcgau_gt": 1.0,
            "age_pcgau_zoomout": 2.0,
            "age_lb_gt": None,
            "age_lb_zoomout": None,
        },
    ]
    plan = wfc.make_plan(merged({"figures": {"pairs": 1}}), check_meshes=False)
    assert plan.per_pair() == [
        ["synthetic", "pose0", "pose1", "results/figures/synthetic/fig1_transfer_pose0__pose1.png"]
    ] + [["synthetic", a, t, None] for a, t in plan.datasets["synthetic"].pairs[1:]]


def test_csv_round_trip(tmp_path):
    rows = [
        {
            "dataset": "d",
            "source": "a",
            "target": "b",
            "basis": "lb",
            "setting": "lb",
            "method": "gt",
            "age": 0.25,
            "age_sym": 0.5,  # a dataset with symmetry: (its mirrored flag a boolean)
            "age_up_to_sym": 0.25,
            "mirrored": False,
            "coverage": 1.0,
            "k": 20,
            "q": None,
            "sigma": None,
            "normalize": None,
            "geodesics": None,
        }
    ]
    tablefiles.write_table(rows, tables.pair_columns(["pcgau", "lb"]), str(tmp_path / "pairs"))
    assert tablefiles.read_csv(tmp_path / "pairs.csv") == rows
    assert (tmp_path / "pairs.md").read_text().startswith("| dataset | source |")
    assert "<table>" in (tmp_path / "pairs.html").read_text()


# ----- the workflow end to end ------------------------------------------------------------------


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    """The tiny synthetic experiment run once, to the end."""
    work = tmp_path_factory.mktemp("tiny")
    check_ok(run_snakemake(work, TINY))
    return work


def test_tiny_run_makes_every_table_and_figure(tiny_run):
    plan = wfc.make_plan(merged(TINY), check_meshes=False)
    for f in plan.targets():
        assert (tiny_run / f).is_file() and (tiny_run / f).stat().st_size > 0, f
    pairs = tablefiles.read_csv(tiny_run / "results/tables/pairs.csv")
    assert list(pairs[0]) == list(tables.pair_columns(["pcgau", "lb"]))
    assert len(pairs) == 2 * 2 * 3 and all(r["age"] is not None and r["age"] >= 0 for r in pairs)
    assert {r["method"] for r in pairs} == {"gt", "no17", "zoomout"} and {r["basis"] for r in pairs} == {"pcgau", "lb"}
    t2 = tablefiles.read_csv(tiny_run / "results/tables/table2.csv")
    assert {r["method"] for r in t2} == {"gt", "no17", "zoomout"} and all(r["pairs"] == 2 for r in t2)
    shapes = tablefiles.read_csv(tiny_run / "results/tables/shapes.csv")
    assert len(shapes) == 3 * 2 and all(r["orthonormality"] < 1e-8 for r in shapes)
    from pcgau.io.store import read_artifact

    d, p = read_artifact(tiny_run / "results/synthetic/bases/pose0/pcgau_q150_s0.05_n1_k20.h5")
    assert d["Phi"].shape[1] == 20 and p["sigma"] == 0.05 and p["q"] == 150 and p["normalize"] is True
    # the per-pair table: TINY's pairs in order, every basis and method's AGE from pairs.csv, Figure 1's file linked
    per_pair = tablefiles.read_csv(tiny_run / "results/tables/per_pair.csv")
    assert [[r["source"], r["target"]] for r in per_pair] == TINY["datasets"]["synthetic"]["pairs"]
    assert list(per_pair[0]) == ["dataset", "source", "target"] + [
        f"age_{b}_{m}" for b in ("pcgau", "lb") for m in ("gt", "no17", "zoomout")
    ] + ["figure1"]
    for r in per_pair:
        for p in pairs:
            if (p["source"], p["target"]) == (r["source"], r["target"]):
                assert r[f"age_{p['basis']}_{p['method']}"] == p["age"]
        assert r["figure1"] == f"results/figures/synthetic/fig1_transfer_{r['source']}__{r['target']}.png"
        assert (tiny_run / r["figure1"]).is_file()
    page = (tiny_run / "results/tables/per_pair.html").read_text()
    assert (
        '<a href="../figures/synthetic/fig1_transfer_pose1__remesh0.png">fig1_transfer_pose1__remesh0.png</a>' in page
    )


def test_tiny_run_stores_no_evaluation_geodesics_and_its_errors_are_the_librarys(tiny_run):
    """Along the edges (the default) no job makes an n x n matrix: each pair job searches the
    distances of its errors, pcgau.pipeline.evaluate's bit for bit."""
    from pcgau import pipeline
    from pcgau.geometry.correspondence import Correspondence
    from pcgau.io.artifacts import read_shape
    from pcgau.io.store import read_artifact

    r = tiny_run / "results/synthetic"
    assert not (r / "evalgeo").exists() and not (tiny_run / "results/logs/evalgeo").exists()
    M, N = read_shape(r / "shapes/pose1.h5"), read_shape(r / "shapes/remesh0.h5")
    corr = Correspondence.from_vts(r / "meshes/pose1.vts", r / "meshes/remesh0.vts", M.n, N.n)
    for name in ("pcgau_q150_s0.05_n1_gt", "lb_no17", "lb_zoomout"):
        err, age = pipeline.evaluate(M, read_artifact(r / f"maps/pose1__remesh0/{name}_k20.h5")[0]["p2p"], corr)
        stored, values = read_artifact(r / f"metrics/pairs/pose1__remesh0/{name}_k20.h5")
        assert np.array_equal(stored["error"], err) and values["age"] == age and err.max() > 0, name


def test_tiny_run_figures_are_png_at_200_dpi_with_a_pdf_and_figure_1_per_pair(tiny_run):
    figures = sorted((tiny_run / "results/figures").rglob("*.png"))
    names = {f.name for f in figures}
    assert {"fig1_transfer_pose0__pose1.png", "fig1_transfer_pose1__remesh0.png"} <= names  # one per pair of TINY
    assert not {"fig1_transfer.png"} & names
    for png in figures:
        with Image.open(png) as im:
            assert [round(d) for d in im.info["dpi"]] == [200, 200], png
        pdf = png.with_suffix(".pdf").read_bytes()
        assert pdf.startswith(b"%PDF-") and b"%%EOF" in pdf[-32:], png
    # Figure 1 per pair, Figures 2, 4, 5, locality and the cut, the relative error and the times
    assert len(list((tiny_run / "results/figures").rglob("*.pdf"))) == len(figures) == 2 + 5 + 1 + 1


def test_every_job_has_a_log_and_no_rule_spells_a_path(tiny_run):
    """The rules take their paths from pcgau.workflow.paths (no results/ string in the rule
    files); every job has its own log under results/logs/, which the run made."""
    for smk in sorted((REPO / "workflow" / "rules").glob("*.smk")):
        assert "results/" not in smk.read_text(), smk.name
    proc = check_ok(run_snakemake(tiny_run, TINY, "--dry-run", "--forceall"))
    blocks = re.findall(r"^(?:local)?rule (\w+):\n(.*?)(?=^\S|\Z)", proc.stdout + proc.stderr, re.M | re.S)
    logs = []
    for rule, body in blocks:
        if rule == "all":  # runs nothing
            continue
        log = re.search(r"^    log: (\S+)$", body, re.M)
        assert log and log.group(1).startswith("results/logs/") and log.group(1).endswith(".log"), (rule, body)
        logs.append(log.group(1))
        # its benchmark file is named as its log (the benchmarks table finds a job's by its log)
        bench = re.search(r"^    benchmark: (\S+)$", body, re.M)
        assert bench is None or bench.group(1) == wfc.paths.benchmark_of_log(log.group(1))[1], (rule, body)
    assert len(logs) > 20 and len(set(logs)) == len(logs)
    for log in logs:
        assert (tiny_run / log).is_file(), log


def test_tiny_run_table2_distribution_and_failed_maps_agree_with_pairs(tiny_run):
    """Table 2's RE distribution and failure counts, and failed.csv, recomputed here from pairs.csv;
    the relative-error figure is drawn."""
    pairs = tablefiles.read_csv(tiny_run / "results/tables/pairs.csv")
    t2 = tablefiles.read_csv(tiny_run / "results/tables/table2.csv")
    assert list(t2[0]) == list(tables.table2_columns(["pcgau", "lb"]))
    assert list(t2[0])[-5:] == ["median_re", "min_re", "max_re", "failed_pcgau", "failed_lb"]
    lb = {(r["method"], r["k"], r["source"], r["target"]): r["age"] for r in pairs if r["basis"] == "lb"}
    expected_failed = set()
    for row in t2:
        both = [
            (r["age"], lb[(r["method"], r["k"], r["source"], r["target"])], r)
            for r in pairs
            if r["basis"] == "pcgau"
            and r["method"] == row["method"]
            and r["k"] == row["k"]
            and r["sigma"] == row["sigma"]
        ]
        assert len(both) == row["pairs"] == 2 and all(b > 0 for _, b, _ in both)
        re = sorted((a - b) / b for a, b, _ in both)
        assert math.isclose(row["mre"], float(np.mean(re)), rel_tol=1e-12)
        assert math.isclose(row["median_re"], float(np.median(re)), rel_tol=1e-12)
        assert (row["min_re"], row["max_re"]) == (re[0], re[-1])
        pc_failed = [(r["source"], r["target"]) for a, b, r in both if a > tables.FAIL_RATIO * b]
        lb_failed = [(r["source"], r["target"]) for a, b, r in both if b > tables.FAIL_RATIO * a]
        assert (row["failed_pcgau"], row["failed_lb"]) == (len(pc_failed), len(lb_failed))
        expected_failed |= {(row["method"], s, t, "pcgau") for s, t in pc_failed} | {
            (row["method"], s, t, "lb") for s, t in lb_failed
        }
    failed = tablefiles.read_csv(tiny_run / "results/tables/failed.csv")
    assert {(r["method"], r["source"], r["target"], r["failed"]) for r in failed} == expected_failed
    csv_head = (tiny_run / "results/tables/failed.csv").read_text().splitlines()[0]
    assert csv_head == ",".join(relative.comparison_columns(["pcgau", "lb"]))
    md = (tiny_run / "results/tables/failed.md").read_text()
    assert md.startswith(f"{len(failed)} failed map" if failed else "No failed map among the 6 pairs compared")
    assert (tiny_run / "results/figures/synthetic/relative_error.png").stat().st_size > 10_000


@pytest.mark.parametrize("method", ["no17", "zoomout"])
def test_workflow_maps_equal_pipeline_match(tiny_run, method):
    """The map stage (NO17's descriptors computed in the job from the LB stage's eigenpairs)
    gives what pcgau.pipeline.match gives, and stores the landmarks it used."""
    from pcgau import pipeline
    from pcgau.geometry.correspondence import Correspondence, landmark_pairs
    from pcgau.io.artifacts import read_basis, read_shape, with_lb
    from pcgau.io.store import read_artifact

    r = tiny_run / "results/synthetic"
    M, N = read_shape(r / "shapes/pose1.h5"), read_shape(r / "shapes/remesh0.h5")
    with_lb(M, r / "bases/pose1/lb_k40.h5")
    with_lb(N, r / "bases/remesh0/lb_k40.h5")
    lm = read_artifact(r / f"maps/pose1__remesh0/lb_{method}_k20.h5")[0]
    vts = [tiny_run / f"results/synthetic/meshes/{s}.vts" for s in ("pose1", "remesh0")]
    expected = landmark_pairs({"fps": 6}, Correspondence.from_vts(*vts, M.n, N.n), M, N)
    assert all(np.array_equal(lm[f"landmarks_{s}"], ids) for s, ids in zip("MN", expected))  # fps: 6 of TINY
    for basis in ("lb", "pcgau_q150_s0.05_n1"):
        kmax = 40 if basis == "lb" else 20
        PM, PN = (
            read_basis(r / f"bases/pose1/{basis}_k{kmax}.h5")[0],
            read_basis(r / f"bases/remesh0/{basis}_k{kmax}.h5")[0],
        )
        C, p2p = pipeline.match(
            M,
            N,
            PM,
            PN,
            method,
            landmarks=(lm["landmarks_M"], lm["landmarks_N"]),
            k=20,
            k0=10,
            icp=2,
            n_lb=40,
            upsample="own",
            start="own",
            init="k0",
        )
        stored = read_artifact(r / f"maps/pose1__remesh0/{basis}_{method}_k20.h5")[0]
        assert np.allclose(stored["C"], C) and np.array_equal(stored["p2p"], p2p)


def test_sigma_change_reruns_only_pcgau_and_downstream(tiny_run):
    assert planned_jobs(tiny_run, TINY) == {}
    changed = dict(TINY, bases={"pcgau": {"q": 150, "sigma": 0.08, "normalize": True}})
    jobs = planned_jobs(tiny_run, changed)
    upstream = {"shape", "fps", "geodesics", "evalgeo", "basis_lb", "synthetic_synthetic"}
    assert not upstream & set(jobs), jobs
    assert jobs["basis_pcgau"] == 3 and jobs["shape_metrics"] == 3
    # the maps and metrics of PC-GAU only (one job each): 2 pairs x 3 methods
    assert jobs["pair"] == 6
    assert set(jobs) <= {"basis_pcgau", "pair", "shape_metrics", "tables", "view3d", "benchmark_table", "all"} | {
        r for r in jobs if r.startswith("fig_")
    }


def test_k0_change_reruns_only_zoomout_maps(tiny_run):
    jobs = planned_jobs(tiny_run, dict(TINY, zoomout={"k0": 12}))
    assert jobs["pair"] == 2 * 2  # 2 pairs x 2 bases, ZoomOut only (map and metrics, one job each)
    assert not {"basis_pcgau", "basis_lb", "shape_metrics"} & set(jobs), jobs


def test_new_landmarks_rerun_only_the_maps_of_the_methods_with_descriptors(tiny_run):
    """The pair jobs compute NO17's descriptors from the LB stage's eigenpairs and the landmarks:
    new landmarks rerun NO17's and ZoomOut's maps, not the ground truth's nor any basis."""
    synthetic = dict(TINY["datasets"]["synthetic"], landmarks={"fps": 6, "seed": 3})
    jobs = planned_jobs(tiny_run, dict(TINY, datasets={"synthetic": synthetic}))
    assert jobs["pair"] == 2 * 2 * 2, jobs  # 2 pairs x 2 bases x (NO17, ZoomOut)
    assert not {"shape", "fps", "geodesics", "basis_pcgau", "basis_lb", "shape_metrics"} & set(jobs), jobs


def test_evaluation_geodesics_change_reruns_only_the_evaluation_and_equals_pipeline_evaluate(tiny_run, tmp_path):
    """``evaluation: {geodesics: exact}`` reruns the evaluation geodesics and what reads them (the
    pair jobs, the shape metrics), not the bases; the stored AGE is pcgau.pipeline.evaluate's."""
    from pcgau import pipeline
    from pcgau.geometry.correspondence import Correspondence
    from pcgau.io.artifacts import read_shape
    from pcgau.io.store import read_artifact

    exact = dict(TINY, evaluation={"geodesics": "exact"})
    jobs = planned_jobs(tiny_run, exact)
    assert jobs["evalgeo"] == 3 and jobs["pair"] == 2 * 2 * 3 and jobs["shape_metrics"] == 3 * 2, jobs
    assert not {"shape", "fps", "geodesics", "basis_pcgau", "basis_lb"} & set(jobs), jobs
    work = tmp_path / "run"
    shutil.copytree(tiny_run, work, symlinks=True)
    target = "results/synthetic/metrics/pairs/pose1__remesh0/lb_zoomout_k20.h5"
    check_ok(run_snakemake(work, exact, "-c2", target))
    r = work / "results/synthetic"
    M, N = read_shape(r / "shapes/pose1.h5"), read_shape(r / "shapes/remesh0.h5")
    p2p = read_artifact(r / "maps/pose1__remesh0/lb_zoomout_k20.h5")[0]["p2p"]
    vts = [work / f"results/synthetic/meshes/{s}.vts" for s in ("pose1", "remesh0")]
    corr = Correspondence.from_vts(*vts, M.n, N.n)
    stored = read_artifact(work / target)[1]["age"]
    edges = read_artifact(tiny_run / target)[1]["age"]
    assert stored == pipeline.evaluate(M, p2p, corr, geodesics="exact")[1]  # the matrix's float32 distances
    assert not (r / "evalgeo").exists()  # a temporary file, removed once the metrics were made
    assert stored < edges  # exact geodesics are shorter than paths along the edges


def test_basis_geodesics_change_reruns_pcgau_from_its_own_geodesics_as_the_library_builds_it(tiny_run, tmp_path):
    from pcgau import pipeline
    from pcgau.io.artifacts import read_basis, read_shape

    # the default (auto) is heat on these meshes: the paper's edges are the change
    edges = dict(TINY, bases={"pcgau": {"q": 150, "sigma": 0.05, "normalize": True, "geodesics": "edges"}})
    jobs = planned_jobs(tiny_run, edges)
    assert jobs["geodesics"] == 3 and jobs["basis_pcgau"] == 3 and jobs["pair"] == 2 * 3, jobs
    assert not {"shape", "fps", "evalgeo", "basis_lb"} & set(jobs), jobs
    work = tmp_path / "run"
    shutil.copytree(tiny_run, work, symlinks=True)
    target = "results/synthetic/bases/pose0/pcgau_q150_s0.05_n1_gedges_k20.h5"
    check_ok(run_snakemake(work, edges, "-c2", target))
    S = read_shape(work / "results/synthetic/shapes/pose0.h5")
    Phi = pipeline.basis(S, "pcgau", k=20, q=150, sigma=0.05, geodesics="edges")
    assert np.allclose(read_basis(work / target)[0], Phi, atol=1e-8)
    assert not np.allclose(read_basis(tiny_run / "results/synthetic/bases/pose0/pcgau_q150_s0.05_n1_k20.h5")[0], Phi)


@pytest.mark.parametrize("method, auto", [("zoomout", {"upsample": "auto"}), ("no17", {"start": "auto"})])
def test_second_path_auto_reruns_only_that_method_s_maps_and_equals_pipeline_match(tiny_run, tmp_path, method, auto):
    """``zoomout: {upsample: auto}`` (``no17: {start: auto}``) reruns the ZoomOut (NO17) maps only;
    the stored maps are pcgau.pipeline.match's, with LB's second path in the PC-GAU basis of the grid."""
    from pcgau import pipeline
    from pcgau.io.artifacts import read_basis, read_shape, with_lb
    from pcgau.io.store import read_artifact

    config = dict(TINY, **{method: dict(TINY[method], **auto)})
    jobs = planned_jobs(tiny_run, config)
    assert jobs["pair"] == 2 * 2 and not {"basis_pcgau", "basis_lb", "shape_metrics"} & set(jobs), jobs
    work = tmp_path / "run"
    shutil.copytree(tiny_run, work, symlinks=True)
    maps = [f"results/synthetic/maps/pose1__remesh0/{b}_{method}_k20.h5" for b in ("lb", "pcgau_q150_s0.05_n1")]
    check_ok(run_snakemake(work, config, "-c2", *maps))  # the two maps checked below, not the whole run
    r = work / "results/synthetic"
    M, N = read_shape(r / "shapes/pose1.h5"), read_shape(r / "shapes/remesh0.h5")
    with_lb(M, r / "bases/pose1/lb_k40.h5")
    with_lb(N, r / "bases/remesh0/lb_k40.h5")
    lm = read_artifact(r / f"maps/pose1__remesh0/lb_{method}_k20.h5")[0]
    bases = {
        b: tuple(read_basis(r / f"bases/{s}/{b}_k{40 if b == 'lb' else 20}.h5")[0] for s in ("pose1", "remesh0"))
        for b in ("lb", "pcgau_q150_s0.05_n1")
    }
    params = {**TINY["no17"], **TINY["zoomout"], **auto}
    for basis, other in (("lb", "pcgau_q150_s0.05_n1"), ("pcgau_q150_s0.05_n1", "lb")):
        C, p2p = pipeline.match(
            M,
            N,
            *bases[basis],
            method,
            landmarks=(lm["landmarks_M"], lm["landmarks_N"]),
            k=20,
            alt=bases[other] if basis == "lb" else None,
            **params,
        )
        stored, stored_params = read_artifact(r / f"maps/pose1__remesh0/{basis}_{method}_k20.h5")
        assert np.allclose(stored["C"], C) and np.array_equal(stored["p2p"], p2p)
        assert all(stored_params[key] == "auto" for key in auto)


@pytest.fixture(scope="module")
def tiny_report(tiny_run):
    """The tiny run's report (``snakemake --report report.html``)."""
    check_ok(run_snakemake(tiny_run, TINY, "--report", "report.html"))
    return tiny_run / "report.html"


def test_report_is_one_html_file(tiny_report):
    html = tiny_report.read_text()
    assert len(html) > 100_000 and "fig5_spatial.png" in html and "table2.html" in html
    assert (
        "fig1_transfer_pose0__pose1.png" in html and '"pair": "pose1 \\u2192 remesh0"' in html
    )  # Figure 1 per pair, labelled
    assert (
        '"figure": "Figure 1: colour transfer"' in html and '"figure": "fig1_transfer"' not in html
    )  # named by its caption
    assert "failed.html" in html and "relative_error.png" in html  # the failed maps and the RE of every pair
    assert "benchmarks.html" in html and "per_pair.html" in html  # this run's benchmarks; the per-pair table
    assert "view3d.html" in html  # the interactive 3D view


def tiny_view3d(tiny_run):
    """The data block of the tiny run's 3D view."""
    page = (tiny_run / "results/figures/synthetic/view3d.html").read_text(encoding="utf-8")
    return json.loads(
        re.search(r'<script type="application/json" id="view3d-data">(.*?)</script>', page, re.S).group(1)
    ), page


TINY_BASES = (("PC-GAU", "pcgau_q150_s0.05_n1"), ("LB", "lb"))
TINY_METHODS = (("GT", "gt"), ("NO17", "no17"), ("ZoomOut", "zoomout"))


def tiny_stored(tiny_run, pair, slug, method):
    """The stored map and AGE of one of the tiny run's pairs, by basis setting and method."""
    from pcgau.io.store import read_artifact

    name = f"{pair[0]}__{pair[1]}/{slug}_{method}_k20.h5"
    p2p = read_artifact(tiny_run / f"results/synthetic/maps/{name}")[0]["p2p"]
    return p2p, read_artifact(tiny_run / f"results/synthetic/metrics/pairs/{name}")[1]["age"]


def tiny_failed(tiny_run):
    """The failed maps of the tiny run: {(method, source, target): {basis label: the other's label}}."""
    label = {"pcgau": "PC-GAU", "lb": "LB"}
    out = {}
    for r in tablefiles.read_csv(tiny_run / "results/tables/failed.csv"):
        other = r["reference"] if r["failed"] != r["reference"] else r["basis"]
        out.setdefault((r["method"], r["source"], r["target"]), {})[label[r["failed"]]] = label[other]
    return out


def test_tiny_run_view3d_holds_every_pair_and_method(tiny_run):
    """The 3D view of the run: every pair, both bases, every method's maps and AGEs (from the
    stored artifacts), the failed maps of failed.csv tagged, each mesh once."""
    data, page = tiny_view3d(tiny_run)
    assert sorted(data["shapes"]) == ["pose0", "pose1", "remesh0"] and data["bases"] == ["PC-GAU", "LB"]
    assert data["methods"] == ["GT", "NO17", "ZoomOut"]
    assert all(page.count(s["V"]) == 1 for s in data["shapes"].values())
    assert [[p["source"], p["target"]] for p in data["pairs"]] == TINY["datasets"]["synthetic"]["pairs"]
    failed = tiny_failed(tiny_run)
    for p in data["pairs"]:
        for method, m in TINY_METHODS:
            q = p["methods"][method]
            for basis, slug in TINY_BASES:
                stored, age = tiny_stored(tiny_run, (p["source"], p["target"]), slug, m)
                assert np.array_equal(np.frombuffer(base64.b64decode(q["maps"][basis]["data"]), "<u2"), stored)
                assert q["age"][basis] == pytest.approx(age, rel=1e-6)  # the mean over the ground-truth points
            tags = {b: re.fullmatch(r"FAILED \(\S+\u00d7 (\S+)\)", tag).group(1) for b, tag in q["failed"].items()}
            assert tags == failed.get((m, p["source"], p["target"]), {}), (method, p["source"], p["target"])


def test_tiny_run_figure_1_shows_every_method(tiny_run, tiny_report):
    """Figure 1 of each pair has a block of panels for GT, NO17 and ZoomOut, each titled with its
    basis, method and stored AGE, the failed maps of failed.csv tagged with their AGE ratio (the
    PNG's description of its panels); the report's caption names the methods."""
    failed = tiny_failed(tiny_run)
    for a, t in TINY["datasets"]["synthetic"]["pairs"]:
        with Image.open(tiny_run / f"results/figures/synthetic/fig1_transfer_{a}__{t}.png") as im:
            panels = im.text["Description"].split("\n")
        expected = []
        for method, m in TINY_METHODS:
            ages = {basis: tiny_stored(tiny_run, (a, t), slug, m)[1] for basis, slug in TINY_BASES}
            tags = {
                b: f" FAILED ({relative.error_ratio(ages[b], ages[other]):.2g}\u00d7 {other})"
                for b, other in failed.get((m, a, t), {}).items()
            }
            expected.append(f"{method}: source")
            expected += [
                f"{kind}, {b}, {method} (AGE {ages[b]:.3g}){tags.get(b, '')}"
                for kind in ("target", "error")
                for b, _ in TINY_BASES
            ]
        assert panels == expected
    assert any(failed), "no failed map in the tiny run: nothing tagged to check"
    text = re.sub(r"(\s|\\n)+", " ", tiny_report.read_text())  # the captions: JSON strings in the page
    assert "one block of rows per method of the dataset (GT, NO17, ZoomOut)" in text


VIEW_READY = "window.view3dReady && window.view3dReady.then(() => true)"
DRAWN_TARGETS = "document.getElementById('view').data.slice(1, 3).map(t => Array.from(t.vertexcolor))"


def test_tiny_run_view3d_method_selector_in_headless_chromium(tiny_run, chromium):
    """The run's 3D view in Chromium: its method selector names every method (and the failed maps
    of the pair shown); choosing NO17, then ZoomOut, draws that method's stored maps (each
    target's colours are the source's through them), which differ from GT's."""
    from pcgau.io.artifacts import read_shape
    from pcgau.plots import coordinate_colors

    (a, t), failed = TINY["datasets"]["synthetic"]["pairs"][0], tiny_failed(tiny_run)
    rgb = np.rint(255 * coordinate_colors(read_shape(tiny_run / f"results/synthetic/shapes/{a}.h5").V)).astype(int)
    page = chromium.open((tiny_run / "results/figures/synthetic/view3d.html").as_uri(), ready=VIEW_READY)
    try:
        options = page.evaluate("Array.from(document.getElementById('method').options, o => [o.value, o.text])")
        assert options == [
            [label, label + (f" \u2014 FAILED: {', '.join(failed[(m, a, t)])}" if (m, a, t) in failed else "")]
            for label, m in TINY_METHODS
        ]
        drawn = {}
        for label, m in TINY_METHODS:
            if m != "gt":
                page.evaluate(
                    f"(() => {{ const s = document.getElementById('method'); s.value = '{label}';"
                    " s.dispatchEvent(new Event('change')); return window.view3dReady.then(() => true); })()"
                )
            assert page.evaluate("window.view3dState") == {"pair": 0, "method": label}
            drawn[m] = page.evaluate(DRAWN_TARGETS)
            for colours, (_, slug) in zip(drawn[m], TINY_BASES):
                p2p = tiny_stored(tiny_run, (a, t), slug, m)[0]
                assert colours == [f"rgb({r},{g},{b})" for r, g, b in rgb[p2p]], (m, slug)
        assert drawn["no17"] != drawn["gt"] and drawn["zoomout"] != drawn["gt"]
        assert page.errors == []
    finally:
        page.close()


REPORT_READY = "typeof app !== 'undefined' && document.querySelector('#app').children.length > 0"


def test_report_in_headless_chromium(tiny_run, tiny_report, chromium):
    """The report loads without a console error; its DOM, once the app has rendered each
    result's panel, holds the tables' labels, every caption and a table; as a zip, its 3D view
    draws in its frame (Chromium shows no page over 2 MB from the self-contained report's data
    URLs)."""
    page = chromium.open(tiny_report.as_uri(), ready=REPORT_READY)
    try:
        assert page.errors == []
        results = page.evaluate("Object.keys(results)")
        assert {
            "results/tables/table1.html",
            "results/tables/table2.html",
            "results/figures/synthetic/fig1_transfer_pose0__pose1.png",
            "results/figures/synthetic/view3d.html",
        } <= set(results)
        page.evaluate("app.showCategory('Tables'), true")
        text = page.wait_for("document.body.innerText.includes('Table 2') && document.body.innerText")
        for label in (
            "Table 1",
            "Table 2",
            "failed maps",
            "pairs.csv",
            "shapes.csv",
            "notes",
            "benchmarks",
            "per pair: AGE and Figure 1",
        ):
            assert label in text
        # every result's caption, as its information panel renders it
        for path in results:
            caption = page.evaluate(
                f"(() => {{ const d = document.createElement('div'); d.innerHTML = results[{json.dumps(path)}].caption;"
                " return d.textContent.replace(/\\s+/g, ' ').trim(); })()"
            )
            assert len(caption) > 50, path
            page.evaluate(f"app.showResultInfo({json.dumps(path)}), true")
            page.wait_for(
                f"document.body.innerText.replace(/\\s+/g, ' ').includes({json.dumps(caption[:60])})", timeout=20
            )
        for path, start in (
            ("results/figures/synthetic/view3d.html", "Interactive 3D view of dataset synthetic"),
            (
                "results/figures/synthetic/fig1_transfer_pose0__pose1.png",
                "Figure 1 — a correspondence shown by colour transfer",
            ),
        ):
            page.evaluate(f"app.showResultInfo({json.dumps(path)}), true")
            page.wait_for(f"document.body.innerText.replace(/\\s+/g, ' ').includes({json.dumps(start)})", timeout=20)
        # the figures of a dataset, listed by what their captions call them (and Figure 1 by its pair), not by file
        page.evaluate("app.showCategory('Figures'), true")
        page.wait_for("Array.from(document.querySelectorAll('a')).some(a => a.textContent.trim() === 'synthetic')")
        page.evaluate(
            "Array.from(document.querySelectorAll('a')).find(a => a.textContent.trim() === 'synthetic').click(), true"
        )
        listing = page.wait_for(
            "document.body.innerText.includes('Figure 2: the first atoms') && document.body.innerText"
        )
        for title in (
            "Figure 1: colour transfer\tpose0 \u2192 pose1",
            "Figure 1: colour transfer\tpose1 \u2192 remesh0",
            "Figure 4: Dirichlet energy",
            "Figure 5:",
            "Locality: EGDC and MGD maps",
            "Relative error per pair",
            "Interactive 3D view",
        ):
            assert title in listing, title
        assert "fig1_transfer" not in listing and "fig2_atoms" not in listing
        # a table, in the report's frame
        page.evaluate(
            "app.setView({content: 'html', contentPath: results['results/tables/table2.html'].data_uri,"
            " resultPath: 'results/tables/table2.html'}), true"
        )
        head = page.wait_for(
            "document.querySelector('table th') && Array.from(document.querySelectorAll('th'), h => h.textContent)",
            frame=0,
        )
        assert "age_pcgau" in head and "mre" in head
        assert page.errors == []
    finally:
        page.close()
    # the zip report keeps each result as a file beside it: the 3D view opens in its frame
    check_ok(run_snakemake(tiny_run, TINY, "--report", "report.zip"))
    unzipped = tiny_run / "report_zip"
    shutil.rmtree(unzipped, ignore_errors=True)
    with zipfile.ZipFile(tiny_run / "report.zip") as z:
        z.extractall(unzipped)
    page = chromium.open((unzipped / "report" / "report.html").as_uri(), ready=REPORT_READY)
    try:
        view = "results/figures/synthetic/view3d.html"
        page.evaluate(
            f"app.setView({{content: 'html', contentPath: results['{view}'].data_uri, resultPath: '{view}'}}), true"
        )
        assert page.wait_for("document.querySelectorAll('.gl-container canvas').length", frame=0, timeout=90) == 5
        assert page.frame_urls()[0].endswith("/view3d.html") and page.errors == []
    finally:
        page.close()


def test_report_refuses_the_results_of_another_config(tiny_run, tmp_path):
    """After a run with config A, then one with config B, ``--report`` with A showed A's figures
    beside B's tables (one path for every config). Now it stops with one line naming what has
    not run and the command to run, and writes no report (the report of a finished run:
    test_report_is_one_html_file)."""
    work = tmp_path / "run"
    shutil.copytree(tiny_run, work, symlinks=True)
    other = dict(TINY, zoomout={"k0": 12})  # config B: other ZoomOut maps, so other tables
    check_ok(run_snakemake(work, other, "results/tables/table2.csv"))  # B's tables (its figures do not matter)
    proc = run_snakemake(work, TINY, "--report", "stale.html")
    assert proc.returncode != 0 and not (work / "stale.html").exists()
    lines = [line for line in proc.stderr.splitlines() if line.startswith("pcgau report:")]
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr[-2000:]
    assert "not this config's run" in lines[0] and "tables 1" in lines[0] and "pair 4" in lines[0], lines[0]
    assert "run `snakemake -c2 --configfile " in lines[0] and "cfg.yaml` first" in lines[0], lines[0]


def test_two_named_configs_keep_their_own_tables_and_reports(tiny_run, tmp_path):
    """Each config file names its run (results/runs/<file name>/): config B run after config A
    leaves A's maps and tables as they were, both reports build, and B reuses the shapes and
    bases (its maps, tables and figures are its own)."""
    work = tmp_path / "run"
    shutil.copytree(tiny_run, work, symlinks=True)
    (work / "a.yaml").write_text(yaml.safe_dump(TINY))
    (work / "b.yaml").write_text(yaml.safe_dump(dict(TINY, zoomout={"k0": 12, "upsample": "own"})))
    check_ok(run_snakemake(work, None, "--configfile", "a.yaml"))
    a_tables = {p.name: p.read_bytes() for p in (work / "results/runs/a/tables").iterdir()}
    assert a_tables["table2.csv"] == (work / "results/tables/table2.csv").read_bytes()  # the same run as TINY's
    proc = check_ok(run_snakemake(work, None, "--dry-run", "--quiet", "rules", "--configfile", "b.yaml"))
    planned = job_stats(proc.stdout + proc.stderr)
    assert planned.get("pair") == 12 and not {"shape", "fps", "geodesics", "basis_pcgau", "basis_lb"} & set(planned)
    check_ok(run_snakemake(work, None, "--configfile", "b.yaml"))
    assert {p.name: p.read_bytes() for p in (work / "results/runs/a/tables").iterdir()} == a_tables
    b2 = (work / "results/runs/b/tables/table2.csv").read_text()
    assert b2 != a_tables["table2.csv"].decode()  # B's ZoomOut maps
    for run in ("a", "b"):
        check_ok(run_snakemake(work, None, "--report", f"{run}.html", "--configfile", f"{run}.yaml"))
        assert (work / f"{run}.html").stat().st_size > 100_000


def test_benchmark_table_is_this_runs_jobs(tiny_run, tmp_path):
    """results/tables/benchmarks.* hold this run's timings per rule, read from the benchmark
    files of the jobs of this config's DAG only (a leftover of an earlier run with another sigma
    is not counted), and each dataset's parameters; the time figure draws its CSV."""
    from pcgau.workflow.report import run_benchmarks

    rows = tablefiles.read_csv(tiny_run / "results/tables/benchmarks.csv")
    assert list(rows[0]) == list(tablefiles.BENCHMARK_COLUMNS)
    by = {r["rule"]: r for r in rows}
    # 3 shapes; 2 pairs x 2 bases x 3 methods; both bases' jobs; no job of its own or after it
    assert (
        by["shape"]["jobs"] == 3
        and by["pair"]["jobs"] == 12
        and by["basis_pcgau"]["jobs"] == 3
        and by["tables"]["jobs"] == 1
    )
    assert not {"benchmark_table", "fig_times"} & set(by) and {"fig_dataset", "view3d", "pair"} <= set(by)
    on_disk, rss = (
        {},
        {},
    )  # rule -> the seconds, the peak RSS of each of its benchmark files (all: the tiny run's only run)
    for f in (tiny_run / "results/benchmarks").rglob("*.tsv"):
        head, values = (line.split("\t") for line in f.read_text().split("\n")[:2])
        rule = f.relative_to(tiny_run / "results/benchmarks").parts[0]
        on_disk.setdefault(rule, []).append(float(values[0]))
        rss.setdefault(rule, []).append(float(values[head.index("max_rss")]))
    for rule, r in by.items():
        assert r["jobs"] == len(on_disk[rule]) and r["total_s"] == pytest.approx(sum(on_disk[rule]), abs=0.01), rule
        assert r["median_s"] <= r["max_s"] <= r["total_s"] and r["max_rss_mb"] == round(max(rss[rule]), 1), r
    # a map job holds numpy, scipy and h5py (Snakemake samples a job's memory, so a job of under a
    # second, like a table's, may show only its first megabytes)
    assert by["pair"]["max_rss_mb"] > 50, by["pair"]
    page = (tiny_run / "results/tables/benchmarks.html").read_text()
    assert f"{sum(r['jobs'] for r in rows)} jobs" in page and "Parameters of each dataset" in page
    for text in (
        "q=150 sigma=0.05 normalize=True",
        "eigenpairs=40",
        "gt, no17 (icp=2 n_lb=40 orient=10.0 fixed_iters=5 start=own), "
        "zoomout (k0=10 icp=2 n_lb=40 orient=10.0 fixed_iters=5 upsample=own init=k0 polish=k)",
    ):
        assert html.escape(text) in page, text
    # Snakemake's summary names the jobs of this DAG, not a leftover of an earlier run (another sigma)
    work = tmp_path / "run"
    shutil.copytree(tiny_run, work, symlinks=True)
    leftover = work / "results/benchmarks/pair/synthetic/pose0__pose1/pcgau_q150_s0.08_n1_gt.tsv"
    leftover.write_text("s\th:m:s\tmax_rss\n999.0\t0:16:39\t5.0\n")
    jobs = run_benchmarks(SNAKEFILE, work, merged(TINY))
    assert str(leftover.relative_to(work)) not in {p for _, p in jobs} and len(jobs) == sum(r["jobs"] for r in rows) + 2
    assert {r for r, _ in jobs} == set(by) | {"benchmark_table", "fig_times"}  # finished now, so counted


def test_benchmark_rows_from_a_summary():
    """The jobs of a ``snakemake --summary`` table: those that ran (a log) and are up to date,
    each once, by their log's benchmark file; per rule, count, total, median, largest, peak memory."""
    from pcgau.workflow.report import summary_benchmarks

    text = "\n".join(
        [
            "Building DAG of jobs...",
            "output_file\tdate\trule\tlog-file(s)\tstatus\tplan",
            "results/a.h5\tWed\tshape\tresults/logs/shape/d/a.log\tok\tno update",
            "results/a2.h5\tWed\tshape\tresults/logs/shape/d/a.log\tok\tno update",  # the same job's other output
            "results/b.h5\tWed\tshape\tresults/logs/shape/d/b.log\tok\tupdate pending",
            "results/c.h5\t-\tpair\t-\tmissing\tupdate pending",
            "results/t.csv\tWed\ttables\tresults/logs/tables/tables.log\tok\tno update",
        ]
    )
    assert summary_benchmarks(text) == [
        ("shape", "results/benchmarks/shape/d/a.tsv"),
        ("tables", "results/benchmarks/tables/tables.tsv"),
    ]
    assert summary_benchmarks("nothing") == [] and wfc.paths.benchmark_of_log("results/other.log") is None
    records = [{"rule": "pair", "s": s, "max_rss_mb": m} for s, m in ((1.0, 100.0), (3.0, None), (8.0, 50.0))]
    assert tablefiles.benchmark_rows(records + [{"rule": "shape", "s": 0.5, "max_rss_mb": None}]) == [
        {"rule": "pair", "jobs": 3, "total_s": 12.0, "median_s": 3.0, "max_s": 8.0, "max_rss_mb": 100.0},
        {"rule": "shape", "jobs": 1, "total_s": 0.5, "median_s": 0.5, "max_s": 0.5, "max_rss_mb": None},
    ]


@pytest.mark.slow
def test_user_meshes_without_correspondence(tmp_path, tiny_meshes):
    cfg = with_datasets(
        {"bases": {"pcgau": {"q": 120}}, "k": 16, "methods": ["gt", "no17"], "no17": {"n_lb": 30, "icp": 1}},
        mine={
            "meshes": str(tiny_meshes / "pose*.off"),
            "correspondence": "none",
            "landmarks": {"pose0": [0, 100, 200, 300], "pose1": [0, 100, 200, 300]},
        },
    )
    check_ok(run_snakemake(tmp_path, cfg))
    pairs = tablefiles.read_csv(tmp_path / "results/tables/pairs.csv")
    assert len(pairs) == 2 * 2 and {r["method"] for r in pairs} == {"no17"} and all(r["age"] is None for r in pairs)
    assert "GT skipped" in (tmp_path / "results/tables/notes.md").read_text()
    assert len(tablefiles.read_csv(tmp_path / "results/tables/table1.csv")) == 1
    assert tablefiles.read_csv(tmp_path / "results/tables/table2.csv") == []


@pytest.mark.slow
def test_evaluation_geodesics_are_temporary_and_none_without_correspondence(tmp_path, tiny_meshes):
    """With heat-method evaluation geodesics, the dataset with ground truth gets one n x n matrix
    per shape, a temporary file removed once its metrics are made; the same meshes without
    correspondence get none (their shape metrics compute the rows they need: the same values bit
    for bit). Nothing of it is left in results/, and the AGE is pcgau.pipeline.evaluate's."""
    from pcgau import pipeline
    from pcgau.geometry.correspondence import Correspondence
    from pcgau.io.artifacts import read_shape
    from pcgau.io.store import read_artifact

    one = {"meshes": str(tiny_meshes / "pose*.off"), "pairs": [["pose0", "pose1"]], "landmarks": None}
    cfg = with_datasets(
        {"bases": {"pcgau": {"q": 120}}, "k": 16, "methods": ["gt", "no17"], "no17": {"n_lb": 30, "icp": 1}},
        vts=dict(one, correspondence="vts"),
        free=dict(one, correspondence="none"),
    )
    cfg["evaluation"] = {"geodesics": "heat"}
    jobs = planned_jobs(tmp_path, cfg)
    assert jobs["evalgeo"] == 2 and jobs["shape_metrics"] == 2 * 2 * 2, jobs  # vts's 2 shapes only
    check_ok(run_snakemake(tmp_path, cfg, "results/tables/pairs.csv"))
    res = tmp_path / "results"
    assert not list(res.glob("*/evalgeo/*.h5")) and (res / "benchmarks/evalgeo/vts").is_dir()  # made, then removed
    assert not (res / "benchmarks/evalgeo/free").exists() and not (res / "logs/evalgeo/free").exists()
    shapes = {(r["dataset"], r["shape"], r["basis"]): r for r in tablefiles.read_csv(res / "tables/shapes.csv")}
    for (dataset, shape, basis), row in shapes.items():
        if dataset == "free":  # rows computed, and the vts dataset's from its matrix: the same
            assert all(row[m] == shapes["vts", shape, basis][m] for m in ("egdc", "mgd", "dis")), (shape, basis)
    M, N = read_shape(res / "vts/shapes/pose0.h5"), read_shape(res / "vts/shapes/pose1.h5")
    corr = Correspondence.from_vts(tiny_meshes / "pose0.vts", tiny_meshes / "pose1.vts", M.n, N.n)
    p2p = read_artifact(res / "vts/maps/pose0__pose1/lb_no17_k16.h5")[0]["p2p"]
    age = read_artifact(res / "vts/metrics/pairs/pose0__pose1/lb_no17_k16.h5")[1]["age"]
    assert age == pipeline.evaluate(M, p2p, corr, geodesics="heat")[1] and age > 0


@pytest.mark.slow
def test_a_dataset_without_landmarks_runs_no17_and_zoomout_as_the_library(tmp_path, tiny_meshes):
    """No landmarks: NO17 and ZoomOut from WKS alone, with the orientation term, the maps and
    AGEs of pcgau.pipeline.match and evaluate with the same parameters."""
    from pcgau import pipeline
    from pcgau.geometry.correspondence import Correspondence
    from pcgau.io.artifacts import read_basis, read_shape, with_lb
    from pcgau.io.store import read_artifact

    cfg = with_datasets(
        {
            "bases": {"pcgau": {"q": 120}},
            "k": 16,
            "methods": ["no17", "zoomout"],
            # fixed_iters 0: after fixed-size iterations the term's effect on this tiny pair is gone;
            # upsample and start own: under auto, LB's second path would be PC-GAU's (alt)
            "no17": {"n_lb": 30, "icp": 1, "orient": 2.0, "fixed_iters": 0, "start": "own"},
            "zoomout": {"k0": 8, "upsample": "own"},
        },
        mine={"meshes": str(tiny_meshes / "*.off"), "correspondence": "vts", "pairs": [["pose0", "remesh0"]]},
    )
    check_ok(run_snakemake(tmp_path, cfg, "results/tables/pairs.csv"))
    assert "NO17 and ZoomOut without landmarks" in (tmp_path / "results/tables/notes.md").read_text()
    r = tmp_path / "results/mine"
    M, N = read_shape(r / "shapes/pose0.h5"), read_shape(r / "shapes/remesh0.h5")
    with_lb(M, r / "bases/pose0/lb_k30.h5")
    with_lb(N, r / "bases/remesh0/lb_k30.h5")
    assert read_artifact(r / "maps/pose0__remesh0/lb_no17_k16.h5")[0]["landmarks_M"].size == 0
    corr = Correspondence.from_vts(tiny_meshes / "pose0.vts", tiny_meshes / "remesh0.vts", M.n, N.n)
    ages = {(row["basis"], row["method"]): row["age"] for row in tablefiles.read_csv(r.parent / "tables/pairs.csv")}
    for basis, name, kmax in (("lb", "lb", 30), ("pcgau", "pcgau_q120_s0.03_n1", 16)):
        PM, PN = (
            read_basis(r / f"bases/pose0/{name}_k{kmax}.h5")[0],
            read_basis(r / f"bases/remesh0/{name}_k{kmax}.h5")[0],
        )
        for method, extra in (("no17", {"start": "own"}), ("zoomout", {"k0": 8, "upsample": "own"})):
            C, p2p = pipeline.match(M, N, PM, PN, method, k=16, n_lb=30, icp=1, orient=2.0, fixed_iters=0, **extra)
            stored = read_artifact(r / f"maps/pose0__remesh0/{name}_{method}_k16.h5")[0]
            assert np.allclose(stored["C"], C) and np.array_equal(stored["p2p"], p2p)
            assert ages[basis, method] == pytest.approx(pipeline.evaluate(M, p2p, corr)[1], rel=1e-6)
            plain = pipeline.match(M, N, PM, PN, method, k=16, n_lb=30, icp=1, orient=0.0, fixed_iters=0, **extra)[0]
            assert not np.allclose(plain, C)  # the orientation term was on


@pytest.mark.parametrize(
    "name, change, message",
    [
        (
            "unknown_key",
            {"sigmaa": 0.05},
            "config (top level): Additional properties are not allowed ('sigmaa' was unexpected)",
        ),
        ("unknown_nested", {"bases": {"pcgau": {"sgima": 0.05}}}, "config bases.pcgau: Additional properties"),
        ("sigma_zero", {"bases": {"pcgau": {"sigma": 0}}}, "config bases.pcgau.sigma"),
        ("sigma_negative", {"bases": {"pcgau": {"sigma": [0.05, -0.1]}}}, "config bases.pcgau.sigma"),
        (
            "glob",
            {"datasets": {"mine": {"meshes": "/nonexistent/*.ply", "correspondence": "identity"}}},
            "matches no file",
        ),
        ("bad_mesh", {"datasets": {"mine": {"meshes": "BAD/*.off", "correspondence": "none"}}}, "bad.off"),
        ("figure_format", {"figures": {"format": ["png", "jpg"]}}, "config figures.format"),
        ("figure_dpi", {"figures": {"dpi": 20}}, "config figures.dpi"),
    ],
)
@pytest.mark.slow
def test_bad_config_stops_before_any_job(tmp_path, tiny_meshes, name, change, message):
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "good.off").write_text((tiny_meshes / "pose0.off").read_text())
    (bad / "bad.off").write_text("OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\nnot a number\n3 0 1 2\n3 0 2 3\n")
    change = yaml.safe_load(yaml.safe_dump(change).replace("BAD", str(bad)))
    proc = run_snakemake(tmp_path / "work", change, timeout=300)
    assert proc.returncode != 0
    err = proc.stderr
    lines = [ln for ln in err.splitlines() if "pcgau config error" in ln]
    assert len(lines) == 1 and message in lines[0], err[-3000:]
    assert "Traceback" not in err
    assert not (tmp_path / "work" / "results").exists()


def test_faust_user_dataset_reproduces_the_paper(tmp_path, data_dir):
    """FAUST, identity correspondence, the reference landmarks: PC-GAU beats LB on the GT C
    (Table 2) and on locality (Table 1)."""
    faust = data_dir / "faust"
    cfg = with_datasets(
        {"methods": ["gt"]},
        faust={
            "meshes": str(faust / "*.off"),
            "correspondence": "identity",
            "landmarks": [500, 1500, 2500, 3500, 4500, 5500],
            "up": "y",
            "pairs": [["tr_reg_000", "tr_reg_007"], ["tr_reg_020", "tr_reg_023"], ["tr_reg_007", "tr_reg_020"]],
        },
    )
    check_ok(run_snakemake(tmp_path, cfg, *TABLES))
    t1 = tablefiles.read_csv(tmp_path / "results/tables/table1.csv")
    t2 = tablefiles.read_csv(tmp_path / "results/tables/table2.csv")
    (row1,), (row2,) = t1, t2
    print("FAUST table1:", row1, "\nFAUST table2:", row2)
    assert row1["shapes"] == 4 and row1["egdc_pcgau"] > row1["egdc_lb"] and row1["mgd_pcgau"] < row1["mgd_lb"]
    assert row2["method"] == "gt" and row2["pairs"] == 3 and row2["age_pcgau"] < row2["age_lb"]
    assert row2["mre"] <= -0.15


def test_cat_lion_with_a_map_file(tmp_path, data_dir):
    """A non-isometric pair with different connectivity: correspondence by a map file (lion -> cat),
    landmarks given as lion (target) vertex ids."""
    cl = data_dir / "cat_lion"
    lion_ids = [int(line.split()[1]) for line in (cl / "landmarks.txt").read_text().split("\n") if line.strip()][:6]
    cfg = with_datasets(
        {"bases": {"pcgau": {"q": 300}}, "k": 30, "methods": ["gt", "no17"], "no17": {"n_lb": 100, "icp": 2}},
        catlion={
            "meshes": str(cl / "*-00.off"),
            "correspondence": "map",
            "maps": str(cl / "lion2cat"),
            "landmarks": lion_ids,
            "pairs": [["cat-00", "lion-00"]],
        },
    )
    check_ok(run_snakemake(tmp_path, cfg, *TABLES))
    pairs = tablefiles.read_csv(tmp_path / "results/tables/pairs.csv")
    assert len(pairs) == 4 and all(0 < r["age"] < 0.5 for r in pairs)
    shapes = tablefiles.read_csv(tmp_path / "results/tables/shapes.csv")
    assert len(shapes) == 4 and all(np.isfinite(r["egdc"]) for r in shapes)


def test_sweep_rows_and_plots(tmp_path):
    from pcgau import plots

    plan = wfc.make_plan(
        merged({"bases": {"pcgau": {"q": 100, "sigma": [0.05, 0.08]}}, "k": [20, 10], "zoomout": {"k0": 5}}),
        check_meshes=False,
    )
    assert plan.swept() == ["sigma", "k"]
    rows = [
        {"dataset": "d", "method": "gt", "basis": "pcgau", "age": a, "k": 20, "q": 100, "sigma": s, "normalize": True}
        | {"geodesics": "auto"}
        for s, a in ((0.05, 1.0), (0.08, 2.0))
    ]
    rows += [
        {
            "dataset": "d",
            "method": "gt",
            "basis": "pcgau",
            "age": 9.0,
            "k": 20,
            "q": 200,
            "sigma": 0.08,
            "normalize": True,
            "geodesics": "auto",
        },
        {
            "dataset": "d",
            "method": "gt",
            "basis": "lb",
            "age": 1.5,
            "k": 20,
            "q": None,
            "sigma": None,
            "normalize": None,
            "geodesics": None,
        },
        {
            "dataset": "d",
            "method": "gt",
            "basis": "lb",
            "age": 7.0,
            "k": 10,
            "q": None,
            "sigma": None,
            "normalize": None,
            "geodesics": None,
        },
    ]
    sel = plots.sweep_rows(rows, plan.sweep_params("sigma"))
    assert sorted(r["age"] for r in sel) == [1.0, 1.5, 2.0]
    assert sorted(r["age"] for r in plots.sweep_rows(rows, plan.sweep_params("k"))) == [1.0, 1.5, 7.0]
    plots.plot_sweep(sel, plan.sweep_params("sigma"), tmp_path / "sweep.png")
    plots.plot_times(
        [
            {"rule": "fmap", "jobs": 2, "total_s": 3.0, "median_s": 1.5},
            {"rule": "shape", "jobs": 1, "total_s": 0.5, "median_s": 0.5},
        ],
        tmp_path / "times.png",
    )
    assert (tmp_path / "sweep.png").stat().st_size > 1000 and (tmp_path / "times.png").stat().st_size > 1000


def test_template_averaging():
    from pcgau import plots

    V_ref = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]])
    # two shapes, template of 2 points: on the reference at vertices 0 and 2
    rows = [np.array([0, 2]), np.array([1, 0])]
    values = [np.array([1.0, 5.0, 3.0]), np.array([7.0, 5.0])]
    on_template = plots.template_mean(values, rows)
    assert np.allclose(on_template, [(1 + 5) / 2, (3 + 7) / 2])
    assert np.allclose(
        plots.template_to_vertices(on_template, rows[0], V_ref), [3.0, 3.0, 5.0]
    )  # vertex 1: nearest has 3
    assert np.allclose(plots.on_vertices(np.array([2.0]), np.array([1]), 3), [np.nan, 2.0, np.nan], equal_nan=True)
