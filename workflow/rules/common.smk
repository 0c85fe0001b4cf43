# What the rules share: the functions that name their inputs and report files, and the check
# of the meshes the plan left out. Included first by the Snakefile; every other rules file holds
# rules only (snakemake --lint).

from snakemake.settings.types import ExecMode

from pcgau import registry
from pcgau.workflow.figures import RULE_FIGURES, format_files, pair_label

CAPTIONS = os.path.join(workflow.basedir, "reports", "captions")


# ----- meshes (shapes.smk) -----------------------------------------------------------------------
# Unusable meshes (unreadable, disconnected, too few vertices for q...) are found by the plan
# when the workflow starts. Whether to stop is decided when the DAG is built, because only then
# does Snakemake tell whether --keep-going was given: without it the run stops before any job
# with one line per mesh; with it each such mesh is left out of its dataset (and of the tables,
# with a note), its `unusable_mesh` job fails with the mesh's one-line message, and everything
# else goes on.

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


# ----- maps (maps.smk) ---------------------------------------------------------------------------

def pair_inputs(wc):
    ds = plan.datasets[wc.dataset]
    out = {
        "source": plan.path("shape", dataset=wc.dataset, shape=wc.source),
        "target": plan.path("shape", dataset=wc.dataset, shape=wc.target),
        "basis_source": plan.basis_file(wc.dataset, wc.source, wc.basis),
        "basis_target": plan.basis_file(wc.dataset, wc.target, wc.basis),
        "corr": ds.corr_files(wc.source, wc.target),
        "sym": ds.sym_files(wc.source, wc.target),  # the mirrored ground truth (symmetry:), or none
    }
    needs_descriptors = registry.method(wc.method).needs_descriptors
    for side, shape in (("source", wc.source), ("target", wc.target)):  # zoomout.upsample, no17.start lb/auto
        extra = plan.second_path_inputs(wc.method, wc.dataset, shape, wc.basis)
        if needs_descriptors:  # NO17's descriptors, computed in the job from the LB stage's eigenpairs
            extra.setdefault("eigen", plan.lb_file(wc.dataset, shape))
        for key, path in extra.items():
            out[f"{key}_{side}"] = path  # LB eigenpairs (and for LB under auto, another basis)
    evalgeo = plan.evalgeo_file(wc.dataset, wc.source)  # heat, exact: a temporary matrix; edges: none
    if evalgeo:
        out["evalgeo"] = evalgeo
    return out


def pair_mem_mb(stage):
    return lambda wc: plan.mem_mb(stage, wc.dataset, wc.source, method=wc.method)


# ----- shape metrics (metrics.smk) --------------------------------------------------------------

def shape_metrics_inputs(wc):
    out = {"basis": plan.basis_file(wc.dataset, wc.shape, wc.basis), "shape": plan.path("shape", dataset=wc.dataset, shape=wc.shape)}
    evalgeo = plan.evalgeo_file(wc.dataset, wc.shape)  # as for the pairs: none along the edges
    if evalgeo:
        out["evalgeo"] = evalgeo
    return out


# ----- tables (tables.smk) -----------------------------------------------------------------------

TABLE_TITLES = {"pairs": "pairs.csv", "shapes": "shapes.csv", "table1": "Table 1", "table2": "Table 2",  # their labels in the report
                "failed": "failed maps", "per_pair": "per pair: AGE and Figure 1", "notes": "notes",
                "benchmarks": "benchmarks of this run"}


def table_output(name, ext):
    """A table file; the HTML copy is in the report, with its caption."""
    path = PATHS["table"].format(table=name, ext=ext)
    if ext != "html":
        return path
    return report(path, caption=os.path.join(CAPTIONS, f"{name}.rst"), category="Tables", labels={"table": TABLE_TITLES[name]})


# ----- figures (figures.smk) ---------------------------------------------------------------------



def figure_report(png, name, subcategory="{dataset}", **labels):
    """A figure's PNG in the report: its caption, category and labels, the figure named by its
    title (a registered figure's, pcgau.figures, or RULE_FIGURES), after the dataset and before
    the other labels."""
    if name in RULE_FIGURES:
        title, caption = RULE_FIGURES[name], os.path.join(CAPTIONS, f"{name}.rst")
    else:
        fig = registry.figure(name)
        title, caption = fig.title, os.path.join(workflow.basedir, fig.caption)  # an absolute caption stays
    labels = ({} if subcategory != "{dataset}" else {"dataset": "{dataset}"}) | {"figure": title} | labels
    return report(png, caption=caption, category="Figures", subcategory=subcategory, labels=labels)


def figure_rule_output(png, name, **report_args):
    """A rule's output: the PNG in the report, then its other formats (figures.format)."""
    return [figure_report(png, name, **report_args)] + format_files(png, plan.figure_formats)[1:]


def dataset_figure_output(path, figure, pair, fmt):
    """A file of a dataset's figure: the PNG in the report (Figure 1's labelled by its pair), or
    another format of it."""
    if fmt != "png":
        return path
    return figure_report(path, figure, **({"pair": pair_label(*pair)} if pair else {}))
