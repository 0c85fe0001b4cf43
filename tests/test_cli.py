"""The ``pcgau`` command line on small generated meshes and on two real FAUST shapes.

Most runs call :func:`pcgau.cli.main` in-process (fast); a few run ``python -m pcgau.cli``
in a subprocess to check the real exit code and output streams. The helpers here (a grid
torus, an OFF writer, the in-process runner) are shared with ``test_bad_inputs.py``.
"""

import json
import os
import subprocess
import sys

import h5py
import numpy as np
import pytest

from meshes import torus, write_ints, write_off
from pcgau.artifacts import read_basis
from pcgau.cli import main

FAST_BASIS = ["--q", "50", "--k", "20"]


@pytest.fixture
def pair(tmp_path):
    """Paths of a 500-vertex torus and a deformed copy with the same connectivity."""
    V, F = torus()
    return write_off(tmp_path / "src.off", V, F), write_off(tmp_path / "tgt.off", torus(bend=0.15)[0], F)


@pytest.fixture
def cli(capsys):
    """Run ``main(argv)`` in-process: returns (exit code, stdout, stderr)."""

    def run(*argv):
        code = main([str(a) for a in argv])
        out, err = capsys.readouterr()
        return code, out, err

    return run


def run_subprocess(*argv, cwd=None):
    """Run ``python -m pcgau.cli`` in a subprocess."""
    return subprocess.run([sys.executable, "-m", "pcgau.cli", *map(str, argv)], capture_output=True, text=True,
                          cwd=cwd, timeout=600)


def last_json(stdout):
    """The JSON object on the last stdout line."""
    return json.loads(stdout.strip().splitlines()[-1])


def test_basis_pcgau_writes_an_orthonormal_artifact_that_inspect_describes(cli, pair, tmp_path):
    out = tmp_path / "res" / "src_pcgau.h5"
    code, stdout, stderr = cli("basis", pair[0], "--kind", "pcgau", *FAST_BASIS, "--sigma", "0.04", "-o", out)
    assert code == 0
    assert "computing PC-GAU basis" in stderr and "q=50" in stderr
    assert "n=500, k=20" in stdout
    with h5py.File(out) as f:
        phi, mass = f["Phi"][()], f["mass"][()]
        assert "evals" not in f
        params = json.loads(f.attrs["params"])
    assert phi.shape == (500, 20) and mass.shape == (500,)
    assert np.abs(phi.T @ (mass[:, None] * phi) - np.eye(20)).max() <= 1e-8
    assert mass.sum() == pytest.approx(1.0)  # unit total area
    assert np.array_equal(read_basis(out)[0], phi)  # the workflow's reader takes the CLI's file
    assert params == {"kind": "pcgau", "k": 20, "q": 50, "sigma": 0.04, "normalize": True,
                      "sampling": "euclidean", "largest_component": False}

    code, stdout, _ = cli("inspect", out)
    assert code == 0
    lines = stdout.splitlines()
    assert "  Phi  (500, 20)  float64" in lines
    assert "  param.q = 50" in lines and "  param.sigma = 0.04" in lines and "  param.kind = pcgau" in lines
    assert any(line.startswith("  inputs = ") and "src.off" in line for line in lines)


def test_basis_lb_stores_ascending_eigenvalues(cli, pair, tmp_path):
    out = tmp_path / "src_lb.h5"
    code, stdout, _ = cli("basis", pair[0], "--kind", "lb", "--k", "12", "-o", out)
    assert code == 0
    with h5py.File(out) as f:
        phi, mass, evals = f["Phi"][()], f["mass"][()], f["evals"][()]
        params = json.loads(f.attrs["params"])
    assert phi.shape == (500, 12) and evals.shape == (12,)
    assert np.abs(phi.T @ (mass[:, None] * phi) - np.eye(12)).max() <= 1e-8
    assert abs(evals[0]) < 1e-8 and np.all(np.diff(evals) > -1e-10)
    assert params == {"kind": "lb", "k": 12, "largest_component": False}


def test_basis_options_change_the_basis(cli, pair, tmp_path):
    a, b = tmp_path / "a.h5", tmp_path / "b.h5"
    assert cli("basis", pair[0], *FAST_BASIS, "-o", a)[0] == 0
    assert cli("basis", pair[0], *FAST_BASIS, "--no-normalize", "--sampling", "random", "-o", b)[0] == 0
    with h5py.File(a) as fa, h5py.File(b) as fb:
        assert not np.allclose(fa["Phi"][()], fb["Phi"][()])
        assert json.loads(fb.attrs["params"])["normalize"] is False
        assert fb.attrs["param.sampling"] == "random"


@pytest.mark.parametrize("basis", ["pcgau", "lb"])
def test_match_gt_on_a_deformed_torus_has_a_small_error(cli, pair, tmp_path, basis):
    out = tmp_path / "maps" / "map.txt"
    code, stdout, stderr = cli("match", *pair, "--basis", basis, "--method", "gt", *FAST_BASIS,
                               "--correspondence", "identity", "identity", "-o", out)
    assert code == 0
    result = last_json(stdout)
    assert {"age", "seconds", "basis", "method", "k", "n_source", "n_target"} <= set(result)
    assert (result["basis"], result["method"], result["k"], result["n_source"], result["n_target"]) == \
        (basis, "gt", 20, 500, 500)
    assert np.isfinite(result["age"]) and 0 <= result["age"] < 0.01
    assert result["seconds"] > 0
    p2p = np.loadtxt(out, dtype=np.int64)
    assert p2p.shape == (500,) and p2p.min() >= 0 and p2p.max() < 500
    assert np.mean(p2p == np.arange(500)) > 0.5  # the deformation is mild: most vertices map to themselves
    assert "matching" in stderr and "matching" not in stdout
    assert os.listdir(out.parent) == ["map.txt"]  # no temporary file left


def test_match_reads_map_and_vts_correspondences(cli, pair, tmp_path):
    mapfile = write_ints(tmp_path / "tgt2src.txt", np.arange(500))
    by_map = last_json(cli("match", *pair, "--method", "gt", *FAST_BASIS, "--correspondence", "map", mapfile)[1])
    by_id = last_json(cli("match", *pair, "--method", "gt", *FAST_BASIS, "--correspondence", "identity", "identity")[1])
    assert by_map["correspondence"] == "map" and by_map["age"] == pytest.approx(by_id["age"])

    rows = np.arange(0, 500, 5)  # 100 template points, the same vertex ids on both tori
    vts_M, vts_N = write_ints(tmp_path / "src.vts", rows + 1), write_ints(tmp_path / "tgt.vts", rows + 1)
    code, stdout, _ = cli("match", *pair, "--method", "gt", *FAST_BASIS, "--correspondence", vts_M, vts_N)
    result = last_json(stdout)
    assert code == 0 and result["correspondence"] == "vts"
    assert np.isfinite(result["age"]) and result["age"] < 0.02


def test_match_zoomout_with_landmarks_and_without_correspondence(cli, pair):
    fast = ["--basis", "lb", "--method", "zoomout", "--k", "20", "--k0", "10", "--lb-descriptors", "40"]
    code, stdout, stderr = cli("match", *pair, *fast, "--correspondence", "identity", "identity",
                               "--landmarks", "0,125,250,375")
    result = last_json(stdout)
    assert code == 0
    assert (result["method"], result["k"], result["k0"], result["n_landmarks"]) == ("zoomout", 20, 10, 4)
    assert np.isfinite(result["age"]) and result["age"] < 0.1

    code, stdout, _ = cli("match", *pair, *fast)
    result = last_json(stdout)
    assert code == 0 and result["age"] is None and result["correspondence"] is None


def test_match_zoomout_upsampled_in_lb(cli, pair):
    fast = ["--method", "zoomout", "--k", "20", "--k0", "10", "--lb-descriptors", "40", *FAST_BASIS,
            "--correspondence", "identity", "identity", "--landmarks", "0,125,250,375"]
    code, stdout, _ = cli("match", *pair, *fast, "--upsample", "lb")
    result = last_json(stdout)
    assert code == 0 and result["upsample"] == "lb"
    assert np.isfinite(result["age"]) and result["age"] < 0.1
    code, stdout, _ = cli("match", *pair, *fast, "--upsample", "auto")
    result = last_json(stdout)
    assert code == 0 and result["upsample"] == "auto" and np.isfinite(result["age"]) and result["age"] < 0.1
    code, _, stderr = cli("match", *pair, *fast, "--upsample", "pcgau")
    assert code == 2 and "invalid choice" in stderr


def test_help_of_each_subcommand_explains_defaults_and_gives_an_example(capsys):
    for command, expected in (("basis", "(default: 1000)"), ("match", "(default: 20)"), ("inspect", "artifact")):
        with pytest.raises(SystemExit) as exc:
            main([command, "--help"])
        assert exc.value.code == 0
        text = capsys.readouterr().out
        assert f"usage: pcgau {command}" in text and "example:" in text and expected in text


def test_subprocess_runs_match_and_keeps_stdout_for_results(pair, tmp_path):
    proc = run_subprocess("match", *pair, "--basis", "lb", "--method", "gt", "--k", "20",
                          "--correspondence", "identity", "identity", "-o", tmp_path / "m.txt")
    assert proc.returncode == 0, proc.stderr
    assert last_json(proc.stdout)["age"] < 0.01
    assert "loading" in proc.stderr and "loading" not in proc.stdout


@pytest.mark.slow
def test_faust_gt_pcgau_reaches_the_library_accuracy(data_dir, tmp_path):
    faust = data_dir / "faust"
    proc = run_subprocess("match", faust / "tr_reg_000.off", faust / "tr_reg_007.off", "--method", "gt",
                          "--basis", "pcgau", "--correspondence", "identity", "identity", "-o", tmp_path / "map.txt")
    assert proc.returncode == 0, proc.stderr
    result = last_json(proc.stdout)
    assert (result["n_source"], result["n_target"], result["k"], result["q"]) == (6890, 6890, 60, 1000)
    assert 0 < result["age"] < 0.012
    assert len(np.loadtxt(tmp_path / "map.txt", dtype=np.int64)) == 6890
