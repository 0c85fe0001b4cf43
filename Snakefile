"""PC-GAU workflow: meshes -> bases -> functional maps -> metrics -> tables, figures, report.

    snakemake -c2                                # the default synthetic experiment
    snakemake -c2 --configfile mine.yaml         # your meshes (see README.md)
    snakemake --report reports/report.html       # one self-contained HTML file, of a finished run

Every stage writes one HDF5 artifact per unit of work under results/; see
workflow/rules/*.smk (one file per stage) and pcgau/workflow/ (the plan: pcgau.workflow.plan).
The rules take every path they name from pcgau.workflow.paths (PATHS); each job's output goes
to its log, results/logs/<rule>/<job>.log, and its one-line error also to the terminal.
"""

import os
import sys

from snakemake.exceptions import WorkflowError
from snakemake.utils import min_version, validate

import pcgau
from pcgau.workflow.config import run_name, schema_error_line
from pcgau.workflow.schema import write_schema
from pcgau.workflow.paths import PATHS, TABLE_FILES, benchmark_file, log_file, pattern, per_size, use_run
from pcgau.workflow.build import make_plan
from pcgau.workflow.report import pending_jobs, report_requested, stale_report_line
from pcgau.workflow.resources import resources_mb

min_version("8.0")

configfile: os.path.join(workflow.basedir, "config", "config.yaml")


config.pop("pcgau_plan", None)  # this file's own key (below), in the config a nested snakemake is given
try:
    # config/schema.yaml with the registry's blocks (each basis's, method's and metric's parameters)
    _schema = write_schema(
        os.path.join(workflow.basedir, "config", "schema.yaml"), os.path.join(".snakemake", pcgau.__name__, "schema.json")
    )
    validate(config, _schema, set_default=True)
    # results/runs/<run>/ for this config's tables and figures (default: the --configfile's name)
    config["run"] = run_name(config, workflow.config_settings.configfiles)
    use_run(config["run"])
    # unusable meshes stop the run, or are left out under --keep-going: see workflow/rules/common.smk
    plan = make_plan(config, cache_file=os.path.join(".snakemake", pcgau.__name__, "meshes.json"), bad_meshes="collect")
except WorkflowError as exc:
    sys.exit(f"pcgau config error: {schema_error_line(str(exc), _schema)}")
except pcgau.InputError as exc:
    sys.exit(f"pcgau config error: {exc}")

# --report: only of this config's finished run (one line otherwise, see pcgau.workflow.report)
if report_requested() and os.environ.get("PCGAU_REPORT_CHECK", "1") != "0":
    try:
        _pending = pending_jobs(
            workflow.main_snakefile, os.getcwd(), dict(workflow.config_settings.overwrite_config, run=config["run"])
        )
    except RuntimeError as exc:
        sys.exit(f"pcgau report: cannot tell whether results/ are up to date: {exc}")
    if _pending:
        sys.exit(stale_report_line(_pending, [os.path.relpath(f) for f in workflow.config_settings.configfiles],
                                   bool(workflow.config_settings.config)))

wildcard_constraints:
    **plan.wildcard_constraints(),

# the report's front page reads the plan (reports/workflow.rst), never the raw config
config["pcgau_plan"] = {"datasets": plan.report_summary()}

report: os.path.join(workflow.basedir, "reports", "workflow.rst")


rule all:
    input:
        plan.targets(),
        plan.unusable_files(),
    default_target: True


include: "workflow/rules/common.smk"
include: "workflow/rules/meshes.smk"
include: "workflow/rules/shapes.smk"
include: "workflow/rules/sampling.smk"
include: "workflow/rules/geodesics.smk"
include: "workflow/rules/bases.smk"
include: "workflow/rules/maps.smk"
include: "workflow/rules/metrics.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/figures.smk"
