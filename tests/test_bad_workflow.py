"""Bad meshes, correspondences and configs through Snakemake (issue 5, items 1 and 2).

Two user datasets: ``good`` (a closed torus, a torus with a hole and a torus with three
non-manifold edges, accepted with a warning; identity correspondence) and ``bad`` (one usable
torus, every bad mesh of ``meshes.BAD_MESHES`` and one with fewer vertices than q). Without
``--keep-going`` the run stops before any job with one line per bad mesh; with it, each bad
mesh's ``unusable_mesh`` job fails with that mesh's one-line message, the ``bad`` dataset (one
usable mesh left: nothing to match) is left out with a note, and the ``good`` dataset goes on
to the tables. Bad correspondences and configs stop every run, with ``--keep-going`` too,
before any job.

Every Snakemake run of this module is started at once by the ``runs`` fixture (the parses
overlap the one real run), in its own working directory under ``tmp_path``.
"""

import numpy as np
import pytest
import yaml
from harness import run_snakemake, stop, wait_for
from meshes import (
    BAD_MESHES,
    PROBLEMS,
    WARNINGS,
    torus,
    torus_with_hole,
    write_bad_mesh,
    write_ints,
    write_odd_mesh,
    write_off,
)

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
    ext = {"notamesh": "txt", "inf": "ply"}.get(case, "off")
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
    "vts indices must be 1-based vertex ids in 1..500 (found 1..501)",
    "map_length": "config datasets.corr.maps: {corr}/c0_c1.map: "
    "map has 499 entries but the target mesh has 500 vertices (source c0, target c1)",
    "map_range": "config datasets.corr.maps: {corr}/c1_c0.map: "
    "map indices must be 0-based source vertex ids in 0..499 (found 0..500) (source c1, target c0)",
    "landmarks": "config datasets.corr.landmarks: "
    "vts row 100 out of range: the .vts files have 100 rows (0-based rows 0..99)",
    "k_above_q": "config k: k=60 exceeds q=50: a PC-GAU basis has at most q atoms",
    "unknown_key": "config (top level): Additional properties are not allowed ('metric' was unexpected)",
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
    from pcgau import tables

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
    pairs = tables.read_csv(work / "results/tables/pairs.csv")
    assert {(r["dataset"], r["source"], r["target"]) for r in pairs} == {
        ("good", "ring0", "ring1"),
        ("good", "ring0", "fins"),
    }
    # PC-GAU and LB, on a mesh with a hole, with fins (the torus and its finned copy, the same vertices,
    # can be matched exactly: AGE 0)
    assert len(pairs) == 4 and all(0 <= r["age"] < 0.5 for r in pairs) and any(r["age"] > 0 for r in pairs)
    shapes = tables.read_csv(work / "results/tables/shapes.csv")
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
