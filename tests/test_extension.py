"""A method with a parameter of its own, a per-shape metric and a figure, added from outside the
project: the three plug-in files are CONTRIBUTING.md's worked examples, taken from it as written
(so that the examples stay true), named in ``PCGAU_PLUGINS``; no project file is edited. Each
runs through the library, the command line (the method's option in ``pcgau match --help``) and
the workflow (the config keys accepted, the rule params, the table column, the figure's file and
its caption in the report)."""

import csv
import importlib.util
import json
import os
import re

import numpy as np
import pytest

from harness import REPO, check_ok, run_pcgau, run_snakemake, write_pair
from pcgau import pipeline, registry
from pcgau.evaluation.shape_metrics import ShapeContext, compute_all
from pcgau.geometry.correspondence import Correspondence
from pcgau.geometry.shape import load_shape
from pcgau.io.store import read_artifact
from pcgau.matching.descriptors import no17_descriptors, project

FILES = ("my_method.py", "my_metric.py", "my_figure.py")
LANDMARKS = [0, 100, 200, 300, 400]


def examples():
    """CONTRIBUTING.md's plug-in files, ``{name: text}``: each ```python block whose first line is
    ``# <name>``, and the ```rst block of the figure's caption."""
    text = (REPO / "CONTRIBUTING.md").read_text()
    out = {}
    for body in re.findall(r"```python\n(.*?)```", text, re.S):
        first = body.splitlines()[0]
        if first.startswith("# ") and first[2:] in FILES:
            out[first[2:]] = body
    out["energy.rst"] = re.search(r"```rst\n(.*?)```", text, re.S).group(1)
    return out


@pytest.fixture(scope="module")
def plugins(tmp_path_factory):
    """The three files and the caption in a folder, and the environment that names them."""
    folder = tmp_path_factory.mktemp("plugins")
    found = examples()
    assert set(found) == set(FILES) | {"energy.rst"}, sorted(found)
    for name, text in found.items():
        (folder / name).write_text(text)
    env = dict(os.environ, PCGAU_PLUGINS=",".join(str(folder / f) for f in FILES))
    return folder, env


@pytest.fixture
def registered(plugins):
    """The plug-ins registered in this process for one test, then removed."""
    folder, _ = plugins
    kinds = ("basis", "method", "metric", "figure")
    before = {kind: {e.name for e in registry.entries(kind)} for kind in kinds}
    for name in FILES:
        spec = importlib.util.spec_from_file_location(f"contributing_{name[:-3]}", folder / name)
        spec.loader.exec_module(importlib.util.module_from_spec(spec))
    added = [e for kind in kinds for e in registry.entries(kind) if e.name not in before[kind]]
    assert sorted(e.name for e in added) == ["energy", "lsq", "spread"]
    yield
    for entry in added:
        registry.unregister(entry)


def test_the_method_and_the_metric_in_the_library(registered, tmp_path):
    src, tgt = write_pair(tmp_path)
    M, N = load_shape(src), load_shape(tgt)
    PM, PN = (pipeline.basis(S, "pcgau", k=12, q=50) for S in (M, N))
    lm = Correspondence.identity(M.n, N.n).landmarks(LANDMARKS)
    C, p2p = pipeline.match(M, N, PM, PN, "lsq", landmarks=lm, k=12, alpha=0.01)
    # the ridge least-squares solution, solved here as an augmented least-squares system
    dM, dN = no17_descriptors(M.lb(200), N.lb(200), M.mass, *lm)
    A, B = project(dM, PM, M.mass), project(dN, PN, N.mass)
    stacked = np.linalg.lstsq(np.vstack([A.T, np.sqrt(0.01) * np.eye(12)]), np.vstack([B.T, np.zeros((12, 12))]))[0]
    assert C.shape == (12, 12) and np.allclose(C, stacked.T, atol=1e-10)
    assert p2p.shape == (N.n,) and 0 <= p2p.min() and p2p.max() < M.n
    assert not np.allclose(pipeline.match(M, N, PM, PN, "lsq", landmarks=lm, k=12, alpha=10.0)[0], C)
    assert pipeline.method_params("lsq", {"alpha": 0.5, "k0": 3}) == {"alpha": 0.5}  # its own, checked
    with pytest.raises(Exception, match="alpha: must be > 0"):
        pipeline.match(M, N, PM, PN, "lsq", landmarks=lm, k=12, alpha=-1.0)
    # the metric, with the built-in ones, at two sizes
    a = M.mass.diagonal()
    for k, (arrays, values) in zip((6, 12), compute_all(ShapeContext(M, PM), [6, 12], {"spread": {"level": 0.1}})):
        support = np.abs(PM[:, :k]) > 0.1 * np.abs(PM[:, :k]).max(axis=0)
        share = (a[:, None] * support).sum(axis=0) / a.sum()
        assert np.array_equal(arrays["spread"], share) and values["spread"] == pytest.approx(share.mean())
        assert 0 < values["spread"] < 1 and {"egdc", "mgd", "dis", "orthonormality"} <= set(values)
    assert os.path.isfile(registry.figure("energy").caption)


def test_the_method_on_the_command_line(plugins, tmp_path):
    _, env = plugins
    helped = run_pcgau("match", "--help", env=env)
    assert helped.returncode == 0 and "--alpha" in helped.stdout and "least squares" in helped.stdout
    src, tgt = write_pair(tmp_path)
    proc = run_pcgau(
        "match", src, tgt, "--method", "lsq", "--alpha", "0.01", "--q", "50", "--k", "12",
        "--correspondence", "identity", "identity", "--landmarks", ",".join(map(str, LANDMARKS)), env=env,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    result = json.loads(proc.stdout.splitlines()[-1])
    assert result["method"] == "lsq" and result["alpha"] == 0.01 and 0 <= result["age"] < 1
    bad = run_pcgau("match", src, tgt, "--method", "lsq", "--alpha", "0", "--q", "50", "--k", "12", env=env)
    assert (
        bad.returncode == 2
        and bad.stderr.strip().splitlines()[-1] == "pcgau: error: alpha: must be > 0 and finite, got 0.0"
    )


CONFIG = {
    "datasets": {
        "synthetic": {
            "generate": {"seed": 0, "n_poses": 2, "n_remeshed": 0, "resolution": 1000},
            "pairs": [["pose0", "pose1"]],
            "landmarks": {"fps": 6},
        }
    },
    "bases": {"pcgau": {"q": 100}},
    "k": 10,
    "methods": ["gt", "lsq"],
    "lsq": {"alpha": 0.01},  # the method's own config key
    "metrics": {"level": 0.2},  # the metric's
    "figures": {"format": "png", "pairs": 1},
}


@pytest.fixture(scope="module")
def run(plugins, tmp_path_factory):
    """The workflow with the three plug-ins, then its report."""
    _, env = plugins
    folder = tmp_path_factory.mktemp("run")
    check_ok(run_snakemake(folder, CONFIG, env=env))
    check_ok(run_snakemake(folder, CONFIG, "--report", "report.html", env=env))
    return folder, env


@pytest.mark.slow
def test_the_three_in_the_workflow(run):
    folder, env = run
    maps = folder / "results" / "synthetic" / "maps" / "pose0__pose1"
    d, p = read_artifact(maps / "pcgau_q100_s0.03_n1_lsq_k10.h5")
    n_target = read_artifact(folder / "results" / "synthetic" / "shapes" / "pose1.h5")[1]["n"]
    assert p["method"] == "lsq" and p["alpha"] == 0.01 and d["C"].shape == (10, 10) and d["p2p"].shape == (n_target,)
    with open(folder / "results" / "tables" / "pairs.csv") as fh:
        rows = [r for r in csv.DictReader(fh) if r["method"] == "lsq"]
    assert {r["basis"] for r in rows} == {"pcgau", "lb"} and all(0 <= float(r["age"]) < 1 for r in rows)
    with open(folder / "results" / "tables" / "shapes.csv") as fh:
        shapes = list(csv.DictReader(fh))
    assert shapes and all(0 < float(r["spread"]) < 1 for r in shapes)  # the metric's column
    record = read_artifact(folder / "results" / "synthetic" / "metrics" / "shapes" / "pose0" / "lb_k10_s80_t10.h5")[1]
    row = next(r for r in shapes if (r["shape"], r["basis"], r["k"]) == ("pose0", "lb", "10"))
    assert record["level"] == 0.2 and float(row["spread"]) == record["spread"]  # the job's value, in the table
    png = folder / "results" / "figures" / "synthetic" / "energy.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    report = (folder / "report.html").read_text(errors="replace")
    assert "Cumulative Dirichlet energy" in report and "how fast each basis climbs in frequency" in report
    assert "mean share of the area where an atom exceeds a tenth of its peak" in report  # the metric's caption


@pytest.mark.slow
def test_a_new_alpha_reruns_the_methods_maps_only(run):
    """The method's parameter reaches its jobs as params: a new value reruns its maps (and the
    tables and figures after them), nothing else."""
    folder, env = run
    proc = run_snakemake(folder, dict(CONFIG, lsq={"alpha": 0.05}), "-n", env=env)
    check_ok(proc)
    jobs = dict(re.findall(r"^(\w+)\s+(\d+)$", proc.stdout.split("Job stats:")[1].split("Reasons")[0], re.M))
    assert jobs.get("pair") == "2"  # the lsq maps of the pair, with both bases; gt's are kept
    assert not {"basis_pcgau", "basis_lb", "shape_metrics", "geodesics"} & set(jobs), jobs
