"""Cluster execution: the workflow through Snakemake's generic cluster executor, and the SLURM profile.

``profiles/local-cluster`` submits every job to a stand-in batch system on this machine that
runs it in a sandbox holding copies of the job's declared inputs only, copies back what it
made, and lists whatever the job touched beyond its declared files (see its ``submit.py``).
The tables of such a run must equal, byte for byte, those of a plain local run of the same
config, each in a fresh directory. ``profiles/slurm`` is checked by a dry run (nothing is
submitted).
"""

import re
from collections import Counter
from concurrent.futures import ThreadPoolExecutor

import pytest

from harness import REPO, TABLES, check_ok, merged, run_snakemake
from pcgau import workflow as wfc

PROFILES = REPO / "profiles"

# Two shapes, one pair, the ground truth and ZoomOut (whose NO17 start needs NO17's descriptors,
# from the LB stage's eigenpairs): every rule up to the tables, in as few jobs as possible.
CONFIG = {
    "datasets": {
        "synthetic": {
            "generate": {"seed": 0, "n_poses": 2, "n_remeshed": 0, "resolution": 1000},
            "landmarks": {"fps": 6},
            "pairs": [["pose0", "pose1"]],
        }
    },
    "bases": {"pcgau": {"q": 100, "sigma": 0.05, "normalize": True}},
    "k": 16,
    "methods": ["gt", "zoomout"],
    "no17": {"n_lb": 30, "icp": 1},
    "zoomout": {"k0": 8},
}
TARGET = "results/tables/pairs.csv"  # the tables rule makes all four tables
RULES = set("synthetic_synthetic shape fps geodesics basis_lb basis_pcgau pair shape_metrics tables".split())


def result_files(workdir):
    return sorted(str(p.relative_to(workdir)) for p in (workdir / "results").rglob("*") if p.is_file())


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The same config run locally and through the local cluster, each in a fresh directory."""
    local, cluster = tmp_path_factory.mktemp("local"), tmp_path_factory.mktemp("cluster")
    with ThreadPoolExecutor(2) as pool:  # side by side: the cluster run waits on its status checks
        on_cluster = pool.submit(run_snakemake, cluster, CONFIG, "--profile", str(PROFILES / "local-cluster"), TARGET)
        here = check_ok(run_snakemake(local, CONFIG, TARGET))
        there = check_ok(on_cluster.result())
    return local, cluster, here.stderr + here.stdout, there.stderr + there.stdout


def rules_run(log):
    """Rule name -> job count, from a run's log."""
    return Counter(re.findall(r"^(?:local)?rule (\w+):$", log, re.M))


def test_cluster_run_gives_the_same_tables_as_a_local_run(runs):
    local, cluster, _, _ = runs
    for table in TABLES:
        assert (cluster / table).read_bytes() == (local / table).read_bytes(), table
    # and the same files, one benchmark per job included
    assert result_files(cluster) == result_files(local)


def test_every_job_ran_in_a_sandbox_of_its_declared_inputs(runs):
    _, cluster, local_log, log = runs
    here, there = rules_run(local_log), rules_run(log)
    assert there == here and set(there) == RULES, (there, here)
    submitted = re.findall(r"external jobid '([^']+)'", log)
    jobs = sorted((cluster / ".snakemake" / "local-cluster").iterdir())
    benchmarks = list((cluster / "results" / "benchmarks").rglob("*.tsv"))
    assert len(submitted) == len(jobs) == len(benchmarks) >= 10, (
        len(submitted),
        [j.name for j in jobs],
        len(benchmarks),
    )
    for job in jobs:
        assert (job / "status").read_text() == "success", f"{job.name}:\n{(job / 'log.txt').read_text()[-3000:]}"
        assert not (job / "sandbox").exists(), job.name  # removed after a successful job
        assert (job / "undeclared.txt").read_text() == "", (
            f"{job.name} touched undeclared files:\n{(job / 'undeclared.txt').read_text()}"
        )
    assert Counter(j.name.rsplit("-", 2)[0] for j in jobs) == rules_run(log)


@pytest.mark.slow
def test_the_sandbox_catches_rules_that_use_undeclared_files(tmp_path):
    """The check itself: a rule reading a file that it does not declare fails in its sandbox,
    and a script that looks into an undeclared folder (and copes with not finding it) is reported."""
    (tmp_path / "Snakefile").write_text(
        'rule all:\n    input: "b.txt", "c.txt"\n'
        'rule b:  # reads a.txt without declaring it\n    output: "b.txt"\n    shell: "cat a.txt > {output}"\n'
        'rule c:  # globs a folder it does not declare\n    input: "a.txt"\n    output: "c.txt"\n    script: "c.py"\n'
    )
    (tmp_path / "c.py").write_text('import glob\nopen(snakemake.output[0], "w").write(str(glob.glob("data/*.txt")))\n')
    (tmp_path / "a.txt").write_text("a")  # in the working directory, not in rule b's sandbox
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "x.txt").write_text("x")
    # the folder's own Snakefile, and the profile's jobs (no --cores)
    proc = run_snakemake(
        tmp_path, None, "--profile", PROFILES / "local-cluster", "--keep-going", snakefile=None, cores=None, timeout=600
    )
    assert proc.returncode != 0 and not (tmp_path / "b.txt").exists() and (tmp_path / "c.txt").read_text() == "[]"
    jobs = {j.name.split("-")[0]: j for j in (tmp_path / ".snakemake" / "local-cluster").iterdir()}
    assert (jobs["b"] / "status").read_text() == "failed"
    assert "a.txt: No such file" in (jobs["b"] / "log.txt").read_text()
    assert (jobs["c"] / "status").read_text() == "success"
    assert "list data/*.txt" in (jobs["c"] / "undeclared.txt").read_text().splitlines()


@pytest.mark.slow
def test_slurm_profile_dry_run(tmp_path):
    """``snakemake --profile profiles/slurm -n`` plans every job with the profile's partition,
    account and runtime, and each rule's own mem_mb (nothing is submitted)."""
    proc = check_ok(run_snakemake(tmp_path, CONFIG, "--profile", str(PROFILES / "slurm"), "--dry-run"))
    out = proc.stdout + proc.stderr
    assert "Using profile" in out and "slurm" in out
    blocks = re.findall(r"^(?:local)?rule (\w+):\n(.*?)(?=^\S|\Z)", out, re.M | re.S)
    assert len(blocks) > 20
    plan = wfc.make_plan(merged(CONFIG), check_meshes=False)
    for rule, body in blocks:
        if rule == "all":  # no command: never submitted
            continue
        res = dict(kv.split("=", 1) for kv in re.search(r"resources: (.*)", body).group(1).split(", "))
        assert res["slurm_partition"] == "CHANGE_ME_PARTITION" and res["slurm_account"] == "CHANGE_ME_ACCOUNT", rule
        assert res["runtime"] == "60", rule
        assert int(res["mem_mb"]) >= 300, rule
        if rule == "basis_pcgau":
            shape = re.search(r"shape=(\w+)", body).group(1)
            assert int(res["mem_mb"]) == plan.mem_mb("pcgau", "synthetic", shape, 100)
