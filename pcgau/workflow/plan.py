"""The workflow's plan: the config expanded into datasets, bases and parameter grids.

Pure Python (no snakemake import), so that every check can be unit-tested and reused. The
Snakefile validates the config against ``config/schema.yaml`` first, then calls
:func:`~pcgau.workflow.build.make_plan`, which checks what a schema cannot (see :mod:`pcgau.workflow.datasets`; also
k against each basis's limits and the meshes' vertex counts) and raises
:class:`~pcgau.workflow.config.ConfigError` with one line naming the key and the problem.

The bases are those of :mod:`pcgau.registry` that ``config["bases"]`` names, each with its
grid of :class:`~pcgau.workflow.settings.Setting` (one file slug per setting); ``reference``
is the basis that relative errors compare the others with (:attr:`Plan.reference_basis`).
"""

import re
from dataclasses import dataclass, field

from .. import registry
from ..defaults import DEFAULTS, LB, acting, polish_size, second_paths
from ..geometry.geodesics import BASIS_METHODS
from .figures import FigureWiring
from .paths import PATHS, TABLE_FILES, WILDCARDS
from .resources import resources_mb


@dataclass
class Plan(FigureWiring):
    """Everything the rules need, derived from the config once at parse time.

    ``bases`` maps each basis of the run (config order) to its grid of
    :class:`~pcgau.workflow.settings.Setting`; the
    first setting of each and the first k are the *reference parameters* of the figures;
    ``reference_basis`` is the basis that relative errors are computed against.
    """

    datasets: dict
    bases: dict
    ks: list
    # the value of every method and metric parameter that the config sets, by its key:
    # {("zoomout", "k0"): 20, ("metrics", "s"): 80, ...}
    values: dict
    full_geodesics_max_n: int
    figures: dict
    # (dataset, shape) -> (mesh file, one-line message): meshes left out of the plan
    # (``make_plan(bad_meshes="collect")``), see :meth:`unusable_mesh_report`
    bad_meshes: dict = field(default_factory=dict)
    left_out: list = field(default_factory=list)  # notes on datasets left out entirely
    # one line "<file>: <what>" per mesh accepted with a MeshWarning (see make_plan)
    mesh_warnings: list = field(default_factory=list)
    mesh_notes: list = field(default_factory=list)  # "<file>: <note>" per mesh file read as a point cloud
    reference_basis: str = DEFAULTS["reference"]
    evaluation_geodesics: str = DEFAULTS["evaluation_geodesics"]  # evaluation.geodesics: edges, heat or exact

    @property
    def n_lb(self):
        """LB eigenpairs behind NO17's descriptors (``no17.n_lb``)."""
        return self.values[("no17", "n_lb")]

    @property
    def s(self):
        return self.values[("metrics", "s")]

    @property
    def t(self):
        return self.values[("metrics", "t")]

    def metric_params(self, scope="shape"):
        """``{metric: {param: value}}`` of the registered metrics of ``scope`` (shape or pair), as
        the config sets them."""
        return {m.name: {p.name: self.values[p.config] for p in m.params} for m in registry.metrics(scope)}

    @property
    def k0(self):
        return self.values[("zoomout", "k0")]

    def setting(self, slug):
        """The :class:`~pcgau.workflow.settings.Setting` whose file-name slug is ``slug``: the
        values a job computes with, as the plan holds them (no number is read back from a name)."""
        for st in self.settings():
            if st.slug == slug:
                return st
        raise KeyError(slug)

    def slug_regex(self, basis=None):
        """The slugs of the run's settings (of one basis), as a wildcard constraint."""
        slugs = [st.slug for st in self.settings() if basis in (None, st.basis)]
        return "|".join(re.escape(s) for s in sorted(slugs, key=lambda s: (-len(s), s))) or "(?!)"

    def basis_job(self, dataset, slug):
        """What a basis job is told: the basis, its parameters and the atoms to compute."""
        st = self.setting(slug)
        return {"basis": st.basis, "params": st.params, "k": self.basis_k(dataset, st.basis)}

    def basis_k(self, dataset, basis):
        """The atoms of a basis file: ``kmax`` (LB: as many eigenpairs as the descriptors need, :meth:`lb_k`)."""
        return self.lb_k(dataset) if basis == LB else self.kmax

    def q_value(self, text):
        """The q of the FPS and geodesics files named ``..._q<text>``."""
        return {str(q): q for q in self.qs}[text]

    @staticmethod
    def geodesics_value(text):
        """The backend of the geodesics files named ``..._<text>`` (auto, edges, heat, exact; the
        job resolves auto by the shape: heat on a mesh, edges on a point cloud)."""
        return {g: g for g in BASIS_METHODS}[text]

    def evalgeo_file(self, dataset, shape):
        """The evaluation geodesics of a shape (a temporary file, with the backend of
        ``evaluation.geodesics``), or None: along the edges each job searches the distances it
        needs, and a dataset without ground truth has no errors to evaluate, so neither gets
        one (the shape metrics of heat or exact then compute their rows)."""
        if self.evaluation_geodesics == "edges" or not self.datasets[dataset].has_gt:
            return None
        return self.path("evalgeo", dataset=dataset, shape=shape, geodesics=self.evaluation_geodesics)

    def second_path_inputs(self, method, dataset, shape, slug):
        """Basis files a job of ``method`` needs beyond its own basis, for its second path (ZoomOut's
        ``zoomout.upsample``, NO17's ``no17.start``, ZoomOut's too unless ``zoomout.init: k0``):
        under ``lb`` and ``auto`` the LB eigenpairs (the second path and the judge of ``auto``);
        under ``auto`` the LB job's second path is the first other basis of the run (its first
        setting), if there is one. ZoomOut's ``polish`` needs the LB eigenpairs on any path."""
        params = self.method_params(method)
        paths, eigen = second_paths(params), {"eigen": self.lb_file(dataset, shape)}
        if paths <= {"own"}:
            return eigen if params.get("polish", 0) else {}  # ZoomOut's polish: LB eigenfunctions
        lb = registry.basis(LB).file_slug()
        out = dict(eigen)  # LB eigenpairs (pair inputs eigen_source, eigen_target)
        others = [grid[0].slug for name, grid in self.bases.items() if name != LB]
        if "auto" in paths and slug == lb and others:
            out["alt"] = self.basis_file(dataset, shape, others[0])
        return out

    def pair_descriptors(self, method, dataset, source, target):
        """What a pair job of ``method`` computes NO17's descriptors from: ``{"n_lb": ...,
        "landmarks": ...}`` (``no17.n_lb`` LB eigenpairs, and the pair's
        :meth:`~pcgau.workflow.datasets.Dataset.landmark_spec`); None for a method without
        descriptors, so that new landmarks rerun only the methods that use them."""
        if not registry.method(method).needs_descriptors:
            return None
        return {"n_lb": self.n_lb, "landmarks": self.datasets[dataset].landmark_spec(source, target)}

    @property
    def kmax(self):
        return max(self.ks)

    def settings(self):
        """Every :class:`Setting` of the run, basis by basis."""
        return [st for grid in self.bases.values() for st in grid]

    @property
    def qs(self):
        """The q of the bases built from geodesics (the FPS and geodesics jobs)."""
        return sorted({st.params["q"] for st in self.settings() if st.spec.needs_geodesics})

    @property
    def display_order(self):
        """The bases in the order of the tables and figures: the config's, the reference last."""
        return [b for b in self.bases if b != self.reference_basis] + [self.reference_basis]

    def first_settings(self):
        """The reference parameters of the figures: each basis's first setting, by name."""
        return {b: self.bases[b][0] for b in self.display_order}

    def lb_k(self, dataset):
        """LB eigenpairs to compute: k atoms, or the NO17 descriptors' count if more, or ZoomOut's
        ``polish`` if more still (``k``: the k atoms)."""
        ds = self.datasets[dataset]
        needs_descr = any(registry.method(m).needs_descriptors for m in ds.methods)
        polish = self.values.get(("zoomout", "polish"), 0) if "zoomout" in ds.methods else 0
        return max(self.kmax, self.n_lb if needs_descr else 0, polish_size(polish, self.kmax))

    def basis_slugs(self):
        return [st.slug for st in self.settings()]

    def sweeps(self):
        """``{id: (basis or None, param)}`` of the parameters with more than one value: ``k``
        (basis None), and each basis parameter, named by itself when no other basis of the run
        has a parameter of that name, else ``<basis>_<param>``."""
        names = [p.name for b in self.bases for p in registry.basis(b).grid_params]
        out = {}
        for b, grid in self.bases.items():
            for p in registry.basis(b).grid_params:
                if len({st.params[p.name] for st in grid}) > 1:
                    out[p.name if names.count(p.name) == 1 else f"{b}_{p.name}"] = (b, p.name)
        if len(self.ks) > 1:
            out["k"] = (None, "k")
        return out

    def swept(self):
        """The ids of :meth:`sweeps`."""
        return list(self.sweeps())

    def sweep_params(self, sweep_id):
        """What the sweep figure of ``sweep_id`` needs: the swept basis (None for k) and
        parameter, every basis's first setting and the first k."""
        basis, param = self.sweeps()[sweep_id]
        return {
            "basis": basis,
            "param": param,
            "k": self.ks[0],
            "reference": {b: st.as_dict() for b, st in self.first_settings().items()},
        }

    # ----- artifact paths -----------------------------------------------------------------
    def path(self, stage, **wc):
        return PATHS[stage].format(**wc)

    def mesh_file(self, dataset, shape):
        if (dataset, shape) in self.bad_meshes:
            return self.bad_meshes[(dataset, shape)][0]
        return self.datasets[dataset].meshes[shape]

    # ----- meshes left out (make_plan(bad_meshes="collect")) ---------------------------------
    def unusable_files(self):
        """One target per mesh left out, made by a job that fails with the mesh's message
        (the ``unusable_mesh`` rule), so that a ``--keep-going`` run reports it and ends in error."""
        return [self.path("unusable", dataset=d, shape=s) for d, s in sorted(self.bad_meshes)]

    def unusable_message(self, dataset, shape):
        """The one-line message (``<file>: <problem>``) of a mesh left out."""
        return self.bad_meshes[(dataset, shape)][1]

    def unusable_mesh_report(self, keep_going):
        """What the workflow says about the meshes left out: (stop, lines).

        Without ``keep_going`` (or when no dataset is left to run) the run stops before any
        job with one ``pcgau config error: <file>: <problem>`` line per mesh; with it, one
        warning line per mesh, and the other meshes and datasets go on.
        """
        messages = [self.bad_meshes[key][1] for key in sorted(self.bad_meshes)]
        if not messages:
            return False, []
        if not keep_going or not self.datasets:
            lines = [f"pcgau config error: {m}" for m in messages]
            lines[-1] += (
                " (no dataset has two usable meshes left)"
                if keep_going
                else " (snakemake --keep-going runs the other meshes and leaves these out)"
            )
            return True, lines
        return False, [f"pcgau warning: {m} (left out of the tables: --keep-going)" for m in messages]

    def basis_file(self, dataset, shape, slug):
        """The basis artifact of ``slug`` on a shape: ``kmax`` atoms (the LB file: as many
        eigenpairs as the descriptors need, :meth:`lb_k`)."""
        kmax = self.basis_k(dataset, self.setting(slug).basis)
        return self.path("basis", dataset=dataset, shape=shape, slug=slug, kmax=kmax)

    def lb_file(self, dataset, shape):
        """The LB eigenpairs of a shape (NO17's descriptors, ZoomOut's LB path), whether or not
        LB is among the compared bases."""
        return self.basis_file(dataset, shape, registry.basis(LB).file_slug())

    def basis_inputs(self, dataset, shape, slug):
        """Named inputs of a basis job: the shape; the FPS centres and geodesics for a basis
        built from them (``Basis.needs_geodesics``, at its q); the LB eigenpairs (``eigen``) for
        a basis that uses them (``Basis.needs_lb``)."""
        st = self.setting(slug)
        params, spec = st.params, st.spec
        out = {"shape": self.path("shape", dataset=dataset, shape=shape)}
        if spec.needs_geodesics:
            out["fps"] = self.path("fps", dataset=dataset, shape=shape, q=params["q"])
            geo = params.get("geodesics", DEFAULTS["geodesics"])  # a basis without the parameter: the default
            out["geodesics"] = self.path("geodesics", dataset=dataset, shape=shape, q=params["q"], geodesics=geo)
        if spec.needs_lb:
            out["eigen"] = self.lb_file(dataset, shape)
        return out

    def basis_mem_mb(self, dataset, shape, slug):
        """``mem_mb`` of a basis job (the basis's own memory model)."""
        st = self.setting(slug)
        return self.mem_mb(st.basis, dataset, shape, st.params.get("q"), st.params)

    def map_files(self, dataset, kind="fmap"):
        """The maps of every pair, basis setting, method and k (or their errors: ``pair_metrics``)."""
        ds = self.datasets[dataset]
        return [
            self.path(kind, dataset=dataset, source=s, target=t, basis=b, method=m, k=k)
            for (s, t) in ds.pairs
            for b in self.basis_slugs()
            for m in ds.methods
            for k in self.ks
        ]

    def pair_metric_files(self, dataset):
        return self.map_files(dataset, "pair_metrics") if self.datasets[dataset].has_gt else []

    def shape_metric_files(self, dataset, shapes=None, bases=None, ks=None):
        ds = self.datasets[dataset]
        return [
            self.path("shape_metrics", dataset=dataset, shape=sh, basis=b, k=k, s=self.s, t=self.t)
            for sh in (shapes or ds.paired_shapes)
            for b in (bases or self.basis_slugs())
            for k in (ks or self.ks)
        ]

    def table_inputs(self):
        """Files the tables read: pair metrics (or maps, without ground truth) and shape metrics."""
        out = []
        for name, ds in self.datasets.items():
            out += self.pair_metric_files(name) if ds.has_gt else self.map_files(name)
            out += self.shape_metric_files(name)
        return out

    def table_files(self):
        return [self.path("table", table=t, ext=ext) for t, ext in TABLE_FILES]

    def targets(self):
        """What ``rule all`` asks for: the tables, the figures (:meth:`figure_files`) and the
        benchmarks' table."""
        return self.table_files() + self.figure_files() + [self.path("table", table="benchmarks", ext="html")]

    def notes(self):
        return [f"{name}: {note}" for name, ds in self.datasets.items() for note in ds.notes] + list(self.left_out)

    def method_params(self, method):
        """The run's values of the parameters that ``method`` declares with a config key, by name
        (``{"k0": 20, "icp": 5, ...}``) that act on its maps (:func:`~pcgau.defaults.acting`):
        what its pair jobs are told, so that a new k0 reruns the ZoomOut maps only."""
        return acting({p.name: self.values[p.config] for p in registry.method(method).params if p.config})

    def run_parameters(self):
        """Each dataset's parameters, one row each (the benchmarks table's second part): its
        ``shapes`` (in pairs) and ``pairs``, ``correspondence``, ``methods`` with theirs, ``k``,
        and one column per basis (by label, in display order) with every setting of its grid
        (LB: its eigenpairs, k or the NO17 descriptors' count)."""

        def text(params):
            return " ".join(f"{k}={v}" for k, v in params.items())

        rows = []
        for name, ds in self.datasets.items():
            methods = [m + (f" ({text(self.method_params(m))})" if self.method_params(m) else "") for m in ds.methods]
            row = {
                "dataset": name,
                "shapes": len(ds.paired_shapes),
                "pairs": len(ds.pairs),
                "correspondence": ds.correspondence,
                "methods": ", ".join(methods) or "none",
                "k": ", ".join(str(k) for k in self.ks),
            }
            for b in self.display_order:
                extra = {"eigenpairs": self.lb_k(name)} if b == LB else {}
                row[registry.basis(b).label] = "; ".join(
                    text(dict(st.as_dict(), **extra)) or "-" for st in self.bases[b]
                )
            rows.append(row)
        return rows

    def report_summary(self):
        """What the report's front page says of the run, from the plan (never the raw config):
        one entry per dataset with its meshes and its :meth:`run_parameters` row."""
        sources = {n: ds.source for n, ds in self.datasets.items()}
        columns = self.run_parameter_columns()
        return [
            {"name": row["dataset"], "meshes": sources[row["dataset"]], "row": [[c, str(row[c])] for c in columns[1:]]}
            for row in self.run_parameters()
        ]

    def run_parameter_columns(self):
        return ["dataset", "shapes", "pairs", "correspondence", "methods", "k"] + [
            registry.basis(b).label for b in self.display_order
        ]

    def vertex_count(self, dataset, shape):
        """The vertex count of a shape when known at parse time (a user mesh's; a synthetic
        shape's estimate from its resolution), else None."""
        ds = self.datasets[dataset]
        return ds.n.get(shape) or (int(1.6 * ds.generate.get("resolution", 3000)) if ds.kind == "synthetic" else None)

    def mem_mb(self, stage, dataset, shape=None, q=None, params=None, method=None):
        """``mem_mb`` of one job of ``stage`` (see :func:`resources_mb`; ``params``: a basis job's;
        ``method``: a pair job's, which computes NO17's descriptors if the method needs them)."""
        n = self.vertex_count(dataset, shape)
        k = self.kmax if stage in ("fmap", "pair") else max(self.kmax, self.lb_k(dataset))
        max_full = self.full_geodesics_max_n if self.evaluation_geodesics != "edges" else 0  # no matrix along edges
        n_lb = self.n_lb if method and registry.method(method).needs_descriptors else 0
        return resources_mb(stage, n, q or max(self.qs, default=DEFAULTS["q"]), k, max_full, params, n_lb)

    def dataset_regex(self, has_gt):
        """Regex of the datasets with (or without) ground truth; one that matches nothing if none."""
        names = [d for d, ds in self.datasets.items() if ds.has_gt == has_gt]
        return "|".join(re.escape(d) for d in names) or "(?!)"

    def wildcard_constraints(self):
        shapes = {s for ds in self.datasets.values() for s in ds.shapes} | {s for _, s in self.bad_meshes}
        shapes = sorted(shapes, key=lambda s: (-len(s), s))
        shape_re = "|".join(re.escape(s) for s in shapes) or "(?!)"
        datasets = list(self.datasets) + sorted({d for d, _ in self.bad_meshes} - set(self.datasets))
        out = dict(WILDCARDS)  # and the names of the registry now (plug-ins too)
        out.update(
            basis=self.slug_regex(),
            method="|".join(registry.method_names()),
            param="|".join(re.escape(p) for p in self.swept()) or "(?!)",
        )
        out.update(
            dataset="|".join(re.escape(d) for d in datasets) or "(?!)", shape=shape_re, source=shape_re, target=shape_re
        )
        return out
