"""The error up to symmetry (issue 25, item 4): a mirrored ground truth (the left/right mirror of
each corresponded point: FAUST_r's and TOSCA_r's ``.sym.vts``, or an identity dataset's mirror
file) gives ``age_sym`` (the AGE against it), ``age_up_to_sym`` = min(age, age_sym) and
``mirrored`` (age_sym < age), in the library (``pipeline.evaluate(..., sym=)``, the ``symmetry``
pair metric), the command line (``pcgau match --symmetry``) and the workflow (``symmetry:``,
pairs.csv and Table 2); a missing or bad file is one line.
"""

import json
import shutil

import numpy as np
import pytest

from harness import FAST_BASIS, check_ok, merged, run_pcgau, run_snakemake
from meshes import torus, write_ints, write_off
from pcgau import pipeline
from pcgau.errors import InputError
from pcgau.evaluation import pair_metrics, tables
from pcgau.geometry.correspondence import Correspondence, mirrored
from pcgau.geometry.shape import load_shape
from pcgau.io import tablefiles

NU, NV = 25, 20  # the torus of meshes.torus: vertex i * NV + j at the angles (u_i, w_j)


def torus_mirror():
    """The torus's mirror y -> -y (u -> -u), which the bent torus shares: vertex (i, j) to (-i, j)."""
    i, j = np.divmod(np.arange(NU * NV), NV)
    return (-i % NU) * NV + j


@pytest.fixture
def tori(tmp_path):
    """A torus and a bent copy (identity), with the mirror file of their template."""
    V, F = torus()
    src, tgt = write_off(tmp_path / "src.off", V, F), write_off(tmp_path / "tgt.off", torus(bend=0.15)[0], F)
    return src, tgt, write_ints(tmp_path / "mirror.txt", torus_mirror())


# ----- the library ---------------------------------------------------------------------------------


def test_the_exact_map_and_its_mirror_image(tori):
    src, tgt, mirror = tori
    M, N = load_shape(src), load_shape(tgt)
    corr, sym = Correspondence.identity(M.n, N.n), mirrored("identity", [mirror], M, N)
    assert np.array_equal(sym.corr_M, torus_mirror()) and np.array_equal(sym.corr_N, np.arange(M.n))
    _, age, up = pipeline.evaluate(M, np.arange(N.n), corr, sym=sym)  # the exact map
    assert age == 0 and up["age_sym"] > 0.1 and up["age_up_to_sym"] == 0 and up["mirrored"] is False
    _, age_m, up_m = pipeline.evaluate(M, torus_mirror(), corr, sym=sym)  # its mirror image
    assert age_m == pytest.approx(up["age_sym"], rel=1e-12) and up_m["age_sym"] == 0
    assert up_m["age_up_to_sym"] == 0 and up_m["mirrored"] is True
    assert len(pipeline.evaluate(M, np.arange(N.n), corr)) == 2  # without sym: (errors, age) as before


def test_the_symmetry_metric_reports_only_with_a_mirrored_ground_truth(tori):
    src, tgt, mirror = tori
    M, N = load_shape(src), load_shape(tgt)
    corr, sym = Correspondence.identity(M.n, N.n), mirrored("identity", [mirror], M, N)
    p2p = torus_mirror()
    p2p[:100] = np.arange(100)  # a fifth of the points right, the rest mirrored
    arrays, values = pair_metrics.compute_all(pair_metrics.PairContext(M, N, p2p, corr, sym=sym))
    _, age, up = pipeline.evaluate(M, p2p, corr, sym=sym)
    assert values["age"] == age and {k: values[k] for k in up} == up and 0 < up["age_up_to_sym"] == up["age_sym"] < age
    assert up["mirrored"] and np.count_nonzero(arrays["error_sym"]) <= 100 and np.count_nonzero(arrays["error"]) > 300
    arrays, values = pair_metrics.compute_all(pair_metrics.PairContext(M, N, p2p, corr))
    assert "age_sym" not in values and "error_sym" not in arrays and values["age"] == age
    assert tables.pair_columns(["lb"])[6:10] == ("age", "age_sym", "age_up_to_sym", "mirrored")


def test_a_mirror_file_of_the_wrong_length_or_kind_is_one_line(tori, tmp_path):
    src, tgt, _ = tori
    M, N = load_shape(src), load_shape(tgt)
    short = write_ints(tmp_path / "short.txt", torus_mirror()[:-1])
    with pytest.raises(InputError, match=f"^{short}: map has 499 entries but the target mesh has 500 vertices$"):
        mirrored("identity", [short], M, N)
    with pytest.raises(InputError, match="^symmetry: a mirrored ground truth goes with a vts .* not with map$"):
        mirrored("map", [short], M, N)
    assert mirrored("vts", [], M, N) is None


def test_table2_gets_the_up_to_symmetry_mean_and_mirrored_count_where_a_dataset_has_symmetry():
    def row(dataset, source, basis, age, sym=None):
        up = {} if sym is None else {"age_sym": sym, "age_up_to_sym": min(age, sym), "mirrored": sym < age}
        return dict(dataset=dataset, source=source, target="t", basis=basis, setting=basis, method="gt", k=20,
                    age=age, **up)  # fmt: skip

    rows = [row("sym", "a", "pcgau", 0.2, 0.05), row("sym", "b", "pcgau", 0.04, 0.3), row("sym", "a", "lb", 0.1, 0.4)]
    rows += [row("sym", "b", "lb", 0.06, 0.5), row("plain", "a", "pcgau", 0.1), row("plain", "a", "lb", 0.2)]
    t2 = {r["dataset"]: r for r in tables.table2(rows, ["pcgau", "lb"])}
    assert list(t2["sym"]) == list(tables.table2_columns(["pcgau", "lb"], symmetry=True))
    assert list(t2["sym"])[-4:] == ["age_up_to_sym_pcgau", "age_up_to_sym_lb", "mirrored_pcgau", "mirrored_lb"]
    assert t2["sym"]["age_pcgau"] == pytest.approx(0.12) and t2["sym"]["age_up_to_sym_pcgau"] == pytest.approx(0.045)
    assert t2["sym"]["age_up_to_sym_lb"] == pytest.approx(0.08) and (
        t2["sym"]["mirrored_pcgau"],
        t2["sym"]["mirrored_lb"],
    ) == (1, 0)
    assert t2["plain"]["age_up_to_sym_pcgau"] is None and t2["plain"]["mirrored_lb"] is None
    plain = tables.table2([r for r in rows if r["dataset"] == "plain"], ["pcgau", "lb"])
    assert list(plain[0]) == list(tables.table2_columns(["pcgau", "lb"]))  # no symmetry: the paper's columns only
    assert not tables.has_symmetry(rows[4:]) and tables.has_symmetry(rows)


# ----- the command line ----------------------------------------------------------------------------


def test_cli_prints_the_age_up_to_symmetry_beside_the_age(cli, tori):
    src, tgt, mirror = tori
    args = ["match", src, tgt, *FAST_BASIS, "--method", "gt", "--correspondence", "identity", "identity"]
    code, stdout, stderr = cli(*args, "--symmetry", mirror)
    assert code == 0, stderr
    result = json.loads(stdout.splitlines()[-1])
    assert list(result)[:4] == ["age", "age_sym", "age_up_to_sym", "mirrored"]
    M, N = load_shape(src), load_shape(tgt)
    PM, PN = pipeline.basis(M, "pcgau", 20, q=50), pipeline.basis(N, "pcgau", 20, q=50)
    _, p2p = pipeline.match(M, N, PM, PN, "gt", Correspondence.identity(M.n, N.n), k=20)
    _, age, up = pipeline.evaluate(M, p2p, Correspondence.identity(M.n, N.n), sym=mirrored("identity", [mirror], M, N))
    assert result["age"] == age and {k: result[k] for k in up} == up and result["mirrored"] is False
    code, stdout, _ = cli(*args)
    assert code == 0 and json.loads(stdout.splitlines()[-1])["age_up_to_sym"] is None
    code, _, stderr = cli("match", src, tgt, *FAST_BASIS, "--method", "no17", "--symmetry", mirror)
    assert code == 2 and stderr.splitlines()[-1] == (
        "pcgau: error: symmetry: --symmetry needs --correspondence SOURCE.vts TARGET.vts "
        "(or identity identity and a mirror file)"
    )
    assert "Traceback" not in stderr


# ----- the workflow's key symmetry: checked when the workflow starts --------------------------------


def plan_config(ds):
    base = {"bases": {"pcgau": {"q": 50}}, "k": 10, "methods": ["gt"]}
    return merged(dict(base, datasets={"synthetic": {"enabled": False}, "d": ds}))


def plan_error(ds):
    from pcgau import workflow as wfc

    with pytest.raises(wfc.ConfigError) as exc:
        wfc.make_plan(plan_config(ds))
    assert "\n" not in str(exc.value)
    return str(exc.value)


def test_a_bad_symmetry_key_stops_the_plan_in_one_line(tori, tmp_path):
    from pcgau import workflow as wfc

    src, tgt, mirror = tori
    for s in ("src", "tgt"):
        write_ints(tmp_path / f"{s}.vts", np.arange(1, 101) * 5)
    vts = {"meshes": str(tmp_path / "*.off"), "correspondence": "vts", "symmetry": "sym.vts", "pairs": [["src", "tgt"]]}
    assert plan_error(vts) == f"config datasets.d.symmetry: missing {tmp_path}/src.sym.vts beside {src}"
    write_ints(tmp_path / "src.sym.vts", np.arange(1, 100))  # the target is no source: its .sym.vts is not needed
    assert (
        plan_error(vts) == f"config datasets.d.symmetry: {tmp_path}/src.sym.vts has 99 rows but the .vts files have 100"
    )
    write_ints(tmp_path / "src.sym.vts", np.arange(1, 101) * 5)
    plan = wfc.make_plan(plan_config(vts))
    assert plan.datasets["d"].sym_files("src", "tgt") == [str(tmp_path / "src.sym.vts"), str(tmp_path / "tgt.vts")]
    identity = dict(vts, correspondence="identity", symmetry=str(tmp_path / "nowhere.txt"))
    assert plan_error(identity) == f"config datasets.d.symmetry: no mirror file {tmp_path}/nowhere.txt"
    write_ints(tmp_path / "bad.txt", np.r_[torus_mirror()[:-1], 500])
    assert plan_error(dict(identity, symmetry=str(tmp_path / "bad.txt"))) == (
        f"config datasets.d.symmetry: {tmp_path}/bad.txt: map indices must be 0-based source vertex ids in 0..499, "
        "or -1 for no counterpart (found 0..500)"
    )
    plan = wfc.make_plan(plan_config(dict(identity, symmetry=str(mirror))))
    assert plan.datasets["d"].sym_files("src", "tgt") == [str(mirror)]
    none = dict(vts, correspondence="none")
    assert plan_error(none).startswith("config datasets.d.symmetry: a mirrored ground truth is read for user meshes")


# ----- real meshes: FAUST_r, the library, the command line and the workflow -------------------------

SOURCE, TARGET = "tr_reg_080", "tr_reg_081"


@pytest.fixture(scope="module")
def faust_pair(data_dir, tmp_path_factory):
    """A FAUST_r pair with its .vts and .sym.vts in a folder of its own."""
    folder = tmp_path_factory.mktemp("faust_sym")
    for name in (SOURCE, TARGET):
        for ext in (".off", ".vts", ".sym.vts"):
            shutil.copy(data_dir / "faust_r" / f"{name}{ext}", folder / f"{name}{ext}")
    return folder


def faust_library(folder, q, k):
    """The GT map of PC-GAU (q, k) and its evaluation: (M, N, p2p, corr, sym, age, up)."""
    f = lambda name, ext: folder / f"{name}{ext}"  # noqa: E731
    M, N = load_shape(f(SOURCE, ".off"), warn=False), load_shape(f(TARGET, ".off"), warn=False)
    corr = Correspondence.from_vts(f(SOURCE, ".vts"), f(TARGET, ".vts"), M.n_file, N.n_file).on(M, N)
    sym = mirrored("vts", [f(SOURCE, ".sym.vts"), f(TARGET, ".vts")], M, N)
    _, p2p = pipeline.match(
        M, N, pipeline.basis(M, "pcgau", k, q=q), pipeline.basis(N, "pcgau", k, q=q), "gt", corr, k=k
    )
    _, age, up = pipeline.evaluate(M, p2p, corr, sym=sym)
    return M, N, p2p, corr, sym, age, up


def test_faust_r_age_sym_is_the_age_against_the_sym_vts_and_a_mirrored_map_is_flagged(faust_pair):
    folder = faust_pair
    M, N, p2p, corr, sym, age, up = faust_library(folder, 50, 20)
    direct = Correspondence.from_vts(folder / f"{SOURCE}.sym.vts", folder / f"{TARGET}.vts", M.n_file, N.n_file)
    assert up["age_sym"] == pipeline.evaluate(M, p2p, direct)[1] and up["age_sym"] > 5 * age
    assert up["age_up_to_sym"] == age and up["mirrored"] is False
    # the map composed with the source's symmetry (each vertex to the mirror of its nearest .vts point)
    from scipy.spatial import cKDTree

    vts, mirror = (np.loadtxt(folder / f"{SOURCE}{ext}", dtype=np.int64) - 1 for ext in (".vts", ".sym.vts"))
    flip = mirror[cKDTree(M.V[vts]).query(M.V)[1]]
    _, age_m, up_m = pipeline.evaluate(M, flip[p2p], corr, sym=sym)
    print(f"FAUST_r {SOURCE} -> {TARGET}, GT map: AGE {age:.5f}, against .sym.vts {up['age_sym']:.5f}; "
          f"mirrored map: AGE {age_m:.5f}, up to symmetry {up_m['age_up_to_sym']:.5f}")  # fmt: skip
    assert up_m["mirrored"] is True and up_m["age_up_to_sym"] == up_m["age_sym"] == pytest.approx(age, rel=0.1)
    assert age_m > 5 * age


def test_faust_r_cli_and_workflow_give_the_library_numbers(faust_pair, tmp_path):
    folder = faust_pair
    age, up = faust_library(folder, 50, 20)[-2:]
    f = lambda name, ext: folder / f"{name}{ext}"  # noqa: E731
    proc = run_pcgau("match", f(SOURCE, ".off"), f(TARGET, ".off"), *FAST_BASIS, "--method", "gt", "--correspondence",
                     f(SOURCE, ".vts"), f(TARGET, ".vts"), "--symmetry", f(SOURCE, ".sym.vts"))  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    result = json.loads(proc.stdout.splitlines()[-1])
    assert result["age"] == age and {k: result[k] for k in up} == up
    cfg = {
        "datasets": {
            "synthetic": {"enabled": False},
            "faust": {
                "meshes": str(folder / "*.off"),
                "correspondence": "vts",
                "symmetry": "sym.vts",
                "pairs": [[SOURCE, TARGET]],
            },
        },
        "bases": {"pcgau": {"q": 50}},
        "k": 20,
        "methods": ["gt"],
        "evaluation": {"full_geodesics_max_n": 1000},  # no n x n matrix: the distances searched, as the library's
    }
    check_ok(run_snakemake(tmp_path, cfg, "results/tables/table2.csv"))
    rows = {r["basis"]: r for r in tablefiles.read_csv(tmp_path / "results/tables/pairs.csv")}
    got = rows["pcgau"]
    print("workflow:", {k: got[k] for k in ("age", "age_sym", "age_up_to_sym", "mirrored")}, "library:", age, up)
    assert got["age"] == age and {k: got[k] for k in up} == up  # the same numbers, to the last bit
    t2 = tablefiles.read_csv(tmp_path / "results/tables/table2.csv")[0]
    assert t2["age_up_to_sym_pcgau"] == got["age_up_to_sym"] and t2["mirrored_pcgau"] == 0
    assert t2["age_up_to_sym_lb"] == rows["lb"]["age_up_to_sym"] <= rows["lb"]["age"]
