"""A basis added from outside the project: one plug-in file, written here, named in
``PCGAU_PLUGINS``; no project file is edited. It runs through the library, the command line
(its own option) and the workflow (its own config key and parameter grid, its own column
groups in Tables 1 and 2, its RE against the reference, every figure, a sweep of its
parameter)."""

import importlib.util
import json
import os

import numpy as np
import pytest

from harness import check_ok, merged, run_pcgau, run_snakemake, write_pair
from pcgau import pipeline, registry
from pcgau import workflow as wfc
from pcgau.evaluation import metrics, tables
from pcgau.geometry.shape import load_shape
from pcgau.io import tablefiles
from pcgau.io.store import read_artifact

PLUGIN = '''
"""A random basis, orthonormal in the mass inner product (a plug-in for the tests)."""
import numpy as np

from pcgau import registry


def compute(shape, k, seed=0):
    a = shape.mass.diagonal()
    X = np.random.default_rng(seed).standard_normal((shape.n, k))
    Q, _ = np.linalg.qr(np.sqrt(a)[:, None] * X)
    return Q / np.sqrt(a)[:, None]


registry.register(registry.Basis(
    "toyplug", "ToyPlug", "tab:green", compute,
    params=(registry.Param("seed", 0, "random seed", config=("bases", "toyplug", "seed")),)))
'''

CONFIG = {
    "datasets": {
        "synthetic": {
            "generate": {"seed": 0, "n_poses": 2, "n_remeshed": 0, "resolution": 1000},
            "pairs": [["pose0", "pose1"]],
            "landmarks": {"fps": 6},
        }
    },
    "bases": {
        "pcgau": {"q": 100},
        "toyplug": {"seed": [1, 2]},
        "pcgau_multi": {"q": 100, "sigmas": [0.02, 0.05]},
        "hybrid": {"k_lb": 4, "q": 100},
    },
    "k": 10,
    "methods": ["gt"],
    "figures": {"atoms": [1, 2]},
}


@pytest.fixture(scope="module")
def plugin(tmp_path_factory):
    """The plug-in file, also registered in this process (the plan is built here too)."""
    path = tmp_path_factory.mktemp("plugin") / "toyplug.py"
    path.write_text(PLUGIN)
    spec = importlib.util.spec_from_file_location("toyplug_in_tests", path)
    spec.loader.exec_module(importlib.util.module_from_spec(spec))
    yield path
    registry.unregister("toyplug")


def env_with(plugin):
    return dict(os.environ, PCGAU_PLUGINS=str(plugin))


def test_the_plugin_basis_in_the_library_and_the_cli(plugin, tmp_path):
    src, tgt = write_pair(tmp_path)  # a 500-vertex torus and a deformed copy
    M = load_shape(src)
    Phi = pipeline.basis(M, "toyplug", k=12, seed=3)
    assert Phi.shape == (M.n, 12) and metrics.orthonormality_error(Phi, M.mass) < 1e-10

    out = tmp_path / "toy.h5"
    proc = run_pcgau(
        "basis", src, "--basis", "toyplug", "--seed", "3", "--k", "12", "-o", out, env=env_with(plugin), timeout=120
    )
    assert proc.returncode == 0, proc.stderr
    d, p = read_artifact(out)
    assert p["basis"] == "toyplug" and p["seed"] == 3 and np.allclose(d["Phi"], Phi)
    proc = run_pcgau(
        "match",
        src,
        tgt,
        "--basis",
        "toyplug",
        "--method",
        "gt",
        "--k",
        "12",
        "--correspondence",
        "identity",
        "identity",
        env=env_with(plugin),
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    result = json.loads(proc.stdout.splitlines()[-1])
    assert result["basis"] == "toyplug" and result["age"] >= 0
    # without the plug-in the name is unknown, in one line
    env = dict(os.environ)
    env.pop("PCGAU_PLUGINS", None)
    proc = run_pcgau("basis", src, "--basis", "toyplug", "-o", tmp_path / "x.h5", env=env, timeout=120)
    assert proc.returncode == 2 and "invalid choice: 'toyplug'" in proc.stderr and not (tmp_path / "x.h5").exists()


def test_a_plugin_that_fails_to_import_is_one_line(tmp_path):
    bad = tmp_path / "broken.py"
    bad.write_text("raise RuntimeError('half-written plug-in')\n")
    proc = run_pcgau("basis", "--help", env=dict(os.environ, PCGAU_PLUGINS=str(bad)), timeout=120)
    assert proc.returncode == 2
    assert (
        proc.stderr.strip() == f"pcgau: error: PCGAU_PLUGINS: cannot import {bad}: RuntimeError: half-written plug-in"
    )


def test_the_plan_of_a_plugin_basis(plugin):
    plan = wfc.make_plan(merged(CONFIG), check_meshes=False)
    assert plan.display_order == ["pcgau", "pcgau_multi", "hybrid", "toyplug", "lb"]  # the merged config's order
    assert plan.basis_slugs() == [
        "pcgau_q100_s0.03_n1",
        "lb",
        "pcgau_multi_q100_s0.02-0.05_n1",
        "hybrid_l4_q100_s0.03_n1",
        "toyplug_seed1",
        "toyplug_seed2",
    ]
    assert plan.swept() == ["seed"] and plan.sweep_params("seed")["basis"] == "toyplug"
    assert plan.basis_inputs("synthetic", "pose0", "toyplug_seed1") == {"shape": "results/synthetic/shapes/pose0.h5"}
    with pytest.raises(wfc.ConfigError, match=r"^config bases.toyplug: unknown parameter 'sed'; ToyPlug takes seed$"):
        wfc.make_plan(merged(dict(CONFIG, bases={"toyplug": {"sed": 1}})), check_meshes=False)
    with pytest.raises(wfc.ConfigError, match=r"^config bases.toyplug.seed: must be an integer, got 0.5$"):
        wfc.make_plan(merged(dict(CONFIG, bases={"toyplug": {"seed": 0.5}})), check_meshes=False)
    with pytest.raises(wfc.ConfigError, match=r"^config reference: the reference basis 'lb' is left out"):
        wfc.make_plan(merged(dict(CONFIG, bases={"lb": False})), check_meshes=False)
    plan = wfc.make_plan(
        merged(dict(CONFIG, reference="pcgau", bases={"lb": False, "toyplug": {}})), check_meshes=False
    )
    assert plan.display_order == ["toyplug", "pcgau"] and plan.reference_basis == "pcgau"


@pytest.mark.slow
def test_the_workflow_compares_five_bases_with_a_plugin(plugin, tmp_path):
    """PC-GAU, its two variants (a list-valued parameter, LB eigenpairs as an input), the
    plug-in (a sweep of its seed) and LB, the reference."""
    proc = run_snakemake(tmp_path, CONFIG, env=env_with(plugin))
    check_ok(proc)
    plan = wfc.make_plan(merged(CONFIG), check_meshes=False)
    for f in plan.targets():
        assert (tmp_path / f).is_file() and (tmp_path / f).stat().st_size > 0, f
    assert "results/figures/sweep_seed.png" in plan.targets()
    pairs = tablefiles.read_csv(tmp_path / "results/tables/pairs.csv")
    assert {r["setting"] for r in pairs} == set(plan.basis_slugs())
    assert [r["seed"] for r in pairs if r["basis"] == "toyplug"] == [1, 2]
    t2 = tablefiles.read_csv(tmp_path / "results/tables/table2.csv")
    bases = [c.removeprefix("age_") for c in t2[0] if c.startswith("age_")]  # the run's order (its merged config's)
    assert set(bases) == set(plan.display_order) and bases[-1] == "lb"
    assert list(t2[0]) == list(tables.table2_columns(bases)) and [r["seed"] for r in t2] == [1, 2]
    assert {(r["pcgau_q"], r["pcgau_multi_q"], r["hybrid_q"], r["k_lb"]) for r in t2} == {(100, 100, 100, 4)}
    age = {r["setting"]: r["age"] for r in pairs}
    for row in t2:
        toy = age[f"toyplug_seed{row['seed']}"]
        assert (row["age_pcgau"], row["age_toyplug"], row["age_lb"]) == (age["pcgau_q100_s0.03_n1"], toy, age["lb"])
        assert (row["age_pcgau_multi"], row["age_hybrid"]) == (
            age["pcgau_multi_q100_s0.02-0.05_n1"],
            age["hybrid_l4_q100_s0.03_n1"],
        )
        assert np.isclose(row["mre_toyplug"], (toy - age["lb"]) / age["lb"])
        assert row["failed_toyplug"] == int(toy > tables.FAIL_RATIO * age["lb"])
    # the hybrid's first k_lb atoms are the LB file's eigenfunctions
    hybrid = read_artifact(tmp_path / "results/synthetic/bases/pose0/hybrid_l4_q100_s0.03_n1_k10.h5")[0]["Phi"]
    lb = read_artifact(tmp_path / plan.lb_file("synthetic", "pose0"))[0]["Phi"]
    assert np.array_equal(hybrid[:, :4], lb[:, :4])
    t1 = tablefiles.read_csv(tmp_path / "results/tables/table1.csv")
    assert list(t1[0]) == list(tables.table1_columns(bases)) and all(r["shapes"] == 2 for r in t1)
    shapes = tablefiles.read_csv(tmp_path / "results/tables/shapes.csv")
    assert all(r["orthonormality"] < 1e-8 for r in shapes) and {r["basis"] for r in shapes} == set(bases)
    # a random basis is not local: its EGDC is below PC-GAU's
    assert all(r["egdc_toyplug"] < r["egdc_pcgau"] for r in t1)
