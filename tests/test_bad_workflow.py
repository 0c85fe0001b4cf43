"""Bad meshes, correspondences and configs in the workflow (issue 5, items 1 and 2): checked by
the plan (``pcgau.workflow.make_plan``) before any job, and through Snakemake.

Through Snakemake, two user datasets: ``good`` (a closed torus, a torus with a hole and a torus
with three non-manifold edges, accepted with a warning; identity correspondence) and ``bad`` (one
usable torus, every bad mesh of ``meshes.BAD_MESHES`` and one with fewer vertices than q).
Without ``--keep-going`` the run stops before any job with one line per bad mesh; with it, each
bad mesh's ``unusable_mesh`` job fails with that mesh's one-line message, the ``bad`` dataset (one
usable mesh left: nothing to match) is left out with a note, and the ``good`` dataset goes on to
the tables. Bad correspondences and configs stop every run, with ``--keep-going`` too, before any
job.

Every Snakemake run of this module is started at once by the ``runs`` fixture (the parses
overlap the one real run), in its own working directory under ``tmp_path``. The same bad files
through the library and the command line are in ``test_bad_library.py`` and ``test_bad_cli.py``.
"""

import numpy as np
import pytest
import yaml

from harness import REPO, run_snakemake, stop, wait_for
from meshes import (
    BAD_MESHES,
    N_VERTS,
    PROBLEMS,
    WARNINGS,
    torus,
    torus_with_hole,
    write_bad_mesh,
    write_ints,
    write_odd_mesh,
    write_off,
)
from pcgau.io import tablefiles

TINY = {"bases": {"pcgau": {"q": 50, "sigma": 0.05}}, "k": 10, "methods": ["gt"], "figures": {"atoms": [1, 2]}}
CASES = sorted(BAD_MESHES) + ["small"]  # "small": 30 vertices, fewer than q = 50
TWO_THREAD_RULES = ("geodesics", "evalgeo", "basis_pcgau")
TABLES = [
    "results/tables/pairs.csv",
    "results/tables/shapes.csv",
    "results/tables/table2.csv",
    "results/tables/notes.md",
]


def expected_line(bad, case):
    """The one-line message of a bad mesh (after ``pcgau error: `` or ``pcgau config error: ``)."""
    if case == "small":
        return f"config bases.pcgau.q: q=50 is not below the 30 vertices of {bad}/small.off (dataset bad)"
    ext = {"notamesh": "dat", "inf": "ply"}.get(case, "off")
    return f"{bad}/{case}.{ext}: {PROBLEMS[case]}"


def make_data(root):
    """The two datasets' folders, and the config of each run: name -> (config, extra args)."""
    good, bad, corr = root / "good", root / "bad", root / "corr"
    for folder in (good, bad, corr):
        folder.mkdir()
    write_off(good / "ring0.off", *torus())
    write_off(good / "ring1.off", *torus_with_hole(bend=0.15))
    write_odd_mesh(good, "fins")  # 3 non-manifold edges: accepted, with one warning
    write_off(bad / "okA.off", *torus(bend=0.1))
    for case in BAD_MESHES:
        write_bad_mesh(bad, case)
    write_off(bad / "small.off", *torus(6, 5))
    # a dataset with ground-truth files, to break one at a time
    for i, bend in enumerate((0.0, 0.1)):
        write_off(corr / f"c{i}.off", torus(bend=bend)[0], torus()[1])
        write_ints(corr / f"c{i}.vts", np.arange(1, 101) * 5)
    write_ints(corr / "c0_c1.map", np.arange(499))  # one entry short
    write_ints(corr / "c1_c0.map", np.r_[np.arange(499), 500])  # an index out of range
    write_ints(corr / "short.vts", np.arange(1, 100))
    write_ints(corr / "outside.vts", np.r_[np.arange(1, 100), 501])

    both = {
        "datasets": {
            "synthetic": {"enabled": False},
            "good": {
                "meshes": str(good / "*.off"),
                "correspondence": "identity",
                "pairs": [["ring0", "ring1"], ["ring0", "fins"]],
            },
            "bad": {"meshes": str(bad / "*"), "correspondence": "none"},
        },
        **TINY,
    }

    def corr_config(**entry):
        return {
            "datasets": {"synthetic": {"enabled": False}, "corr": {"meshes": str(corr / "c*.off"), **entry}},
            **TINY,
        }

    runs = {
        "stop": (both, []),
        "dry": (both, ["--keep-going", "--dry-run", "--quiet", "rules"]),
        # the tables (not the figures) and the failing jobs; one thread per job so that two run at once
        "keep_going": (
            both,
            [
                "--keep-going",
                *TABLES,
                *[f"results/bad/unusable/{c}.txt" for c in CASES],
                "--set-threads",
                *[f"{r}=1" for r in TWO_THREAD_RULES],
            ],
        ),
        "vts_length": (corr_config(correspondence="vts"), ["--keep-going"]),
        "vts_range": (corr_config(correspondence="vts"), ["--keep-going"]),
        "map_length": (
            corr_config(correspondence="map", maps=str(corr / "c0_c1.map"), pairs=[["c0", "c1"]]),
            ["--keep-going"],
        ),
        "map_range": (
            corr_config(correspondence="map", maps=str(corr / "c1_c0.map"), pairs=[["c1", "c0"]]),
            ["--keep-going"],
        ),
        "landmarks": (corr_config(correspondence="vts", landmarks=[3, 100]), ["--keep-going"]),
        "symmetry": (corr_config(correspondence="vts", symmetry="sym.vts"), ["--keep-going"]),  # no .sym.vts
        "k_above_q": (dict(corr_config(correspondence="vts"), k=60), ["--keep-going"]),
        "unknown_key": (dict(corr_config(correspondence="vts"), metric={"s": 80}), ["--keep-going"]),
    }
    return runs


def swap_vts(corr, run):
    """Give one run its own copy of the corr dataset with a broken .vts file."""
    import shutil

    target = corr.parent / f"corr_{run}"
    shutil.copytree(corr, target)
    shutil.copy(target / ("short.vts" if run == "vts_length" else "outside.vts"), target / "c1.vts")
    return target


CONFIG_ERRORS = {
    "vts_length": "config datasets.corr.correspondence: {corr}/c1.vts has 99 rows but {corr}/c0.vts has 100: "
    ".vts files must list the same template points",
    "vts_range": "config datasets.corr.correspondence: {corr}/c1.vts: "
    "vts indices must be 1-based vertex ids in 1..500, or 0 for a template point not on the shape (found 1..501)",
    "map_length": "config datasets.corr.maps: {corr}/c0_c1.map: "
    "map has 499 entries but the target mesh has 500 vertices (source c0, target c1)",
    "map_range": "config datasets.corr.maps: {corr}/c1_c0.map: "
    "map indices must be 0-based source vertex ids in 0..499, or -1 for no counterpart (found 0..500) "
    "(source c1, target c0)",
    "landmarks": "config datasets.corr.landmarks: "
    "vts row 100 out of range: the .vts files have 100 rows (0-based rows 0..99)",
    "symmetry": "config datasets.corr.symmetry: missing {corr}/c0.sym.vts beside {corr}/c0.off",
    "k_above_q": "config k: k=60 exceeds q=50: a PC-GAU basis has at most q atoms",
    "unknown_key": (
        "config (top level): Additional properties are not allowed ('metric' was unexpected); did you mean 'metrics'?"
    ),
}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Start every run at once; return name -> (CompletedProcess-like, workdir, data root)."""
    root = tmp_path_factory.mktemp("badwf")
    configs = make_data(root)
    procs = {}
    for name, (config, args) in configs.items():
        if name in ("vts_length", "vts_range"):
            copy = swap_vts(root / "corr", name)
            config = yaml.safe_load(yaml.safe_dump(config).replace(str(root / "corr"), str(copy)))
        work = root / f"work_{name}"
        work.mkdir()
        procs[name] = run_snakemake(work, config, *args, background=True)
    results = {}
    try:
        for name, proc in procs.items():
            results[name] = (wait_for(proc, timeout=900), proc.workdir, root)
    finally:
        for proc in procs.values():
            stop(proc)
    return results


def accepted_warnings(text, root):
    """The warning lines of the mesh accepted as is (good/fins.off); exactly one is expected."""
    assert "MeshWarning" not in text  # no Python warning from a job
    return [ln for ln in text.splitlines() if ln.startswith("pcgau warning: ") and "(left out" not in ln]


def fins_warning(root):
    return f"pcgau warning: {root / 'good' / 'fins.off'}: {WARNINGS['fins']}"


def test_without_keep_going_a_bad_mesh_stops_the_run_before_any_job(runs):
    proc, work, root = runs["stop"]
    assert proc.returncode == 1
    lines = [ln for ln in proc.stderr.splitlines() if ln.startswith("pcgau config error: ")]
    assert len(lines) == len(CASES), proc.stderr[-3000:]
    for case in CASES:
        line = f"pcgau config error: {expected_line(root / 'bad', case)}"
        assert any(ln.startswith(line) for ln in lines), (case, lines)
    assert lines[-1].endswith("(snakemake --keep-going runs the other meshes and leaves these out)")
    assert "Traceback" not in proc.stderr
    assert accepted_warnings(proc.stderr, root) == [fins_warning(root)]
    assert not (work / "results").exists()


def test_keep_going_plans_the_good_dataset_and_one_failing_job_per_bad_mesh(runs):
    proc, _, root = runs["dry"]
    assert proc.returncode == 0, proc.stderr[-3000:]
    text = proc.stdout + proc.stderr
    jobs = dict(line.split() for line in text.split("Job stats:", 1)[1].splitlines()[3:] if len(line.split()) == 2)
    assert jobs["unusable_mesh"] == str(len(CASES)) and jobs["shape"] == "3"  # the good dataset's three meshes
    assert jobs["tables"] == "1" and jobs["fig_dataset_good"] == "1"  # the bad dataset (one usable mesh) is left out
    left_out = [ln for ln in text.splitlines() if ln.startswith("pcgau warning: ") and "(left out" in ln]
    assert len(left_out) == len(CASES) and all(w.endswith("(left out of the tables: --keep-going)") for w in left_out)
    assert accepted_warnings(text, root) == [fins_warning(root)]


def test_keep_going_the_bad_meshes_fail_and_the_good_dataset_finishes(runs):

    proc, work, root = runs["keep_going"]
    assert proc.returncode == 1  # the run reports its failed jobs
    err = proc.stderr
    for case in CASES:
        line = f"pcgau error: {expected_line(root / 'bad', case)}"
        assert any(ln.startswith(line) for ln in err.splitlines()), (case, err[-3000:])
    assert err.count("Error in rule unusable_mesh") == len(CASES)
    assert "Error in rule " not in err.replace("Error in rule unusable_mesh", "")  # no other job failed
    assert "Traceback" not in err
    # the mesh with non-manifold edges: warned about once, when the workflow started (its jobs say nothing)
    assert accepted_warnings(err, root) == [fins_warning(root)]
    # nothing of the bad meshes was written; the good dataset's tables were
    assert not list((work / "results").glob("bad/**/*.*"))
    pairs = tablefiles.read_csv(work / "results/tables/pairs.csv")
    assert {(r["dataset"], r["source"], r["target"]) for r in pairs} == {
        ("good", "ring0", "ring1"),
        ("good", "ring0", "fins"),
    }
    # PC-GAU and LB, on a mesh with a hole, with fins (the torus and its finned copy, the same vertices,
    # can be matched exactly: AGE 0)
    assert len(pairs) == 4 and all(0 <= r["age"] < 0.5 for r in pairs) and any(r["age"] > 0 for r in pairs)
    shapes = tablefiles.read_csv(work / "results/tables/shapes.csv")
    assert {r["shape"] for r in shapes} == {"ring0", "ring1", "fins"} and all(
        r["orthonormality"] < 1e-8 for r in shapes
    )
    notes = (work / "results/tables/notes.md").read_text()
    assert f"bad: dataset left out: {len(CASES)} unusable mesh(es) leave 1 shape(s) and 0 pair(s) to match" in notes
    for case in CASES:
        assert f"bad: shape {case} left out (" in notes


@pytest.mark.parametrize("name", sorted(CONFIG_ERRORS))
def test_bad_correspondence_or_config_stops_before_any_job_even_with_keep_going(runs, name):
    proc, work, root = runs[name]
    corr = root / (f"corr_{name}" if name in ("vts_length", "vts_range") else "corr")
    expected = "pcgau config error: " + CONFIG_ERRORS[name].format(corr=corr, root=root)
    assert proc.returncode == 1
    lines = [ln for ln in proc.stderr.splitlines() if "pcgau config error" in ln]
    assert lines == [expected], proc.stderr[-3000:]
    assert "Traceback" not in proc.stderr
    assert not (work / "results").exists()


# --- the workflow's correspondences and config, checked by the plan before any job -------------

PLAN_BASE = {"bases": {"pcgau": {"q": 50, "sigma": 0.05}}, "k": 10, "methods": ["gt"]}


def plan_config(**datasets):
    return dict(PLAN_BASE, datasets={"synthetic": {"enabled": False}, **datasets})


@pytest.fixture
def user_meshes(tmp_path):
    """Three 500-vertex tori (same connectivity) with .vts files of 100 rows, and 0-based maps."""
    folder = tmp_path / "user"
    folder.mkdir()
    for i, bend in enumerate((0.0, 0.1, 0.2)):
        write_off(folder / f"s{i}.off", torus(bend=bend)[0], torus()[1])
        write_ints(folder / f"s{i}.vts", np.arange(1, 101) * 5)
    for a in range(3):
        for b in range(3):
            if a != b:
                write_ints(folder / f"s{a}_s{b}.map", np.arange(N_VERTS))
    return folder


def plan_error(config, **kwargs):
    from pcgau import workflow as wfc

    with pytest.raises(wfc.ConfigError) as exc:
        wfc.make_plan(config, **kwargs)
    assert "\n" not in str(exc.value)
    return str(exc.value)


def test_good_user_config_makes_a_plan(user_meshes):
    from pcgau import workflow as wfc

    for corr, extra in (
        ("vts", {"landmarks": [0, 99]}),
        ("identity", {"landmarks": [0, 499]}),
        ("map", {"maps": str(user_meshes / "{source}_{target}.map"), "landmarks": [0, 499]}),
    ):
        plan = wfc.make_plan(plan_config(mine={"meshes": str(user_meshes / "*.off"), "correspondence": corr, **extra}))
        assert plan.datasets["mine"].n == {"s0": 500, "s1": 500, "s2": 500} and not plan.bad_meshes


@pytest.mark.parametrize(
    "corr, edit, message",
    [
        (
            "vts",
            ("s1.vts", np.arange(1, 100)),
            "config datasets.mine.correspondence: {d}/s1.vts has 99 rows but {d}/s0.vts has 100: "
            ".vts files must list the same template points",
        ),
        (
            "vts",
            ("s2.vts", np.r_[np.arange(1, 100), 501]),
            "config datasets.mine.correspondence: {d}/s2.vts: vts indices must be "
            "1-based vertex ids in 1..500, or 0 for a template point not on the shape (found 1..501)",
        ),
        (
            "vts",
            ("s0.vts", np.r_[-1, np.arange(1, 100)]),  # 0: a template point not on the shape (partial)
            "{d}/s0.vts: vts indices must be 1-based vertex ids in 1..500, or 0 for a template point not on the "
            "shape (found -1..99)",
        ),
        (
            "map",
            ("s0_s2.map", np.arange(N_VERTS - 1)),
            "config datasets.mine.maps: {d}/s0_s2.map: map has 499 entries but the target "
            "mesh has 500 vertices (source s0, target s2)",
        ),
        (
            "map",
            ("s2_s1.map", np.r_[np.arange(N_VERTS - 1), N_VERTS]),
            "config datasets.mine.maps: {d}/s2_s1.map: map indices must be "
            "0-based source vertex ids in 0..499, or -1 for no counterpart (found 0..500)",
        ),
        (
            "map",
            ("s1_s0.map", np.r_[-2, np.arange(N_VERTS - 1)]),  # -1: no counterpart (partial)
            "{d}/s1_s0.map: map indices must be 0-based source vertex ids",
        ),
    ],
)
def test_bad_correspondence_files_stop_the_plan(user_meshes, corr, edit, message):
    write_ints(user_meshes / edit[0], edit[1])
    extra = {"maps": str(user_meshes / "{source}_{target}.map")} if corr == "map" else {}
    cfg = plan_config(mine={"meshes": str(user_meshes / "*.off"), "correspondence": corr, **extra})
    assert message.format(d=user_meshes) in plan_error(cfg)
    assert message.format(d=user_meshes) in plan_error(cfg, bad_meshes="collect")  # not a mesh problem: always stops


def test_bad_correspondence_text_stops_the_plan(user_meshes):
    (user_meshes / "s1.vts").write_text("1\n2\nthree\n")
    cfg = plan_config(mine={"meshes": str(user_meshes / "*.off"), "correspondence": "vts"})
    expected = f"config datasets.mine.correspondence: {user_meshes}/s1.vts: line 3: expected integers only"
    assert plan_error(cfg) == expected


@pytest.mark.parametrize(
    "corr, landmarks, message",
    [
        (
            "identity",
            [0, 500],
            "config datasets.mine.landmarks: vertex id 500 out of range for {d}/s0.off (500 vertices)",
        ),
        ("none", [3, 900], "config datasets.mine.landmarks: vertex id 900 out of range for {d}/s0.off (500 vertices)"),
        (
            "vts",
            [5, 100],
            "config datasets.mine.landmarks: vts row 100 out of range: "
            "the .vts files have 100 rows (0-based rows 0..99)",
        ),
        ("map", [0, 500], "config datasets.mine.landmarks: vertex id 500 out of range for {d}/s0.off (500 vertices)"),
        ("vts", {"fps": 101}, "config datasets.mine.landmarks: fps: 101 exceeds the 100 corresponded points"),
        ("identity", {"fps": 501}, "config datasets.mine.landmarks: fps: 501 exceeds the 500 corresponded points"),
    ],
)
def test_landmarks_out_of_range_stop_the_plan(user_meshes, corr, landmarks, message):
    extra = {"maps": str(user_meshes / "{source}_{target}.map")} if corr == "map" else {}
    cfg = plan_config(
        mine={"meshes": str(user_meshes / "*.off"), "correspondence": corr, "landmarks": landmarks, **extra}
    )
    assert plan_error(cfg) == message.format(d=user_meshes)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"bases": {"pcgau": {"q": 50, "sigma": 0}}}, "config bases.pcgau.sigma: must be > 0 and finite, got 0.0"),
        (
            {"bases": {"pcgau": {"q": 50, "sigma": -0.05}}},
            "config bases.pcgau.sigma: must be > 0 and finite, got -0.05",
        ),
        (
            {"bases": {"pcgau": {"q": 50, "sigma": float("inf")}}},
            "config bases.pcgau.sigma: must be > 0 and finite, got inf",
        ),
        ({"k": 60}, "config k: k=60 exceeds q=50: a PC-GAU basis has at most q atoms"),
        (
            {
                "datasets": {
                    "synthetic": {"enabled": False},
                    "mine": {"meshes": "nowhere/*.off", "correspondence": "none"},
                }
            },
            "config datasets.mine.meshes: glob 'nowhere/*.off' matches no file",
        ),
    ],
)
def test_bad_parameters_stop_the_plan(user_meshes, change, message):
    cfg = dict(plan_config(mine={"meshes": str(user_meshes / "*.off"), "correspondence": "none"}), **change)
    assert plan_error(cfg) == message
    assert plan_error(cfg, bad_meshes="collect") == message


@pytest.mark.parametrize(
    "change, message",
    [
        (
            {"sigmaa": 0.05},
            "config (top level): Additional properties are not allowed ('sigmaa' was unexpected); "
            "did you mean bases.pcgau.sigma?",
        ),
        (
            {"bases": {"pcgau": {"sgima": 0.05}}},
            "config bases.pcgau: Additional properties are not allowed ('sgima' was unexpected); did you mean 'sigma'?",
        ),
        (
            {"datasets": {"mine": {"meshes": "x/*.off", "correspondance": "vts"}}},
            "config datasets.mine: Additional properties are not allowed ('correspondance' was unexpected); "
            "did you mean 'correspondence'?",
        ),
        (
            {"zoomout": {"k00": 10}},  # a method's block, generated from its registry entry
            "config zoomout: Additional properties are not allowed ('k00' was unexpected); did you mean 'k0'?",
        ),
        (
            {"bases": {"pcgau": {"sigma": 0.05}}, "colour": 1},  # nothing near: the keys allowed there
            "config (top level): Additional properties are not allowed ('colour' was unexpected); the keys here are "
            "datasets, bases, reference, run, k, methods, evaluation, figures, no17, zoomout, partial, metrics",
        ),
        ({"no17": {"icp": "five"}}, "config no17.icp: 'five' is not of type 'integer'"),
        ({"zoomout": {"upsample": "pcgau"}}, "config zoomout.upsample: 'pcgau' is not one of ['own', 'lb', 'auto']"),
        (
            {"zoomout": {"polish": "kk"}},
            "config zoomout.polish: 'kk' is not valid under any of the given schemas; use an integer >= 0, or k "
            "(as many LB eigenfunctions as the basis has atoms)",
        ),
        ({"metrics": {"t": 2.5}}, "config metrics.t: 2.5 is not of type 'integer'"),
    ],
)
def test_unknown_keys_and_bad_values_fail_the_schema(change, message, tmp_path):
    """The Snakefile validates the config against config/schema.yaml, completed from the registry
    (pcgau.workflow.schema), first; this is the line it prints. (Values of the right type that a
    parameter's own check refuses, such as sigma 0, are the plan's: test_bad_parameters_stop_the_plan.)"""
    from snakemake.exceptions import WorkflowError
    from snakemake.utils import validate

    from pcgau import workflow as wfc
    from pcgau.workflow.schema import write_schema

    schema = write_schema(REPO / "config" / "schema.yaml", tmp_path / "schema.json")
    with pytest.raises(WorkflowError) as exc:
        validate(change, schema)
    assert wfc.schema_error_line(str(exc.value), schema) == message


# --- bad meshes in the plan: stop (default) or leave out (bad_meshes="collect") ----------------


def test_plan_leaves_bad_meshes_out_when_collecting(user_meshes, tmp_path):
    from pcgau import InputError
    from pcgau import workflow as wfc

    for case in ("empty", "seam"):
        write_bad_mesh(user_meshes, case)
    write_off(user_meshes / "small.off", *torus(6, 5))
    broken = tmp_path / "broken"
    broken.mkdir()
    write_off(broken / "only.off", *torus())
    write_bad_mesh(broken, "nan")
    cfg = plan_config(
        mine={"meshes": str(user_meshes / "*.off"), "correspondence": "none", "pairs": [["s0", "s1"], ["s1", "empty"]]},
        broken={"meshes": str(broken / "*.off"), "correspondence": "none"},
    )
    with pytest.raises(InputError, match="empty.off: empty file"):  # the first, by name
        wfc.make_plan(cfg)

    cache = tmp_path / "meshes.json"
    plan = wfc.make_plan(cfg, cache_file=cache, bad_meshes="collect")
    assert set(plan.bad_meshes) == {("mine", "empty"), ("mine", "seam"), ("mine", "small"), ("broken", "nan")}
    assert plan.bad_meshes[("mine", "empty")] == (
        str(user_meshes / "empty.off"),
        f"{user_meshes}/empty.off: {PROBLEMS['empty']}",
    )
    assert (
        plan.bad_meshes[("mine", "small")][1]
        == f"config bases.pcgau.q: q=50 is not below the 30 vertices of {user_meshes}/small.off (dataset mine)"
    )
    ds = plan.datasets["mine"]
    assert ds.shapes == ["s0", "s1", "s2"] and ds.pairs == [("s0", "s1")]  # the pair with a bad mesh is gone
    assert "broken" not in plan.datasets  # one usable mesh left: nothing to match
    assert plan.mesh_file("broken", "nan") == str(broken / "nan.off")
    assert sorted(plan.unusable_files()) == sorted(f"results/{d}/unusable/{s}.txt" for d, s in plan.bad_meshes)
    assert plan.unusable_message("mine", "empty") == f"{user_meshes}/empty.off: empty file"
    notes = plan.notes()
    assert any(n.startswith("mine: shape seam left out (") for n in notes)
    assert any(n.startswith("broken: dataset left out: 1 unusable mesh(es) leave 1 shape(s)") for n in notes)
    assert not any("/empty.off" in f or "/nan.off" in f for f in plan.targets() if "unusable" not in f)
    constraints = plan.wildcard_constraints()
    assert "broken" in constraints["dataset"] and "nan" in constraints["shape"]

    stop, lines = plan.unusable_mesh_report(keep_going=False)
    assert stop and len(lines) == 4 and all(ln.startswith("pcgau config error: ") for ln in lines)
    assert lines[-1].endswith("(snakemake --keep-going runs the other meshes and leaves these out)")
    stop, lines = plan.unusable_mesh_report(keep_going=True)
    assert not stop and len(lines) == 4 and all(ln.startswith("pcgau warning: ") for ln in lines)

    # the verdicts are cached with the file's size and time: a second plan reads no mesh
    import pcgau.geometry.load

    def no_load(*args, **kwargs):
        raise AssertionError("mesh loaded again")

    original = pcgau.geometry.load.load_mesh
    pcgau.geometry.load.load_mesh = no_load
    try:
        again = wfc.make_plan(cfg, cache_file=cache, bad_meshes="collect")
    finally:
        pcgau.geometry.load.load_mesh = original
    assert again.bad_meshes == plan.bad_meshes


def test_plan_with_no_usable_dataset_stops_even_with_keep_going(tmp_path):
    from pcgau import workflow as wfc

    write_off(tmp_path / "a.off", *torus())
    write_bad_mesh(tmp_path, "garbage")
    plan = wfc.make_plan(
        plan_config(mine={"meshes": str(tmp_path / "*.off"), "correspondence": "none"}), bad_meshes="collect"
    )
    assert not plan.datasets
    stop, lines = plan.unusable_mesh_report(keep_going=True)
    assert stop and lines == [
        f"pcgau config error: {tmp_path}/garbage.off: {PROBLEMS['garbage']} (Invalid file) "
        "(no dataset has two usable meshes left)"
    ]


def test_plan_prints_each_mesh_warning_once_also_from_the_cache(user_meshes, tmp_path, capsys):
    """The plan loads every mesh once when the workflow starts and prints one line per mesh
    accepted with a warning; the verdict cached in meshes.json prints it again (next run)
    without loading the mesh, and a mesh in two datasets is named once."""
    import pcgau.geometry.load
    from pcgau import workflow as wfc

    fins, contact = write_odd_mesh(user_meshes, "fins"), write_odd_mesh(user_meshes, "selfcontact")
    cfg = plan_config(
        mine={"meshes": str(user_meshes / "*.off"), "correspondence": "identity"},
        again={"meshes": str(user_meshes / "*.off"), "correspondence": "identity"},
    )
    expected = [f"{fins}: {WARNINGS['fins']}", f"{contact}: {WARNINGS['selfcontact']}"]
    cache = tmp_path / "meshes.json"
    plan = wfc.make_plan(cfg, cache_file=cache, bad_meshes="collect")
    assert plan.mesh_warnings == expected and not plan.bad_meshes
    assert sorted(plan.datasets["mine"].shapes) == ["fins", "s0", "s1", "s2", "selfcontact"]
    assert capsys.readouterr().err.splitlines() == [f"pcgau warning: {line}" for line in expected]

    original = pcgau.geometry.load.load_mesh
    pcgau.geometry.load.load_mesh = lambda *args, **kwargs: pytest.fail("mesh loaded again")
    try:
        again = wfc.make_plan(cfg, cache_file=cache, bad_meshes="collect")
    finally:
        pcgau.geometry.load.load_mesh = original
    assert again.mesh_warnings == expected
    assert capsys.readouterr().err.splitlines() == [f"pcgau warning: {line}" for line in expected]
    wfc.make_plan(cfg, cache_file=cache, warn=False)
    assert capsys.readouterr().err == ""


def test_a_benchmark_pair_list_and_seeded_landmarks_make_a_plan(user_meshes):
    """``pairs: {file: ...}`` reads a release's pair list (tabs, comments); ``{fps: N, seed: S}``
    starts the farthest point sampling from the row that seed draws, the same landmarks as the
    library's ``landmark_pairs``, and other seeds give other landmarks."""
    from pcgau import workflow as wfc
    from pcgau.geometry.correspondence import Correspondence, landmark_pairs
    from pcgau.geometry.shape import load_shape

    (user_meshes / "pairs.txt").write_text("# source target\ns0\ts2\n\ns2 s1\n")
    spec = {
        "meshes": str(user_meshes / "*.off"),
        "correspondence": "vts",
        "pairs": {"file": str(user_meshes / "pairs.txt")},
    }
    plan = wfc.make_plan(plan_config(mine=dict(spec, landmarks={"fps": 4, "seed": 3})))
    ds = plan.datasets["mine"]
    assert ds.pairs == [("s0", "s2"), ("s2", "s1")]
    assert ds.landmark_spec("s0", "s2") == {"fps": 4, "seed": 3}
    M = load_shape(user_meshes / "s0.off")
    corr = Correspondence.from_vts(user_meshes / "s0.vts", user_meshes / "s2.vts", 500, 500)
    lm = [landmark_pairs({"fps": 4, "seed": s}, corr, M)[0] for s in (0, 3, 4)]
    assert lm[0][0] == corr.corr_M[0] and lm[1][0] != lm[0][0] and not np.array_equal(lm[1], lm[2])
    (user_meshes / "bad.txt").write_text("s0 s1 s2\n")
    assert plan_error(plan_config(mine=dict(spec, pairs={"file": str(user_meshes / "bad.txt")}))) == (
        f"config datasets.mine.pairs: {user_meshes}/bad.txt: each line is 'source target', got 's0 s1 s2'"
    )
    assert plan_error(plan_config(mine=dict(spec, pairs={"file": str(user_meshes / "none.txt")}))).startswith(
        f"config datasets.mine.pairs: cannot read the pair list {user_meshes}/none.txt"
    )
    assert plan_error(plan_config(mine=dict(spec, landmarks={"fps": 4, "seed": -1}))) == (
        "config datasets.mine.landmarks: a farthest-point selection is {fps: N} or {fps: N, seed: S} "
        "with N >= 1, S >= 0"
    )
