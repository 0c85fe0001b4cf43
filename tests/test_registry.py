"""The registry of bases and methods: complete entries, one table of defaults that the YAML
config and schema agree with, and a basis (or method) added from a test without editing any
module."""

import copy
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from harness import merged
from meshes import torus, write_off
from pcgau import cli, pipeline, registry
from pcgau import workflow as wfc
from pcgau.errors import InputError
from pcgau.evaluation import metrics
from pcgau.geometry.shape import load_shape

REPO = Path(__file__).resolve().parent.parent
CONFIG = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
SCHEMA = yaml.safe_load((REPO / "config" / "schema.yaml").read_text())


def toy_compute(shape, k, seed=0):
    """``k`` random functions, orthonormalized in the mass inner product."""
    a = shape.mass.diagonal()
    X = np.random.default_rng(seed).standard_normal((shape.n, k))
    Q, _ = np.linalg.qr(np.sqrt(a)[:, None] * X)
    return Q / np.sqrt(a)[:, None]


def toy_basis():
    return registry.Basis(
        "toy",
        "Toy",
        "tab:green",
        toy_compute,
        params=(registry.Param("seed", 0, "random seed", ("bases", "toy", "seed")),),
    )


@pytest.fixture
def toy():
    with registry.registered(toy_basis()) as spec:
        yield spec
    assert "toy" not in registry.basis_names()


def test_every_entry_is_complete():
    assert registry.basis_names() == ("pcgau", "lb", "pcgau_multi", "hybrid", "pcgau_auto")
    assert registry.method_names() == ("gt", "no17", "zoomout", "partial")
    for b in registry.bases():
        assert b.label and b.color.startswith("tab:") and callable(b.compute)
        slug = b.file_slug()
        assert b.from_slug(slug) == {p.name: p.default for p in b.params if p.config}
        assert re.fullmatch(b.wildcard(), slug) and b.memory_mb(10000, 60, q=1000) > 0
        assert all(p.default == registry.DEFAULTS[p.name] for p in b.params)
    for m in registry.methods():
        assert m.label and callable(m.run)
        assert all(p.default == registry.DEFAULTS[p.name] for p in m.params)
    assert registry.basis("pcgau").needs_geodesics and not registry.basis("lb").needs_geodesics
    assert registry.basis("hybrid").needs_lb and not registry.basis("pcgau").needs_lb
    assert registry.method("gt").needs_gt and not registry.method("gt").needs_descriptors
    assert all(
        registry.method(m).needs_descriptors and not registry.method(m).needs_gt for m in ("no17", "zoomout", "partial")
    )


def test_unknown_names_are_one_line_input_errors():
    with pytest.raises(
        InputError, match=r"^basis: unknown basis 'x'; choose one of pcgau, lb, pcgau_multi, hybrid, pcgau_auto$"
    ):
        registry.basis("x")
    with pytest.raises(InputError, match=r"^method: unknown method 'x'; choose one of gt, no17, zoomout, partial$"):
        registry.method("x")
    with pytest.raises(ValueError, match="must be new"):
        registry.register(toy_basis().__class__("lb", "LB", "tab:blue", toy_compute))


def test_the_python_defaults_are_the_registry():
    assert pipeline.UPSAMPLE == ("own", "lb", "auto")
    args = cli.build_parser().parse_args(["match", "a.off", "b.off", "--method", "gt"])
    names = ("k", "q", "sigma", "k0", "icp", "n_lb", "upsample", "final_iters")
    assert tuple(getattr(args, k) for k in names) == tuple(registry.DEFAULTS[k] for k in names)
    assert cli.build_parser().parse_args(["basis", "a.off", "-o", "x.h5"]).sampling == registry.DEFAULTS["sampling"]


def test_the_paper_preset_is_one_setting_away_in_the_library_the_cli_and_the_workflow():
    """``PRESETS["paper"]`` and ``BASIS_PRESETS["paper"]`` (PC-GAU's) hold parameters that differ
    from the defaults; the command line's
    ``--preset paper`` takes them (an option given still wins), and the workflow's preset file
    sets exactly them, at their config keys."""
    paper, paper_basis = pipeline.PRESETS["paper"], pipeline.BASIS_PRESETS["paper"]
    assert paper and all(registry.DEFAULTS[k] != v for k, v in paper.items())
    pcgau_defaults = registry.basis("pcgau").defaults
    assert paper_basis and all(pcgau_defaults[k] != v for k, v in paper_basis.items())
    base = ["match", "a.off", "b.off", "--method", "zoomout"]
    parser = cli.build_parser()
    args = parser.parse_args([*base, "--preset", "paper"])
    parser.commands["match"].set_defaults(**paper, **paper_basis)
    both = {**paper, **paper_basis}
    assert {k: getattr(parser.parse_args([*base, "--preset", "paper"]), k) for k in both} == both
    assert parser.parse_args([*base, "--preset", "paper", "--fixed-iters", "3"]).fixed_iters == 3
    assert args.preset == "paper"
    keys = {p.name: p.config for m in registry.methods() for p in m.params if p.config}
    preset_file = yaml.safe_load((REPO / "config" / "presets" / "paper.yaml").read_text())
    expected = {"bases": {"pcgau": paper_basis}}
    for name, value in paper.items():
        section, key = keys[name]
        expected.setdefault(section, {})[key] = value
    assert preset_file == expected


def config_params():
    """Every (entry, param) of the registry that the workflow config exposes."""
    entries = (*registry.bases(), *registry.methods(), *registry.metrics())
    return [(e, p) for e in entries for p in e.params if p.config]


def test_config_yaml_holds_the_registry_defaults():
    assert CONFIG["k"] == registry.DEFAULTS["k"]
    assert list(CONFIG["bases"]) == list(registry.basis_names())
    # every method but partial (for partial shapes: a dataset's methods, docs/partial.md)
    assert CONFIG["methods"] == [m for m in registry.method_names() if m != "partial"]
    run = [name for name, spec in CONFIG["bases"].items() if spec is not False]
    assert run == [registry.DEFAULTS["basis"], registry.DEFAULTS["reference"]]  # the paper's comparison; the others off
    for entry, p in config_params():
        if p.config[0] == "bases" and p.config[1] not in run:
            continue
        value = CONFIG
        for key in p.config:
            value = value[key]
        assert value == p.default, f"config.yaml {'.'.join(p.config)}={value!r}, {entry.name}.{p.name}={p.default!r}"


def test_schema_enums_and_keys_are_the_registry():
    """The config's schema: config/schema.yaml with a block per registered basis, and each
    method's and metric's parameters, generated from the registry (defaults and choices included)."""
    from pcgau.workflow.schema import config_schema

    props = config_schema(SCHEMA)["properties"]
    assert "pcgau" not in SCHEMA["properties"]["bases"].get("properties", {})  # generated, not written twice
    assert props["zoomout"]["properties"]["upsample"]["enum"] == list(registry.UPSAMPLE)
    assert props["no17"]["properties"]["n_lb"]["default"] == registry.DEFAULTS["n_lb"]
    # method names are checked by the plan against the registry (plug-ins too), not by an enum
    assert props["methods"]["items"] == {"type": "string"}
    with pytest.raises(
        wfc.ConfigError, match=r"^config methods: unknown method 'x'; choose from gt, no17, zoomout, partial$"
    ):
        wfc.make_plan(dict(CONFIG, methods=["gt", "x"]), check_meshes=False)
    assert list(props["bases"]["properties"]) == list(registry.basis_names())
    for b in registry.bases():
        exposed = [p.config[-1] for p in b.params if p.config]
        assert list(props["bases"]["properties"][b.name]["properties"]) == exposed
    for _, p in config_params():
        node = props
        for key in p.config[:-1]:
            node = node[key]["properties"]
        assert p.config[-1] in node


def test_a_toy_basis_runs_through_the_pipeline_and_the_cli(toy, tmp_path, capsys):
    V, F = torus()
    src = write_off(tmp_path / "src.off", V, F)
    tgt = write_off(tmp_path / "tgt.off", torus(bend=0.15)[0], F)
    M = load_shape(src)
    Phi = pipeline.basis(M, "toy", k=12, seed=3, q=50)  # another basis's parameter is ignored
    assert Phi.shape == (500, 12) and metrics.orthonormality_error(Phi, M.mass) < 1e-10
    assert "toy" in pipeline.BASES
    with pytest.raises(InputError, match="unknown parameter 'sed'"):
        pipeline.basis(M, "toy", k=12, sed=3)

    assert cli.main(["basis", str(src), "--basis", "toy", "--k", "12", "-o", str(tmp_path / "toy.h5")]) == 0
    out, err = capsys.readouterr()
    assert "computing Toy basis" in err and "(k=12)" in err and "Toy basis of" in out
    assert (
        cli.main(
            [
                "match",
                str(src),
                str(tgt),
                "--basis",
                "toy",
                "--method",
                "gt",
                "--k",
                "12",
                "--correspondence",
                "identity",
                "identity",
            ]
        )
        == 0
    )
    out, _ = capsys.readouterr()
    assert '"basis": "toy"' in out and '"q"' not in out
    assert cli.main(["basis", str(src), "--basis", "toy", "--k", "600", "-o", str(tmp_path / "big.h5")]) == 2
    assert "k=600 exceeds the number of vertices" in capsys.readouterr().err

    assert toy.file_slug({"seed": 7}) == "toy_seed7" and toy.from_slug("toy_seed7") == {"seed": 7}
    plan = wfc.make_plan(merged({"bases": {"toy": {"seed": [7, 8]}}}), check_meshes=False)
    assert plan.setting("toy_seed7").params == {"seed": 7}
    assert re.fullmatch(plan.wildcard_constraints()["basis"], "toy_seed7")
    assert re.fullmatch(toy.wildcard(), "toy_seed7") and not re.fullmatch(toy.wildcard(), "toy_seedx")
    assert wfc.resources_mb("toy", 1000, k=10) == int(300 + 30 * 1000 * 10 * 8e-6)


def test_the_cli_refuses_a_basis_once_unregistered(toy, capsys):
    registry.unregister("toy")
    try:
        assert cli.main(["basis", "a.off", "--basis", "toy", "-o", "x.h5"]) == 2
        assert "invalid choice: 'toy'" in capsys.readouterr().err
    finally:
        registry.register(toy)


def test_a_method_that_needs_descriptors_gets_lb_eigenpairs_and_landmarks():
    method = registry.Method("toydescr", "ToyD", lambda *a, **k: None, needs_descriptors=True)
    with registry.registered(method):
        assert "toydescr" in pipeline.METHODS
        plan = wfc.make_plan(dict(CONFIG, methods=["gt"]))
        assert plan.lb_k("synthetic") == plan.kmax
        plan = wfc.make_plan(dict(CONFIG, methods=["gt", "toydescr"]))
        assert plan.lb_k("synthetic") == max(plan.kmax, plan.n_lb)
        config = copy.deepcopy(CONFIG)
        del config["datasets"]["synthetic"]["landmarks"]
        ds = wfc.make_plan(dict(config, methods=["gt", "toydescr"])).datasets["synthetic"]
        assert ds.methods == ["gt", "toydescr"] and any("ToyD without landmarks" in n for n in ds.notes)
    assert "toydescr" not in registry.method_names()


def test_zoomout_s_polish_gets_its_lb_eigenpairs_on_any_path():
    """``zoomout.polish``: the LB stage computes that many eigenpairs when more than NO17's, and a
    ZoomOut job upsampled in its own basis still reads them (no new solve in the pair job)."""
    config = copy.deepcopy(CONFIG)
    config.update(methods=["gt", "zoomout"], zoomout={"polish": 250, "upsample": "own", "init": "k0"})
    plan = wfc.make_plan(config)
    assert plan.lb_k("synthetic") == 250 and "eigen" in plan.second_path_inputs(
        "zoomout", "synthetic", "pose0", "pcgau"
    )
    config["zoomout"]["polish"] = "k"  # as many as the basis has atoms: no more than k or NO17's
    plan = wfc.make_plan(config)
    assert plan.lb_k("synthetic") == max(plan.kmax, plan.n_lb) and "eigen" in plan.second_path_inputs(
        "zoomout", "synthetic", "pose0", "pcgau"
    )
    config["zoomout"]["polish"] = 0
    plan = wfc.make_plan(config)
    assert plan.lb_k("synthetic") == max(plan.kmax, plan.n_lb) and not plan.second_path_inputs(
        "zoomout", "synthetic", "pose0", "pcgau"
    )


def test_a_pair_metric_is_a_column_of_the_pairs_table():
    """A pair metric registered from a test: computed beside the AGE for a map, and a column of
    pairs.csv after the built-in ones' (the AGE, and up to symmetry); gone with its entry."""
    from pcgau.evaluation import pair_metrics, tables
    from pcgau.geometry.correspondence import Correspondence
    from pcgau.geometry.shape import Shape

    def hits(ctx):
        exact = ctx.p2p[ctx.corr.corr_N] == ctx.corr.corr_M
        return {"hit": exact}, {"hits": float(exact.mean())}

    V, F = torus()
    M = Shape("t", V, F)
    corr = Correspondence.identity(M.n, M.n)
    p2p = np.arange(M.n)
    p2p[: M.n // 4] = (p2p[: M.n // 4] + 1) % M.n  # a quarter of the points one vertex off
    metric = registry.Metric("hits", hits, ("hits",), "share of exact hits", scope="pair")
    builtin = ("method", "age", "age_sym", "age_up_to_sym", "mirrored", "coverage")
    with registry.registered(metric):
        assert tables.pair_columns(["lb"])[5:13] == builtin + ("hits", "k")
        arrays, values = pair_metrics.compute_all(pair_metrics.PairContext(M, M, p2p, corr))
        assert values["hits"] == 0.75 and values["age"] > 0 and values["points"] == M.n
        assert set(arrays) == {"error", "corr_M", "corr_N", "hit"} and arrays["hit"].sum() == M.n - M.n // 4
    assert tables.pair_columns(["lb"])[5:12] == builtin + ("k",)
