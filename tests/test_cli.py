"""The ``pcgau`` command line on small generated meshes and on two real FAUST shapes.

Most runs call :func:`pcgau.cli.main` in-process (fast); a few run ``python -m pcgau.cli``
in a subprocess to check the real exit code and output streams (``cli`` and ``pair`` are
fixtures of ``conftest.py``; ``run_pcgau`` and ``FAST_BASIS`` come from :mod:`harness`).
"""

import json
import os

import h5py
import numpy as np
import pytest

from harness import FAST_BASIS, run_pcgau
from meshes import torus, write_ints, write_off
from pcgau import cli as pcgau_cli
from pcgau import registry
from pcgau.cli import main
from pcgau.cliparser import values_of
from pcgau.geometry.shape import load_shape
from pcgau.io.artifacts import read_basis
from pcgau.params import Param
from pcgau.registry import Basis


def last_json(stdout):
    """The JSON object on the last stdout line."""
    return json.loads(stdout.strip().splitlines()[-1])


def test_basis_pcgau_writes_an_orthonormal_artifact_that_inspect_describes(cli, pair, tmp_path):
    out = tmp_path / "res" / "src_pcgau.h5"
    code, stdout, stderr = cli("basis", pair[0], "--basis", "pcgau", *FAST_BASIS, "--sigma", "0.04", "-o", out)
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
    assert params == {
        "basis": "pcgau",
        "k": 20,
        "q": 50,
        "sigma": 0.04,
        "normalize": True,
        "geodesics": "auto",
        "sampling": "euclidean",
        "cloud_neighbours": 10,
        "largest_component": False,
    }

    code, stdout, _ = cli("inspect", out)
    assert code == 0
    lines = stdout.splitlines()
    assert "  Phi  (500, 20)  float64" in lines
    assert "  param.q = 50" in lines and "  param.sigma = 0.04" in lines and "  param.basis = pcgau" in lines
    assert any(line.startswith("  inputs = ") and "src.off" in line for line in lines)


def test_basis_lb_stores_ascending_eigenvalues(cli, pair, tmp_path):
    out = tmp_path / "src_lb.h5"
    code, stdout, _ = cli("basis", pair[0], "--basis", "lb", "--k", "12", "-o", out)
    assert code == 0
    with h5py.File(out) as f:
        phi, mass, evals = f["Phi"][()], f["mass"][()], f["evals"][()]
        params = json.loads(f.attrs["params"])
    assert phi.shape == (500, 12) and evals.shape == (12,)
    assert np.abs(phi.T @ (mass[:, None] * phi) - np.eye(12)).max() <= 1e-8
    assert abs(evals[0]) < 1e-8 and np.all(np.diff(evals) > -1e-10)
    assert params == {"basis": "lb", "k": 12, "largest_component": False}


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
    code, stdout, stderr = cli(
        "match",
        *pair,
        "--basis",
        basis,
        "--method",
        "gt",
        *FAST_BASIS,
        "--correspondence",
        "identity",
        "identity",
        "-o",
        out,
    )
    assert code == 0
    result = last_json(stdout)
    assert {"age", "seconds", "basis", "method", "k", "n_source", "n_target"} <= set(result)
    assert (result["basis"], result["method"], result["k"], result["n_source"], result["n_target"]) == (
        basis,
        "gt",
        20,
        500,
        500,
    )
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
    fast = "--basis lb --method zoomout --k 20 --k0 10 --n-lb 40 --upsample own --start own".split()
    code, stdout, stderr = cli(
        "match", *pair, *fast, "--correspondence", "identity", "identity", "--landmarks", "0,125,250,375"
    )
    result = last_json(stdout)
    assert code == 0
    assert (result["method"], result["k"], result["k0"], result["n_landmarks"]) == ("zoomout", 20, 10, 4)
    assert np.isfinite(result["age"]) and result["age"] < 0.1
    # the matching stage reports its progress (it was silent for 46 s on a 19k-vertex pair)
    lines = stderr.splitlines()
    assert "  NO17: descriptors from 40 LB eigenpairs of each shape" in lines and "  ZoomOut: 10 to 20 atoms" in lines
    assert lines.index("  ZoomOut: 10 to 20 atoms") > next(i for i, ln in enumerate(lines) if ln.startswith("matching"))

    code, stdout, _ = cli("match", *pair, *fast)
    result = last_json(stdout)
    assert code == 0 and result["age"] is None and result["correspondence"] is None


@pytest.mark.parametrize("method", ["no17", "zoomout"])
def test_match_without_landmarks_takes_orient_and_gives_the_librarys_map(cli, pair, tmp_path, method):
    """``pcgau match`` without ``--landmarks``: NO17 (or ZoomOut) from WKS alone with the
    orientation term, the map of pcgau.pipeline.match with the same parameters."""
    from pcgau import pipeline
    from pcgau.geometry.correspondence import Correspondence

    fast = ["--basis", "lb", "--method", method, "--k", "20", "--k0", "10", "--n-lb", "40", "--icp", "1"]
    # auto's second path would need PC-GAU's q <= n
    fast += ["--start", "own", *(["--upsample", "own"] if method == "zoomout" else [])]
    out = tmp_path / "map.txt"
    code, stdout, _ = cli("match", *pair, *fast, "--orient", "2", "--correspondence", "identity", "identity", "-o", out)
    result = last_json(stdout)
    assert code == 0 and result["orient"] == 2.0 and result["n_landmarks"] == 0
    M, N = load_shape(pair[0]), load_shape(pair[1])
    PM, PN = pipeline.basis(M, "lb", 20), pipeline.basis(N, "lb", 20)
    params = dict(k=20, n_lb=40, icp=1, start="own", **({"k0": 10, "upsample": "own"} if method == "zoomout" else {}))
    _, p2p = pipeline.match(M, N, PM, PN, method, orient=2.0, **params)
    assert np.array_equal(np.loadtxt(out, dtype=np.int64), p2p)
    assert result["age"] == pytest.approx(pipeline.evaluate(M, p2p, Correspondence.identity(M.n, N.n))[1])
    _, p2p_plain = pipeline.match(M, N, PM, PN, method, orient=0.0, **params)
    assert not np.array_equal(p2p, p2p_plain)  # the term changes the map
    code, _, stderr = cli("match", *pair, *fast, "--orient", "-1")
    assert code == 2 and "orient" in stderr and "must be >= 0" in stderr and "Traceback" not in stderr


def test_match_preset_paper_is_the_librarys_paper_pipeline(cli, pair, tmp_path):
    """``--preset paper``: NO17 with ICP only and ZoomOut upsampled in the basis, the map of
    ``pipeline.match(..., **PRESETS["paper"])``."""
    from pcgau import pipeline

    fast = ["--basis", "lb", "--method", "zoomout", "--k", "20", "--k0", "10", "--n-lb", "40", "--icp", "1"]
    lm = ["--correspondence", "identity", "identity", "--landmarks", "0,125,250,375"]
    out = tmp_path / "map.txt"
    code, stdout, _ = cli("match", *pair, *fast, *lm, "--preset", "paper", "-o", out)
    result = last_json(stdout)
    assert code == 0 and (result["fixed_iters"], result["upsample"]) == (0, "own")
    M, N = load_shape(pair[0]), load_shape(pair[1])
    PM, PN = pipeline.basis(M, "lb", 20), pipeline.basis(N, "lb", 20)
    landmarks = (np.array([0, 125, 250, 375]),) * 2
    kw = dict(k=20, k0=10, n_lb=40, icp=1, landmarks=landmarks)
    _, paper = pipeline.match(M, N, PM, PN, "zoomout", **kw, **pipeline.PRESETS["paper"])
    assert np.array_equal(np.loadtxt(out, dtype=np.int64), paper)


def test_match_zoomout_upsampled_in_lb(cli, pair):
    fast = [
        "--method",
        "zoomout",
        "--k",
        "20",
        "--k0",
        "10",
        "--n-lb",
        "40",
        *FAST_BASIS,
        "--correspondence",
        "identity",
        "identity",
        "--landmarks",
        "0,125,250,375",
    ]
    code, stdout, _ = cli("match", *pair, *fast, "--upsample", "lb")
    result = last_json(stdout)
    assert code == 0 and result["upsample"] == "lb"
    assert np.isfinite(result["age"]) and result["age"] < 0.1
    code, stdout, _ = cli("match", *pair, *fast, "--upsample", "auto")
    result = last_json(stdout)
    assert code == 0 and result["upsample"] == "auto" and np.isfinite(result["age"]) and result["age"] < 0.1
    code, _, stderr = cli("match", *pair, *fast, "--upsample", "pcgau")
    assert code == 2 and "invalid choice" in stderr


def toyrand(shape, k, seed=0, scale=1.0):
    """``k`` random atoms (``scale`` times Gaussian noise), orthonormalized in the mass inner product."""
    a = shape.mass.diagonal()
    R = scale * np.random.default_rng(seed).standard_normal((shape.n, k))
    Q, _ = np.linalg.qr(np.sqrt(a)[:, None] * R)
    return Q / np.sqrt(a)[:, None]


TOYRAND = Basis(
    "toyrand",
    "ToyRand",
    "tab:green",
    toyrand,
    summary=("seed",),
    params=(Param("seed", 0, "random seed"), Param("scale", 1.0, "scale")),
)


def test_a_basis_registered_before_main_gets_its_options_from_the_registry(cli, capsys, pair, tmp_path):
    out = tmp_path / "toy.h5"
    with registry.registered(TOYRAND):
        code, stdout, stderr = cli(
            "basis", pair[0], "--basis", "toyrand", "--seed", "3", "--scale", "2", "--k", "12", "-o", out
        )
        assert code == 0, stderr
        assert "computing ToyRand basis" in stderr and "(seed=3, k=12)" in stderr
        assert "n=500, k=12" in stdout
        with h5py.File(out) as f:
            phi, mass = f["Phi"][()], f["mass"][()]
            params = json.loads(f.attrs["params"])
        assert params == {"basis": "toyrand", "k": 12, "seed": 3, "scale": 2.0, "largest_component": False}
        assert phi.shape == (500, 12) and np.abs(phi.T @ (mass[:, None] * phi) - np.eye(12)).max() <= 1e-10
        assert np.allclose(phi, toyrand(load_shape(pair[0]), 12, seed=3))  # the seed reached the basis

        with pytest.raises(SystemExit) as exc:
            main(["basis", "--help"])
        text = capsys.readouterr().out
        assert exc.value.code == 0
        assert "--seed SEED" in text and "ToyRand: random seed (default: 0)" in text
        assert "--scale SCALE" in text and "ToyRand: scale (default: 1.0)" in text
        assert "  toyrand    ToyRand: --seed, --scale" in text  # the list of bases

        copy = write_off(tmp_path / "copy.off", *torus())
        code, stdout, stderr = cli(
            "match",
            pair[0],
            copy,
            "--basis",
            "toyrand",
            "--method",
            "gt",
            "--k",
            "12",
            "--seed",
            "3",
            "--correspondence",
            "identity",
            "identity",
        )
        assert code == 0, stderr
        result = last_json(stdout)
        assert result["basis"] == "toyrand" and result["seed"] == 3 and "q" not in result
        assert result["age"] == pytest.approx(0.0, abs=1e-9)  # same mesh, same atoms: C = I, the identity map

    code, _, stderr = cli("basis", pair[0], "--basis", "toyrand", "--seed", "3", "-o", tmp_path / "gone.h5")
    assert code == 2 and "invalid choice: 'toyrand'" in stderr  # read from the registry when the parser is built


@pytest.mark.parametrize("command", [["basis", "a.off", "-o", "x.h5"], ["match", "a.off", "b.off", "--method", "gt"]])
def test_the_pcgau_options_parse_as_before(command):
    parse = pcgau_cli.build_parser().parse_args
    args = parse(command)
    assert args.k == 60 and values_of(registry.basis("pcgau"), args) == registry.basis("pcgau").defaults == {
        "q": 1000,
        "sigma": 0.03,
        "normalize": True,
        "geodesics": "auto",
        "sampling": "euclidean",
        "cloud_neighbours": 10,
    }
    assert values_of(registry.basis("lb"), args) == {}
    args = parse(
        [*command, "--q", "50", "--sigma", "0.04", "--no-normalize", "--sampling", "random", "--k", "20"]
        + ["--geodesics", "heat", "--cloud-neighbours", "6"]
    )
    assert args.k == 20 and values_of(registry.basis("pcgau"), args) == {
        "q": 50,
        "sigma": 0.04,
        "normalize": False,
        "geodesics": "heat",
        "sampling": "random",
        "cloud_neighbours": 6,
    }
    assert type(args.q) is int and type(args.sigma) is float
    with pytest.raises(pcgau_cli.UsageError, match="invalid choice: 'nearest'"):
        parse([*command, "--sampling", "nearest"])
    with pytest.raises(pcgau_cli.UsageError, match="invalid choice: 'fmm'"):
        parse([*command, "--geodesics", "fmm"])


def test_bases_that_share_a_parameter_get_one_option_and_their_own_defaults(capsys):
    other = Basis(
        "toyrand2",
        "ToyRand2",
        "tab:olive",
        toyrand,  # only parsed here, never computed
        params=(
            Param("seed", 5, "random seed"),
            Param("n_iter", 2, "iterations"),
            Param("center", False, "center the atoms"),
            Param("mode", "a", "mode", choices=("a", "b")),
        ),
    )
    with registry.registered(TOYRAND), registry.registered(other):
        parse = pcgau_cli.build_parser().parse_args
        args = parse(["basis", "a.off", "-o", "x.h5"])
        assert values_of(registry.basis("toyrand"), args) == {"seed": 0, "scale": 1.0}
        assert values_of(registry.basis("toyrand2"), args) == {"seed": 5, "n_iter": 2, "center": False, "mode": "a"}
        args = parse(["basis", "a.off", "-o", "x.h5", "--seed", "7", "--n-iter", "4", "--center", "--mode", "b"])
        assert values_of(registry.basis("toyrand"), args) == {"seed": 7, "scale": 1.0}
        assert values_of(registry.basis("toyrand2"), args) == {"seed": 7, "n_iter": 4, "center": True, "mode": "b"}
        with pytest.raises(SystemExit):
            main(["match", "--help"])
        text = " ".join(capsys.readouterr().out.split())  # argparse wraps the help
        assert "--seed SEED ToyRand, ToyRand2: random seed (default: ToyRand 0, ToyRand2 5)" in text
        assert "--n-iter N_ITER ToyRand2: iterations (default: 2)" in text
        assert "--center ToyRand2: center the atoms (default: center off)" in text
        assert "--mode {a,b} ToyRand2: mode (default: a)" in text
        assert "--no-normalize PC-GAU, PC-GAU multi, LB+PC-GAU, PC-GAU auto-σ: do not normalize the Gaussians" in text


def test_match_lb_upsampled_auto_takes_its_second_path_in_the_default_basis(cli, pair):
    assert pcgau_cli._alt_basis(pcgau_cli.LB) == pcgau_cli.DEFAULTS["basis"] == "pcgau"
    assert pcgau_cli._alt_basis(pcgau_cli.DEFAULTS["basis"]) is None  # its second path is LB's eigenvectors
    code, stdout, stderr = cli(
        "match",
        *pair,
        "--basis",
        "lb",
        "--method",
        "zoomout",
        "--upsample",
        "auto",
        "--k",
        "20",
        "--k0",
        "10",
        "--n-lb",
        "40",
        "--q",
        "50",
        "--correspondence",
        "identity",
        "identity",
        "--landmarks",
        "0,125,250,375",
    )
    assert code == 0, stderr
    assert stderr.count("computing LB basis") == 2 and stderr.count("computing PC-GAU basis") == 2
    assert "(q=50, sigma=0.03, k=20)" in stderr
    result = last_json(stdout)
    assert result["upsample"] == "auto" and np.isfinite(result["age"]) and result["age"] < 0.1
    code, _, stderr = cli(
        "match", *pair, "--basis", "lb", "--method", "zoomout", "--upsample", "auto", "--k", "20", "--q", "10"
    )  # the second path's parameters are checked up front
    assert code == 2 and "computing" not in stderr
    assert stderr.splitlines()[-1] == (
        "pcgau: error: k: k=20 exceeds q, the number of Gaussians (10) (--upsample auto and --start auto "
        "also build pcgau as the second path; give it parameters that fit, or --upsample own --start own)"
    )


def test_help_of_each_subcommand_explains_defaults_and_gives_an_example(capsys):
    for command, expected in (("basis", "(default: 1000)"), ("match", "(default: 20)"), ("inspect", "artifact")):
        with pytest.raises(SystemExit) as exc:
            main([command, "--help"])
        assert exc.value.code == 0
        text = capsys.readouterr().out
        assert f"usage: pcgau {command}" in text and "example:" in text and expected in text


def test_subprocess_runs_match_and_keeps_stdout_for_results(pair, tmp_path):
    proc = run_pcgau(
        "match",
        *pair,
        "--basis",
        "lb",
        "--method",
        "gt",
        "--k",
        "20",
        "--correspondence",
        "identity",
        "identity",
        "-o",
        tmp_path / "m.txt",
    )
    assert proc.returncode == 0, proc.stderr
    assert last_json(proc.stdout)["age"] < 0.01
    assert "loading" in proc.stderr and "loading" not in proc.stdout


@pytest.mark.slow
def test_faust_gt_pcgau_reaches_the_library_accuracy(data_dir, tmp_path):
    faust = data_dir / "faust"
    proc = run_pcgau(
        "match",
        faust / "tr_reg_000.off",
        faust / "tr_reg_007.off",
        "--method",
        "gt",
        "--basis",
        "pcgau",
        "--correspondence",
        "identity",
        "identity",
        "-o",
        tmp_path / "map.txt",
    )
    assert proc.returncode == 0, proc.stderr
    result = last_json(proc.stdout)
    assert (result["n_source"], result["n_target"], result["k"], result["q"]) == (6890, 6890, 60, 1000)
    assert 0 < result["age"] < 0.012
    assert len(np.loadtxt(tmp_path / "map.txt", dtype=np.int64)) == 6890


def test_match_several_bases_and_methods_in_one_call(cli, pair, tmp_path):
    """``--basis pcgau lb --method gt no17 zoomout``: one JSON line per map, in order, each map
    the one the single call gives (the bases, LB eigenpairs and descriptors are computed once:
    one progress line each), written where the ``{basis}``/``{method}`` pattern says."""
    fast = [*FAST_BASIS, "--k0", "10", "--n-lb", "40", "--icp", "1", "--upsample", "own"]
    lm = ["--correspondence", "identity", "identity", "--landmarks", "0,125,250,375"]
    pattern = tmp_path / "maps" / "m_{basis}_{method}.txt"
    code, stdout, stderr = cli(
        "match", *pair, "--basis", "pcgau", "lb", "--method", "gt", "no17", "zoomout", *fast, *lm, "-o", pattern
    )
    assert code == 0, stderr
    rows = [json.loads(line) for line in stdout.strip().splitlines()]
    assert [(r["basis"], r["method"]) for r in rows] == [
        (b, m) for b in ("pcgau", "lb") for m in ("gt", "no17", "zoomout")
    ]
    assert stderr.count("computing PC-GAU basis") == 2 and stderr.count("NO17: descriptors from 40") == 1
    for i, r in enumerate(rows):
        path = tmp_path / "maps" / f"m_{r['basis']}_{r['method']}.txt"
        assert r["map"] == str(path) and np.isfinite(r["age"])
        if i not in (2, 4):  # each method, each basis once: pcgau zoomout, lb no17
            continue
        one = tmp_path / "one.txt"
        code, single, _ = cli("match", *pair, "--basis", r["basis"], "--method", r["method"], *fast, *lm, "-o", one)
        assert code == 0 and last_json(single)["age"] == r["age"]
        assert np.array_equal(np.loadtxt(one, dtype=np.int64), np.loadtxt(path, dtype=np.int64)), r


def test_match_several_maps_need_a_pattern(cli, pair, tmp_path):
    """Several maps and a plain ``-o``: one line naming what the file name lacks, nothing computed."""
    lm = ["--correspondence", "identity", "identity"]
    code, stdout, stderr = cli(
        "match", *pair, "--basis", "pcgau", "lb", "--method", "gt", *FAST_BASIS, *lm, "-o", tmp_path / "map.txt"
    )
    assert code == 2 and stdout == "" and "computing" not in stderr
    assert stderr.strip().splitlines()[-1] == (
        "pcgau: error: --output: 2 maps need {basis} in the file name, e.g. -o map_{basis}_{method}.txt"
    )
    assert not (tmp_path / "map.txt").exists()
