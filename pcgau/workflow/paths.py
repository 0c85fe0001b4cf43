"""Where the workflow writes: every path under ``results/``, spelled once.

The per-shape artifacts (``results/<dataset>/shapes, fps, geodesics, evalgeo, bases``) are named
by every parameter they depend on, so every config shares them. A named run (:func:`use_run`:
the ``run`` key, default the name of the last ``--configfile``) has its own
``results/runs/<run>/`` for the rest (:data:`RUN_KINDS`): the maps and pair metrics
(named by the method but not by its parameters or the landmarks) and what the run is for, its
tables, figures and 3D views; so two configs keep their own maps, tables and reports.

:data:`PATHS` holds one pattern per kind of file. An artifact's pattern encodes exactly the
parameters its stage depends on (its wildcards), so that a parameter change creates new files
for the affected stages only. The rules (``workflow/rules/*.smk``) take their inputs, outputs,
benchmark and log files from here, and the plan (:class:`~pcgau.workflow.plan.Plan`) names the
files it asks for with the same patterns.
"""

PATHS = {
    # one artifact per unit of work; the wildcards are the parameters the stage depends on
    "mesh": "results/{dataset}/meshes/{shape}.off",  # generated (synthetic) datasets only
    "shape": "results/{dataset}/shapes/{shape}.h5",
    "fps": "results/{dataset}/fps/{shape}_q{q}.h5",
    "geodesics": "results/{dataset}/geodesics/{shape}_q{q}_{geodesics}.h5",  # geodesics: edges, heat, exact
    "evalgeo": "results/{dataset}/evalgeo/{shape}_{geodesics}.h5",  # temporary; heat, exact with ground truth only
    "basis": "results/{dataset}/bases/{shape}/{slug}_k{kmax}.h5",  # slug: the basis and its parameters
    "fmap": "results/{dataset}/maps/{source}__{target}/{basis}_{method}_k{k}.h5",
    "pair_metrics": "results/{dataset}/metrics/pairs/{source}__{target}/{basis}_{method}_k{k}.h5",
    "shape_metrics": "results/{dataset}/metrics/shapes/{shape}/{basis}_k{k}_s{s}_t{t}.h5",
    "unusable": "results/{dataset}/unusable/{shape}.txt",  # never made: its job fails with the mesh's message
    # what the run is for
    "table": "results/tables/{table}.{ext}",
    "figure": "results/figures/{dataset}/{figure}.png",
    "view3d": "results/figures/{dataset}/view3d.html",  # the interactive 3D view of every pair
    "sweep_figure": "results/figures/sweep_{param}.png",
    "times_figure": "results/figures/times.png",
    # per job: its time and memory (Snakemake's benchmark file), its output (log)
    "benchmarks": "results/benchmarks",  # the folder the time figure reads
    "benchmark": "results/benchmarks/{rule}/{job}.tsv",
    "log": "results/logs/{rule}/{job}.log",
}

RUN_KINDS = ("fmap", "pair_metrics", "table", "figure", "view3d", "sweep_figure", "times_figure")
"""The kinds of :data:`PATHS` that are one run's (under ``results/runs/<run>/`` for a named run)."""
_SHARED = {kind: PATHS[kind] for kind in RUN_KINDS}


def use_run(run):
    """Point the :data:`RUN_KINDS` of :data:`PATHS` at ``results/runs/<run>/`` (None: at
    ``results/``, as the default run); in place, before the plan and the rules read them."""
    for kind, path in _SHARED.items():
        PATHS[kind] = path.replace("results/", f"results/runs/{run}/", 1) if run else path


def run_folder(run):
    """The folder of a run's tables and figures: ``results`` or ``results/runs/<run>``."""
    return f"results/runs/{run}" if run else "results"


TABLES = ("pairs", "shapes", "table1", "table2", "failed", "per_pair", "notes")
TABLE_FILES = tuple((t, ext) for t in TABLES for ext in ("csv", "md", "html") if (t, ext) != ("notes", "csv"))
"""The (table, extension) of every file the tables job writes (notes have no CSV)."""

# The name of a job among its rule's jobs: its wildcards, as its benchmark and log files are named
# (``results/benchmarks/<rule>/<job>.tsv``, ``results/logs/<rule>/<job>.log``).
JOBS = {
    "synthetic": "{dataset}",  # one rule per dataset, which fills in its name
    "shape": "{dataset}/{shape}",
    "unusable_mesh": "{dataset}/{shape}",
    "fps": "{dataset}/{shape}_q{q}",
    "geodesics": "{dataset}/{shape}_q{q}_{geodesics}",
    "evalgeo": "{dataset}/{shape}_{geodesics}",
    "basis": "{dataset}/{shape}_{slug}_k{kmax}",  # the rules basis_<name>, one per registered basis
    "pair": "{dataset}/{source}__{target}/{basis}_{method}",  # every k of the pair in one job
    "fmap": "{dataset}/{source}__{target}/{basis}_{method}",
    "shape_metrics": "{dataset}/{shape}/{basis}_s{s}_t{t}",  # every k in one job
    "tables": "tables",
    "benchmark_table": "benchmarks",
    "fig_dataset": "{dataset}",
    "view3d": "{dataset}",
    "fig_relative_error": "{dataset}",
    "fig_sweep": "{param}",
    "fig_times": "times",
}

# Each {param} of a path has a fixed syntax, used as a wildcard constraint (the basis and method
# names come from the registry: see Plan.wildcard_constraints).
WILDCARDS = {
    "q": r"\d+",
    "k": r"\d+",
    "kmax": r"\d+",
    "n_lb": r"\d+",
    "s": r"\d+",
    "t": r"\d+",
    "geodesics": "auto|edges|heat|exact",  # pcgau.geometry.geodesics.BASIS_METHODS (auto: resolved by the job)
}


class _Wildcards(dict):
    """Format values that keep every field not given as the wildcard ``{name}``."""

    def __missing__(self, key):
        return "{" + key + "}"


def pattern(kind, **fixed):
    """The pattern ``PATHS[kind]`` with the ``fixed`` fields filled in and the others left as
    wildcards: ``pattern("figure", figure="locality")`` is
    ``results/figures/{dataset}/locality.png``."""
    return PATHS[kind].format_map(_Wildcards(fixed))


def per_size(kind, ks):
    """The named outputs of a job that writes one ``kind`` artifact per size k (every k of the
    run in one job): ``{"<kind>_k<k>": pattern(kind, k=k)}``; the job is told the sizes
    (``params.ks``) and picks its outputs by these names."""
    return {f"{kind}_k{k}": pattern(kind, k=k) for k in ks}


def benchmark_file(rule, stage=None, **fixed):
    """The benchmark file of a job of ``rule``, named as :data:`JOBS` names the jobs of ``stage``
    (default the rule), with the ``fixed`` wildcards filled in."""
    return pattern("benchmark", rule=rule, job=_job(stage or rule, fixed))


def log_file(rule, stage=None, **fixed):
    """The log file of a job of ``rule`` (see :func:`benchmark_file`)."""
    return pattern("log", rule=rule, job=_job(stage or rule, fixed))


def _job(stage, fixed):
    return JOBS[stage].format_map(_Wildcards(fixed))


def benchmark_of_log(log):
    """``(rule, benchmark file)`` of the job whose log file is ``log`` (every rule names its
    benchmark and its log by the same rule and job: :func:`benchmark_file`, :func:`log_file`),
    or None for a path that is not a job's log."""
    head, tail = PATHS["log"].split("{rule}/{job}")
    if not (log.startswith(head) and log.endswith(tail)) or "/" not in log[len(head) : -len(tail)]:
        return None
    rule, job = log[len(head) : -len(tail)].split("/", 1)
    return rule, PATHS["benchmark"].format(rule=rule, job=job)
