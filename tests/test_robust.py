"""Robustness of the workflow: a run killed with SIGKILL and resumed gives the clean run's
tables; two clean runs give the same bits; every artifact carries its provenance; a corrupted
cached artifact stops the job that reads it with one line naming it and how to rebuild it.

Three runs of one small config that still runs every stage (a synthetic pose and a remeshed
pose, one pair, both bases, the three methods, the metrics, the tables and the figures):
``clean`` and ``clean_again`` from scratch, and ``resumed``, killed in the middle and rerun
with the README's command. ``clean`` is shared by every test of the module.

Determinism, as tested: every HDF5 dataset (dtype, shape and bytes) and attribute, every table
(CSV, Markdown, HTML) and every generated mesh is bitwise identical between two clean runs; the
resumed run matches the clean one on those and on every figure too (PNG and PDF). The exceptions
are ``results/figures/times.png`` and ``.pdf`` and ``results/tables/benchmarks.*`` (they hold
the measured wall-clock time of each job) and the benchmark files under ``results/benchmarks/``
(the measured times themselves). Artifacts record
no time or host, so no attribute needs to be left out. This holds for runs with the same
``--cores``: a job's BLAS threads are its rule's ``threads`` capped by ``--cores`` (Snakemake
sets ``OMP_NUM_THREADS``/``OPENBLAS_NUM_THREADS``), and OpenBLAS splits a matrix product
differently for another thread count, which changes the last bits of PC-GAU's Gram matrix and
of everything computed from it.
"""

import json
import os
import shutil
import signal
import time
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml

import pcgau
from harness import TABLES, check_ok, run_snakemake
from pcgau.io.store import file_digest, read_artifact

# The smallest config that runs every stage: 2 shapes (one with its own connectivity), 1 pair.
SMALL = {
    "datasets": {
        "synthetic": {
            "generate": {"seed": 0, "n_poses": 1, "n_remeshed": 1, "resolution": 1000},
            "landmarks": {"fps": 6},
            "pairs": [["pose0", "remesh0"]],
        }
    },
    "bases": {"pcgau": {"q": 100, "sigma": 0.05, "normalize": True}},
    "k": 20,
    "no17": {"n_lb": 30, "icp": 2},
    "zoomout": {"k0": 10},
    "figures": {"atoms": [1, 2]},
}
# shapes, fps, geodesics (no evaluation geodesics along the edges); bases; maps; pair and shape metrics
N_ARTIFACTS = 2 * 3 + 2 * 2 + 6 + 6 + 2 * 2
# wall-clock times drawn or listed: differ between any two runs
VARYING = {
    "results/figures/times.png",
    "results/figures/times.pdf",
    "results/tables/benchmarks.csv",
    "results/tables/benchmarks.md",
    "results/tables/benchmarks.html",
}


def run(workdir, *args, timeout=900, background=False):
    """The workflow in ``workdir`` with the SMALL config (:func:`harness.run_snakemake`)."""
    return run_snakemake(workdir, SMALL, *args, timeout=timeout, background=background)


def result_files(workdir):
    """Relative paths of every file under results/ except the benchmark timings."""
    root = Path(workdir)
    return sorted(
        str(p.relative_to(root))
        for p in (root / "results").rglob("*")
        if p.is_file() and "benchmarks" not in p.relative_to(root).parts
    )


def temporary_files(workdir):
    """Files or folders being written (or left by a killed writer): ``.<stem>.tmp-*``."""
    return [str(p) for p in (Path(workdir) / "results").rglob(".*.tmp-*")]


def artifacts(workdir):
    """The HDF5 artifacts under their final names."""
    return sorted(p for p in (Path(workdir) / "results").rglob("*.h5") if not p.name.startswith("."))


def finished_jobs(stderr):
    return stderr.count("Finished jobid")


def h5_contents(path):
    """{dataset name: (dtype, shape, bytes)} and {attribute: value} of an HDF5 file."""
    datasets, attrs = {}, {}
    with h5py.File(path, "r") as f:

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                a = np.asarray(obj[()])
                datasets[name] = (a.dtype.str, a.shape, a.tobytes())

        f.visititems(visit)
        for key, val in f.attrs.items():
            attrs[key] = val.item() if isinstance(val, np.generic) else val
    return datasets, attrs


def assert_same_results(a, b, skip=VARYING, subset=False):
    """Every result file of run ``b`` equals ``a``'s (and they have the same files, unless
    ``subset``): HDF5 by datasets (bitwise) and attributes, every other file byte for byte.
    Returns the files compared."""
    files_a, files_b = result_files(a), result_files(b)
    if subset:
        assert set(files_b) <= set(files_a), sorted(set(files_b) - set(files_a))
    else:
        assert files_a == files_b
    for rel in files_b:
        if rel in skip:
            continue
        if rel.endswith(".h5"):
            (da, aa), (db, ab) = h5_contents(Path(a) / rel), h5_contents(Path(b) / rel)
            assert sorted(da) == sorted(db), rel
            for name in da:
                assert da[name] == db[name], f"{rel}: dataset {name} differs"
            assert aa == ab, f"{rel}: attributes differ"
        else:
            assert (Path(a) / rel).read_bytes() == (Path(b) / rel).read_bytes(), f"{rel} differs"
    return files_b


@pytest.fixture(scope="module")
def clean(tmp_path_factory):
    """The SMALL config run once from scratch, to the end."""
    work = tmp_path_factory.mktemp("clean")
    proc = check_ok(run(work))
    (work / "jobs.txt").write_text(str(finished_jobs(proc.stderr)))
    return work


# ----- kill -9 in the middle, then the README's rerun command -------------------------------------


def kill_in_the_middle(work):
    """Start the workflow, SIGKILL its whole process group once some but not all artifacts
    exist (preferably while one is being written), and return what existed then."""
    proc = run(work, background=True)  # in a session of its own: its process group is the run and its jobs
    try:
        deadline, ready_at = time.monotonic() + 600, None
        while time.monotonic() < deadline and proc.poll() is None:
            n = len(artifacts(work)) if (work / "results").exists() else 0
            if n >= N_ARTIFACTS // 3 and ready_at is None:
                ready_at = time.monotonic()
            # once a third of the artifacts exist, kill at the first sight of a file being
            # written, or after 3 s at the latest
            if ready_at is not None and (
                temporary_files(work) or time.monotonic() - ready_at > 3 or n >= N_ARTIFACTS - 4
            ):
                break
            time.sleep(0.02)
        assert proc.poll() is None, "the run ended before it could be killed"
        mid_write = temporary_files(work)
        os.killpg(proc.pid, signal.SIGKILL)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    for _ in range(100):  # the killed jobs (same process group) are gone too
        if not alive_in_group(proc.pid):
            break
        time.sleep(0.05)
    else:
        pytest.fail(f"processes of the killed run are still alive: {alive_in_group(proc.pid)}")
    return artifacts(work), mid_write


def alive_in_group(pgid):
    """Pids of the live (not zombie) processes of a process group (Linux; [] elsewhere)."""
    pids = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except (OSError, IndexError):
            continue
        if fields[0] != "Z" and int(fields[2]) == pgid:
            pids.append(int(stat.parent.name))
    return pids


@pytest.fixture(scope="module")
def resumed(tmp_path_factory):
    work = tmp_path_factory.mktemp("killed")
    written, mid_write = kill_in_the_middle(work)
    print(f"killed with {len(written)} of {N_ARTIFACTS} artifacts written; being written: {mid_write}")
    tables_then = (work / "results" / "tables" / "pairs.csv").exists()
    broken = []  # artifacts under their final names that do not read back whole, right after the kill
    for path in written:
        try:
            read_artifact(path)
        except pcgau.InputError as exc:
            broken.append(str(exc))
    # the README's command after an interrupted run
    check_ok(run(work, "--unlock"))
    rerun = check_ok(run(work, "--rerun-incomplete"))
    return {"work": work, "artifacts": written, "broken": broken, "tables_then": tables_then, "rerun": rerun}


def test_killed_run_left_only_complete_artifacts(resumed):
    assert 0 < len(resumed["artifacts"]) < N_ARTIFACTS and not resumed["tables_then"]
    assert resumed["broken"] == []


def test_rerun_after_kill_gives_the_clean_tables(resumed, clean):
    work = resumed["work"]
    tables = sorted(p.name for p in (clean / "results" / "tables").glob("*.csv"))
    assert tables == [
        "benchmarks.csv",
        "failed.csv",
        "pairs.csv",
        "per_pair.csv",
        "shapes.csv",
        "table1.csv",
        "table2.csv",
    ]
    for name in tables[1:]:  # benchmarks.csv: the jobs' measured times (VARYING)
        assert (work / "results" / "tables" / name).read_bytes() == (
            clean / "results" / "tables" / name
        ).read_bytes(), name
    # and everything else too, datasets bit for bit
    assert_same_results(clean, work)
    assert temporary_files(work) == []  # what the killed writers left was removed by the rerun
    # the rerun ran only what was missing: every artifact present at the kill was kept,
    # except those of the (at most 2) jobs killed between writing and being marked done
    total = int((clean / "jobs.txt").read_text())
    assert finished_jobs(resumed["rerun"].stderr) <= total - len(resumed["artifacts"]) + 2


# ----- determinism ------------------------------------------------------------------------------


def test_no_artifact_records_a_time_a_date_or_a_host(clean):
    """Two runs give bit-identical artifacts: test_rerun_after_kill_gives_the_clean_tables
    compares every artifact of a second, independent run (the killed one and its rerun) with the
    clean run's, datasets bit for bit and attributes equal. Nothing has to be left out of that
    comparison: no attribute holds a time, a date, a host or a user."""
    assert len(artifacts(clean)) == N_ARTIFACTS
    for path in artifacts(clean):
        with h5py.File(path) as f:
            assert not [k for k in f.attrs if any(w in k.lower() for w in ("time", "date", "host", "user"))], path


# ----- provenance ---------------------------------------------------------------------------------


def test_every_artifact_records_its_parameters_version_and_input_digests(clean):
    artifacts = sorted((clean / "results").rglob("*.h5"))
    assert len(artifacts) == N_ARTIFACTS
    for path in artifacts:
        rel = path.relative_to(clean)
        with h5py.File(path, "r") as f:
            attrs = dict(f.attrs)
            names = [n for n in f if isinstance(f[n], h5py.Dataset)]
        params, inputs = json.loads(attrs["params"]), json.loads(attrs["inputs"])
        assert params.get("stage") and params.get("dataset") == "synthetic", rel
        assert attrs["pcgau_version"] == pcgau.__version__
        assert json.loads(attrs["environment"])["numpy"] == np.__version__
        assert sorted(json.loads(attrs["datasets_sha256"])) == sorted(names), rel
        # the digests are those of the input files as they are now, named relative to the run
        assert inputs, rel
        for name, digest in inputs.items():
            assert not os.path.isabs(name) and file_digest(clean / name) == digest, (rel, name)
    # the parameters each stage depends on, as its path encodes them
    r = clean / "results/synthetic"
    p = read_artifact(r / "bases/pose0/pcgau_q100_s0.05_n1_k20.h5")[1]
    assert (p["q"], p["sigma"], p["normalize"], p["kmax"], p["basis"]) == (100, 0.05, True, 20, "pcgau")
    p = read_artifact(r / "maps/pose0__remesh0/pcgau_q100_s0.05_n1_zoomout_k20.h5")[1]
    assert (p["method"], p["k"], p["k0"], p["icp"], p["sigma"], p["source"], p["target"]) == (
        "zoomout",
        20,
        10,
        2,
        0.05,
        "pose0",
        "remesh0",
    )
    with h5py.File(r / "bases/pose0/lb_k30.h5") as f:
        assert sorted(json.loads(f.attrs["inputs"])) == ["results/synthetic/shapes/pose0.h5"]
    with h5py.File(r / "shapes/pose0.h5") as f:
        assert sorted(json.loads(f.attrs["inputs"])) == ["results/synthetic/meshes/pose0.off"]


def test_inspect_prints_the_provenance(clean, monkeypatch, capsys):
    from pcgau.cli import main

    path = "results/synthetic/maps/pose0__remesh0/lb_no17_k20.h5"
    monkeypatch.chdir(clean)
    assert main(["inspect", path]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == path and "  C  (20, 20)  float64" in lines
    attrs = {ln.split(" = ", 1)[0].strip(): ln.split(" = ", 1)[1] for ln in lines if " = " in ln}
    assert attrs["pcgau_version"] == pcgau.__version__
    assert json.loads(attrs["params"])["method"] == "no17" and attrs["param.k"] == "20"
    inputs = json.loads(attrs["inputs"])  # the LB eigenpairs behind NO17's descriptors among them
    lb = "results/synthetic/bases/pose0/lb_k30.h5"
    assert inputs[lb] == file_digest(clean / lb)
    assert "numpy" in json.loads(attrs["environment"]) and "C" in json.loads(attrs["datasets_sha256"])
    assert lines[-1] == "integrity: every dataset matches its stored SHA-256"


# ----- a corrupted cached artifact, read by a workflow job -----------------------------------------


def test_corrupted_cached_artifacts_stop_the_jobs_that_read_them(clean, tmp_path):
    work = tmp_path / "work"
    shutil.copytree(clean, work, symlinks=True)
    (work / "cfg.yaml").write_text(yaml.safe_dump(SMALL))
    r = "results/synthetic"
    # read by the tables job (which reads the pair metrics before the shape metrics) and figures
    truncated = f"{r}/metrics/pairs/pose0__remesh0/lb_gt_k20.h5"
    # read by Figure 4 (its only artifact of that kind), and by tables and other figures
    flipped = f"{r}/metrics/shapes/pose0/lb_k20_s80_t10.h5"
    stat = {f: (work / f).stat() for f in (truncated, flipped)}
    data = (work / truncated).read_bytes()
    (work / truncated).write_bytes(data[: len(data) // 2])
    with h5py.File(work / flipped, "r") as f:
        offset = f["dirichlet"].id.get_offset()  # the data of a dataset, not the file's structure
    raw = bytearray((work / flipped).read_bytes())
    raw[offset + 8 * 3] ^= 0x10
    (work / flipped).write_bytes(bytes(raw))
    for f, st in stat.items():  # as silent corruption on disk: the same times, nothing outdated
        os.utime(work / f, ns=(st.st_atime_ns, st.st_mtime_ns))
    dry = check_ok(run(work, "--dry-run"))
    assert "Nothing to be done" in dry.stdout + dry.stderr

    readers = ["results/tables/pairs.csv", "results/figures/synthetic/fig4_dirichlet.png"]
    proc = run(work, *readers, "--keep-going", "--forcerun", *readers)
    assert proc.returncode != 0
    err = proc.stderr
    assert "Traceback" not in err
    for path, rule, problem in (
        (truncated, "tables", "unreadable or corrupted HDF5 artifact (cannot open as HDF5: truncated file"),
        (
            flipped,
            "fig_dataset (fig4_dirichlet)",
            "corrupted artifact: data of dataset(s) dirichlet differ from the digests",
        ),
    ):
        lines = [ln for ln in err.splitlines() if ln.startswith(f"pcgau {rule}: ")]
        assert len(lines) == 1, err[-3000:]
        assert lines[0].startswith(f"pcgau {rule}: {path}: {problem}"), lines[0]
        assert lines[0].endswith(f"; delete it or rerun snakemake with --forcerun {path}"), lines[0]
        assert (work / path).exists()  # reported, never deleted behind the user's back

    # the advice works: rebuilding the two files gives the clean tables again
    check_ok(run(work, *TABLES, "--forcerun", truncated, flipped))
    for t in TABLES:
        assert (work / t).read_bytes() == (clean / t).read_bytes(), t
    for f in (truncated, flipped):
        assert h5_contents(work / f) == h5_contents(clean / f)
