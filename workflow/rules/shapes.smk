# Stage 1: a mesh scaled to unit area, with its lumped mass and cotangent stiffness.
#
# Unusable meshes (unreadable, disconnected, too few vertices for q...) are found by the plan
# when the workflow starts. Whether to stop is decided here, when the DAG is built, because
# only then does Snakemake tell whether --keep-going was given: without it the run stops
# before any job with one line per mesh; with it each such mesh is left out of its dataset
# (and of the tables, with a note), its `unusable_mesh` job fails with the mesh's one-line
# message, and everything else goes on.

from snakemake.settings.types import ExecMode

_unusable_checked = []


def check_unusable_meshes():
    """Stop, or warn once, about the meshes the plan left out (see Plan.unusable_mesh_report)."""
    if _unusable_checked or not plan.bad_meshes:
        return
    _unusable_checked.append(True)
    if workflow.workflow_settings.exec_mode != ExecMode.DEFAULT:
        return  # a job run by an executor (cluster node): the main process has decided
    settings = workflow.execution_settings  # None outside execution (--report, --summary ...)
    stop, lines = plan.unusable_mesh_report(keep_going=settings is None or settings.keep_going)
    for line in lines:
        print(line, file=sys.stderr)
    if stop:
        sys.exit(1)


def mesh_input(wc):
    check_unusable_meshes()
    return plan.mesh_file(wc.dataset, wc.shape)


rule shape:
    input:
        mesh=mesh_input,
    output:
        PATHS["shape"],
    benchmark:
        benchmark_file("shape")
    log:
        log_file("shape"),
    threads: 1
    resources:
        mem_mb=lambda wc: plan.mem_mb("shape", wc.dataset, wc.shape),
    script:
        "../scripts/shape.py"


# Under --keep-going, one job per unusable mesh (requested by `rule all`): it fails with the
# mesh's one-line message, so that the run reports it and ends in error. Its output is never made.
rule unusable_mesh:
    input:
        mesh=mesh_input,
    output:
        PATHS["unusable"],
    params:
        message=lambda wc: plan.unusable_message(wc.dataset, wc.shape),
    log:
        log_file("unusable_mesh"),
    threads: 1
    resources:
        mem_mb=100,
    shell:
        "echo pcgau error: {params.message:q} | tee {log:q} >&2; exit 1"
