"""The workflow's configuration, expanded into a plan of shapes, pairs and parameter grids.

Pure Python (no snakemake import), so that every check can be unit-tested and reused. The
Snakefile validates the config against ``config/schema.yaml`` first (types, ranges, unknown
keys), then calls :func:`make_plan`, which checks what a schema cannot (globs that match
nothing, meshes that fail to load, k > q, missing ``.vts`` or map files, unknown shape names
in ``pairs``) and raises :class:`ConfigError` with one line naming the key and the problem.

Paths of the artifacts are in :data:`PATHS`; each encodes exactly the parameters its stage
depends on, so that a parameter change creates new files for the affected stages only.

The bases are those of :mod:`pcgau.registry` that ``config["bases"]`` names, each with its
grid of :class:`Setting` (one file slug per setting); ``reference`` is the basis that relative
errors compare the others with (:attr:`Plan.reference_basis`).
"""

import glob
import itertools
import json
import os
import re
import sys
from dataclasses import dataclass, field

from . import registry
from .errors import InputError
from .registry import fmt_number  # noqa: F401 (the number format of the paths)

METHODS = registry.method_names()  # as registered when this module is imported; see pcgau.registry
CORRESPONDENCES = ("identity", "vts", "map", "none")
RESERVED = ("tables", "figures", "benchmarks")
NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$")

# One artifact per unit of work; the wildcards are the parameters the stage depends on.
PATHS = {
    "mesh": "results/{dataset}/meshes/{shape}.off",  # generated (synthetic) datasets only
    "shape": "results/{dataset}/shapes/{shape}.h5",
    "fps": "results/{dataset}/fps/{shape}_q{q}.h5",
    "geodesics": "results/{dataset}/geodesics/{shape}_q{q}.h5",
    "evalgeo": "results/{dataset}/evalgeo/{shape}.h5",
    "basis": "results/{dataset}/bases/{shape}/{slug}_k{kmax}.h5",  # slug: the basis and its parameters
    "descriptors": "results/{dataset}/descriptors/{source}__{target}_lb{nlb}.h5",
    "fmap": "results/{dataset}/maps/{source}__{target}/{basis}_{method}_k{k}.h5",
    "pair_metrics": "results/{dataset}/metrics/pairs/{source}__{target}/{basis}_{method}_k{k}.h5",
    "shape_metrics": "results/{dataset}/metrics/shapes/{shape}/{basis}_k{k}_s{s}_t{t}.h5",
    "unusable": "results/{dataset}/unusable/{shape}.txt",  # never made: its job fails with the mesh's message
}
TABLES = ("pairs", "shapes", "table1", "table2", "failed", "notes")
FIGURES = ("fig1_transfer", "fig2_atoms", "fig4_dirichlet", "fig5_spatial", "locality")
# Each {param} slug also has a fixed syntax, used as a wildcard constraint.
WILDCARDS = {
    "q": r"\d+",
    "k": r"\d+",
    "kmax": r"\d+",
    "nlb": r"\d+",
    "s": r"\d+",
    "t": r"\d+",
    "sigma": r"[0-9][0-9.e+-]*",
    "normalize": r"[01]",
    "method": "|".join(METHODS),
    "basis": "|".join(b.wildcard() for b in registry.bases()),  # read again by Plan.wildcard_constraints
}


class ConfigError(InputError):
    """A bad configuration: ``config <key>: <problem>`` on one line."""

    def __init__(self, key, problem):
        super().__init__(f"config {key}", problem)


def as_list(value):
    """A scalar or a list of them, as a list."""
    return list(value) if isinstance(value, (list, tuple)) else [value]


@dataclass(frozen=True)
class Setting:
    """One point of a basis's parameter grid: the basis's name and its ``(param, value)`` pairs."""

    basis: str
    values: tuple = ()

    @property
    def params(self):
        return dict(self.values)

    @property
    def spec(self):
        return registry.basis(self.basis)

    @property
    def slug(self):
        return self.spec.file_slug(self.params)

    def as_dict(self):
        """The parameters as the figures and tables show them (floats at 6 significant digits)."""
        return {k: float(fmt_number(v)) if isinstance(v, float) else v for k, v in self.values}

    def describe(self):
        """The basis's name, label, colour, file slug and parameters (the figures' ``fig["bases"]``)."""
        spec = self.spec
        return {"name": self.basis, "label": spec.label, "color": spec.color, "slug": self.slug, "params": self.as_dict()}


def parse_basis_slug(slug):
    """A file-name slug (``lb``, ``pcgau_q{q}_s{sigma}_n{0|1}``, see :mod:`pcgau.registry`) ->
    (basis name, params dict)."""
    for b in registry.bases():
        params = b.from_slug(slug)
        if params is not None:
            return b.name, params
    raise InputError("basis", f"unknown basis slug {slug!r}")


@dataclass
class Dataset:
    """One dataset of the plan: its shapes (name -> mesh path), pairs and how they correspond."""

    name: str
    kind: str  # "user" or "synthetic"
    meshes: dict
    correspondence: str
    pairs: list
    methods: list
    landmarks: object = None  # list of ints, dict shape -> list, or None
    maps: dict = field(default_factory=dict)  # (source, target) -> map file (correspondence: map)
    generate: dict = field(default_factory=dict)  # synthetic parameters
    n: dict = field(default_factory=dict)  # shape -> vertex count, when known at parse time
    up: str = "auto"  # vertical axis in the figures
    notes: list = field(default_factory=list)
    bad: dict = field(default_factory=dict)  # shape -> one-line message (make_plan(bad_meshes="collect"))

    @property
    def shapes(self):
        return sorted(self.meshes)

    @property
    def has_gt(self):
        return self.correspondence != "none"

    def vts(self, shape):
        return os.path.splitext(self.meshes[shape])[0] + ".vts"

    def corr_files(self, source, target):
        """The files that define the ground truth of a pair (none for identity)."""
        if self.correspondence == "vts":
            return [self.vts(source), self.vts(target)]
        if self.correspondence == "map":
            return [self.maps[(source, target)]]
        return []

    def template_files(self):
        """Per-shape files that relate each shape to a common template (vts), else []."""
        return [self.vts(s) for s in self.shapes] if self.correspondence == "vts" else []

    def landmark_spec(self, source, target):
        """The landmarks of a pair as the descriptor stage takes them (see
        :func:`pcgau.artifacts.landmark_pairs`): None, ``{"fps": N}``, ``{"indices": [...]}``
        (resolved through the correspondence) or ``{"M": [...], "N": [...]}`` (vertex ids)."""
        lm = self.landmarks
        if lm is None:
            return None
        if isinstance(lm, dict) and set(lm) == {"fps"}:
            return {"fps": int(lm["fps"])}
        if isinstance(lm, dict):
            return {"M": list(lm[source]), "N": list(lm[target])}
        if self.correspondence == "none":
            return {"M": list(lm), "N": list(lm)}
        return {"indices": list(lm)}


@dataclass
class Plan:
    """Everything the rules need, derived from the config once at parse time.

    ``bases`` maps each basis of the run (config order) to its grid of :class:`Setting`; the
    first setting of each and the first k are the *reference parameters* of the figures;
    ``reference_basis`` is the basis that relative errors are computed against.
    """

    datasets: dict
    bases: dict
    ks: list
    n_lb: int
    k0: int
    icp: int
    s: int
    t: int
    full_geodesics_max_n: int
    figures: dict
    # (dataset, shape) -> (mesh file, one-line message): meshes left out of the plan
    # (``make_plan(bad_meshes="collect")``), see :meth:`unusable_mesh_report`
    bad_meshes: dict = field(default_factory=dict)
    left_out: list = field(default_factory=list)  # notes on datasets left out entirely
    # one line "<file>: <what>" per mesh accepted with a MeshWarning (see make_plan)
    mesh_warnings: list = field(default_factory=list)
    upsample: str = "own"  # ZoomOut's path (pipeline.match): own, lb or auto
    reference_basis: str = registry.DEFAULTS["reference"]

    def zoomout_extra_inputs(self, dataset, shape, slug):
        """Basis files a ZoomOut job needs beyond its own basis: the LB basis under ``lb`` and
        ``auto`` (the second path and the judge of ``auto``); under ``auto`` the LB job's second
        path is the first other basis of the run (its first setting), if there is one."""
        if self.upsample == "own":
            return {}
        lb = registry.basis(registry.LB).file_slug()
        out = {"eigen": self.lb_file(dataset, shape)}  # LB eigenpairs (pair inputs eigen_source, eigen_target)
        others = [grid[0].slug for name, grid in self.bases.items() if name != registry.LB]
        if self.upsample == "auto" and slug == lb and others:
            out["alt"] = self.basis_file(dataset, shape, others[0])
        return out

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
        """LB eigenpairs to compute: k atoms, or the NO17 descriptors' count if more."""
        ds = self.datasets[dataset]
        needs_descr = any(registry.method(m).needs_descriptors for m in ds.methods)
        return max(self.kmax, self.n_lb) if needs_descr else self.kmax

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
        return {"basis": basis, "param": param, "k": self.ks[0],
                "reference": {b: st.as_dict() for b, st in self.first_settings().items()}}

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
        return [PATHS["unusable"].format(dataset=d, shape=s) for d, s in sorted(self.bad_meshes)]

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
            lines[-1] += (" (no dataset has two usable meshes left)" if keep_going
                          else " (snakemake --keep-going runs the other meshes and leaves these out)")
            return True, lines
        return False, [f"pcgau warning: {m} (left out of the tables: --keep-going)" for m in messages]

    def basis_file(self, dataset, shape, slug):
        """The basis artifact of ``slug`` on a shape: ``kmax`` atoms (the LB file: as many
        eigenpairs as the descriptors need, :meth:`lb_k`)."""
        kmax = self.lb_k(dataset) if parse_basis_slug(slug)[0] == registry.LB else self.kmax
        return self.path("basis", dataset=dataset, shape=shape, slug=slug, kmax=kmax)

    def lb_file(self, dataset, shape):
        """The LB eigenpairs of a shape (NO17's descriptors, ZoomOut's LB path), whether or not
        LB is among the compared bases."""
        return self.basis_file(dataset, shape, registry.basis(registry.LB).file_slug())

    def basis_inputs(self, dataset, shape, slug):
        """Named inputs of a basis job: the shape; the FPS centres and geodesics for a basis
        built from them (``Basis.needs_geodesics``, at its q); the LB eigenpairs (``eigen``) for
        a basis that uses them (``Basis.needs_lb``)."""
        name, params = parse_basis_slug(slug)
        out = {"shape": self.path("shape", dataset=dataset, shape=shape)}
        spec = registry.basis(name)
        if spec.needs_geodesics:
            out["fps"] = self.path("fps", dataset=dataset, shape=shape, q=params["q"])
            out["geodesics"] = self.path("geodesics", dataset=dataset, shape=shape, q=params["q"])
        if spec.needs_lb:
            out["eigen"] = self.lb_file(dataset, shape)
        return out

    def basis_mem_mb(self, dataset, shape, slug):
        """``mem_mb`` of a basis job (the basis's own memory model)."""
        name, params = parse_basis_slug(slug)
        return self.mem_mb(name, dataset, shape, params.get("q"))

    def descriptors_file(self, dataset, source, target):
        return self.path("descriptors", dataset=dataset, source=source, target=target, nlb=self.n_lb)

    def map_files(self, dataset):
        ds = self.datasets[dataset]
        return [self.path("fmap", dataset=dataset, source=s, target=t, basis=b, method=m, k=k)
                for (s, t) in ds.pairs for b in self.basis_slugs() for m in ds.methods for k in self.ks]

    def pair_metric_files(self, dataset):
        return [f.replace("/maps/", "/metrics/pairs/", 1) for f in self.map_files(dataset)] if self.datasets[dataset].has_gt else []

    def shape_metric_files(self, dataset, shapes=None, bases=None, ks=None):
        ds = self.datasets[dataset]
        return [self.path("shape_metrics", dataset=dataset, shape=sh, basis=b, k=k, s=self.s, t=self.t)
                for sh in (shapes or ds.shapes) for b in (bases or self.basis_slugs()) for k in (ks or self.ks)]

    def table_inputs(self):
        """Files the tables read: pair metrics (or maps, without ground truth) and shape metrics."""
        out = []
        for name, ds in self.datasets.items():
            out += self.pair_metric_files(name) if ds.has_gt else self.map_files(name)
            out += self.shape_metric_files(name)
        return out

    def figure_files(self):
        out = [f"results/figures/{d}/{f}.png" for d in self.datasets for f in FIGURES]
        out += [f"results/figures/{d}/relative_error.png" for d, ds in self.datasets.items() if ds.has_gt]  # from pairs.csv
        out += [f"results/figures/sweep_{p}.png" for p in self.swept()]
        return out + ["results/figures/times.png"]

    def table_files(self):
        return [f"results/tables/{t}.{ext}" for t in TABLES for ext in ("csv", "md", "html") if not (t == "notes" and ext == "csv")]

    def targets(self):
        return self.table_files() + self.figure_files() + ["results/tables/benchmarks.html"]

    # ----- figures ----------------------------------------------------------------------------
    def reference_shape(self, dataset):
        """The shape the per-dataset figures are drawn on: the first by name."""
        return self.datasets[dataset].shapes[0]

    def figure_method(self, dataset):
        """The method of the maps in Figures 1 and 5: the dataset's first, or None."""
        methods = self.datasets[dataset].methods
        return methods[0] if methods else None

    def figure_inputs(self, figure, dataset):
        """Named inputs of a per-dataset figure, every basis at its first setting and the first
        k: ``basis_<b>`` (Figure 2), ``metrics_<b>`` (Figures 4, 5 and locality; a list per
        shape in Figure 5), ``map_<b>`` and ``err_<b>`` (Figure 1; ``err_<b>`` a list per pair
        in Figure 5) for each basis name ``<b>``."""
        ds = self.datasets[dataset]
        ref, k = self.reference_shape(dataset), self.ks[0]
        first = self.first_settings()
        shape = lambda s: self.path("shape", dataset=dataset, shape=s)
        metrics = lambda st, shapes: self.shape_metric_files(dataset, shapes, [st.slug], [k])
        method = self.figure_method(dataset)
        pairs_of = lambda st, pairs: [self.path("pair_metrics" if ds.has_gt else "fmap", dataset=dataset, source=a, target=t, basis=st.slug,
                                                method=method, k=k) for a, t in pairs] if method else []
        per_basis = lambda prefix, files: {f"{prefix}_{b}": files(st) for b, st in first.items()}
        if figure == "fig2_atoms":
            return dict(shape=shape(ref), **per_basis("basis", lambda st: self.basis_file(dataset, ref, st.slug)))
        if figure in ("fig4_dirichlet", "locality"):
            return dict(shape=shape(ref), **per_basis("metrics", lambda st: metrics(st, [ref])[0]))
        if figure == "fig5_spatial":
            out = dict(shape=shape(ref), templates=ds.template_files(), **per_basis("metrics", lambda st: metrics(st, ds.shapes)))
            if ds.has_gt and method:
                out.update(per_basis("err", lambda st: pairs_of(st, ds.pairs)), target=shape(ds.pairs[0][1]))
            return out
        if figure == "fig1_transfer":
            a, t = ds.pairs[0]
            out = {"source": shape(a), "target": shape(t)}
            if method:
                out.update(per_basis("map", lambda st: self.path("fmap", dataset=dataset, source=a, target=t, basis=st.slug, method=method, k=k)))
                if ds.has_gt:
                    out.update(per_basis("err", lambda st: pairs_of(st, [(a, t)])[0]))
            return out
        raise KeyError(figure)

    def dataset_figure_inputs(self, dataset):
        """The inputs of every per-dataset figure (:data:`FIGURES`), each named
        ``<figure>__<input>`` (see :meth:`figure_inputs`), for the job that draws them all."""
        return {f"{figure}__{key}": value for figure in FIGURES for key, value in self.figure_inputs(figure, dataset).items()}

    def figure_params(self, dataset):
        ds = self.datasets[dataset]
        return {"dataset": dataset, "up": ds.up, "atoms": [a for a in self.figures.get("atoms", [1, 2, 3, 5, 10, 20]) if a < self.kmax][:8],
                "correspondence": ds.correspondence, "method": self.figure_method(dataset), "k": self.ks[0],
                "bases": [st.describe() for st in self.first_settings().values()], "reference_basis": self.reference_basis,
                "shapes": ds.shapes, "pairs": [list(p) for p in ds.pairs], "reference": self.reference_shape(dataset)}

    def notes(self):
        return [f"{name}: {note}" for name, ds in self.datasets.items() for note in ds.notes] + list(self.left_out)

    def mem_mb(self, stage, dataset, shape=None, q=None):
        """``mem_mb`` of one job of ``stage`` (see :func:`resources_mb`)."""
        ds = self.datasets[dataset]
        n = ds.n.get(shape) or (int(1.6 * ds.generate.get("resolution", 3000)) if ds.kind == "synthetic" else None)
        k = self.kmax if stage in ("fmap", "pair") else max(self.kmax, self.lb_k(dataset))
        return resources_mb(stage, n, q or max(self.qs, default=registry.DEFAULTS["q"]), k, self.full_geodesics_max_n)

    def dataset_regex(self, has_gt):
        """Regex of the datasets with (or without) ground truth; one that matches nothing if none."""
        names = [d for d, ds in self.datasets.items() if ds.has_gt == has_gt]
        return "|".join(re.escape(d) for d in names) or "(?!)"

    def wildcard_constraints(self):
        shapes = {s for ds in self.datasets.values() for s in ds.shapes} | {s for _, s in self.bad_meshes}
        shapes = sorted(shapes, key=lambda s: (-len(s), s))
        shape_re = "|".join(re.escape(s) for s in shapes) or "(?!)"
        datasets = list(self.datasets) + sorted({d for d, _ in self.bad_meshes} - set(self.datasets))
        out = dict(WILDCARDS)
        out.update(basis="|".join(b.wildcard() for b in registry.bases()), method="|".join(registry.method_names()),
                   param="|".join(re.escape(p) for p in self.swept()) or "(?!)")
        out.update(dataset="|".join(re.escape(d) for d in datasets) or "(?!)",
                   shape=shape_re, source=shape_re, target=shape_re)
        return out


# ----- building the plan ----------------------------------------------------------------------

def make_plan(config, check_meshes=True, cache_file=None, bad_meshes="raise", warn=True):
    """Check ``config`` (already validated against the schema) and expand it into a :class:`Plan`.

    Parameters
    ----------
    config : dict, the merged Snakemake config
    check_meshes : load every user mesh once (cached in ``cache_file`` by path, size and
        modification time) so that a mesh that fails to load stops the run before any job;
        the ``.vts`` and map files and the landmarks are then checked against the meshes too
    bad_meshes : ``"raise"`` (the first unusable mesh raises) or ``"collect"``: a mesh that
        fails to load, is disconnected or has too few vertices for q (or the LB eigenpairs)
        is left out of its dataset (with its pairs, and the dataset itself when fewer than
        two shapes or no pair remain) and recorded in ``Plan.bad_meshes``; the Snakefile
        then stops or goes on, as :meth:`Plan.unusable_mesh_report` says.
    warn : print one line ``pcgau warning: <file>: <what>`` on stderr per mesh accepted
        with a :class:`~pcgau.errors.MeshWarning` (a self-contact, non-manifold edges), also
        when its verdict comes from the cache; the lines are in ``Plan.mesh_warnings`` either
        way. The workflow's jobs load such a mesh without repeating the warning.

    Raises :class:`ConfigError` (one line) on the first problem found; bad correspondences
    and parameters always raise.
    """
    if bad_meshes not in ("raise", "collect"):
        raise ValueError(f"bad_meshes must be 'raise' or 'collect', got {bad_meshes!r}")
    collect = bad_meshes == "collect"
    D = registry.DEFAULTS
    ks = _ints("k", config.get("k", D["k"]))
    reference = config.get("reference", D["reference"])
    bases = dict(config.get("bases") or {D["basis"]: {}})
    if bases.get(reference) is False:
        raise ConfigError("reference", f"the reference basis {reference!r} is left out (bases.{reference}: false)")
    bases.setdefault(reference, {})  # relative errors need the reference: run with its defaults when not listed
    grids = _basis_grids(bases)
    for st in (st for grid in grids.values() for st in grid):
        limit = st.spec.k_limit(st.params) if st.spec.k_limit else None
        if limit is not None and max(ks) > limit[0]:
            raise ConfigError("k", f"k={max(ks)} exceeds {limit[1]}")
    known = registry.method_names()
    methods = list(config.get("methods", list(known)))
    for m in methods:
        if m not in known:
            raise ConfigError("methods", f"unknown method {m!r}; choose from {', '.join(known)}")
    no17 = config.get("no17") or {}
    zo = config.get("zoomout") or {}
    mt = config.get("metrics") or {}
    ev = config.get("evaluation") or {}
    k0 = int(zo.get("k0", D["k0"]))
    upsample = zo.get("upsample", D["upsample"])
    plan = Plan(datasets={}, bases=grids, reference_basis=reference, ks=_unique(ks), n_lb=int(no17.get("n_lb", D["n_lb_descr"])), k0=k0,
                icp=int(no17.get("icp", D["icp"])), s=int(mt.get("s", 80)), t=int(mt.get("t", 10)),
                full_geodesics_max_n=int(ev.get("full_geodesics_max_n", 12000)),
                figures=dict(config.get("figures") or {}), upsample=upsample)
    cache = _MeshCache(cache_file) if check_meshes else None
    for name, entry in (config.get("datasets") or {}).items():
        entry = entry or {}
        if not entry.get("enabled", True):
            continue
        plan.datasets[name] = _dataset(name, entry, methods, cache, collect)
    if cache is not None:
        cache.save()
        plan.mesh_warnings = [f"{mesh}: {text}" for mesh, text in cache.warnings.items()]
        for line in plan.mesh_warnings if warn else ():
            print(f"pcgau warning: {line}", file=sys.stderr, flush=True)
    if not plan.datasets:
        raise ConfigError("datasets", "no dataset enabled")
    grows = [m for ds in plan.datasets.values() for m in ds.methods if "k0" in registry.method(m).defaults]
    if grows and k0 > min(ks):
        raise ConfigError("zoomout.k0", f"k0={k0} exceeds k={min(ks)}: ZoomOut grows the map from k0 to k")
    bounds = []  # (vertices needed, config key, "name=value") of each setting, the largest first
    for st in plan.settings():
        name, value = st.spec.vertex_bound(plan.kmax, st.params)
        bounds.append((value, "k" if name == "k" else f"bases.{st.basis}.{name}", f"{name}={value}"))
    bounds.sort(key=lambda b: -b[0])
    for ds in list(plan.datasets.values()):
        for shape, n in ds.n.items():
            error = None
            over = [b for b in bounds if n is not None and n <= b[0]]
            if over:
                error = ConfigError(over[0][1], f"{over[0][2]} is not below the {n} vertices of {ds.meshes[shape]} (dataset {ds.name})")
            elif n is not None and n <= plan.lb_k(ds.name):
                error = ConfigError("k", f"{plan.lb_k(ds.name)} LB eigenpairs need more than the {n} vertices of {ds.meshes[shape]}")
            if error is not None and not collect:
                raise error
            if error is not None:
                ds.bad.setdefault(shape, str(error))
        if ds.bad:
            _leave_out_bad_meshes(plan, ds)
    return plan


def _leave_out_bad_meshes(plan, ds):
    """Move the unusable meshes of ``ds`` to ``plan.bad_meshes``, with their pairs; drop the
    dataset when fewer than two shapes or no pair remain. Notes say what was left out."""
    for shape, message in sorted(ds.bad.items()):
        plan.bad_meshes[(ds.name, shape)] = (ds.meshes[shape], message)
        ds.notes.append(f"shape {shape} left out ({message})")
    ds.meshes = {s: f for s, f in ds.meshes.items() if s not in ds.bad}
    ds.n = {s: n for s, n in ds.n.items() if s not in ds.bad}
    ds.pairs = [(a, b) for a, b in ds.pairs if a not in ds.bad and b not in ds.bad]
    if len(ds.meshes) < 2 or not ds.pairs:
        del plan.datasets[ds.name]
        plan.left_out += [f"{ds.name}: {note}" for note in ds.notes]
        plan.left_out.append(f"{ds.name}: dataset left out: {len(ds.bad)} unusable mesh(es) leave "
                             f"{len(ds.meshes)} shape(s) and {len(ds.pairs)} pair(s) to match")


def _basis_grids(config):
    """``config["bases"]`` -> {basis name: [Setting, ...]}: each basis of the run (a name of
    :mod:`pcgau.registry`; ``false`` leaves a basis of the default config out) with the grid of
    its parameters (each a value or a list), the first value of each first."""
    grids = {}
    for name, spec in config.items():
        if spec is False:
            continue
        if name not in registry.basis_names():
            raise ConfigError("bases", f"unknown basis {name!r}; the registered bases are {', '.join(registry.basis_names())}"
                              f" (a basis of your own: see {registry.PLUGINS_ENV} in README.md)")
        if spec is not None and not isinstance(spec, dict):
            raise ConfigError(f"bases.{name}", f"must be a mapping of parameters (or false to leave it out), got {spec!r}")
        spec, b = spec or {}, registry.basis(name)
        params = b.grid_params
        unknown = sorted(set(spec) - {p.name for p in params})
        if unknown:
            takes = ", ".join(p.name for p in params) or "no parameter"
            raise ConfigError(f"bases.{name}", f"unknown parameter {unknown[0]!r}; {b.label} takes {takes}")
        values = []
        for p in params:
            raw = spec.get(p.name, p.default)
            # a list-valued parameter (sigmas: [0.02, 0.05]) is one value; a list of lists, a grid
            raw = [raw] if isinstance(p.default, tuple) and not (isinstance(raw, (list, tuple)) and raw
                                                                  and isinstance(raw[0], (list, tuple))) else as_list(raw)
            if not raw:
                raise ConfigError(f"bases.{name}.{p.name}", "empty list")
            try:
                values.append(_unique([p.parse(v, f"config bases.{name}.{p.name}") for v in raw]))
            except InputError as exc:
                raise ConfigError(f"bases.{name}.{p.name}", exc.problem) from None
        grid = [Setting(name, tuple(zip([p.name for p in params], combo))) for combo in itertools.product(*values)]
        if len({st.slug for st in grid}) < len(grid):
            raise ConfigError(f"bases.{name}", "two settings have the same file name (values equal to 6 significant digits)")
        grids[name] = grid
    if not grids:
        raise ConfigError("bases", "no basis left to run")
    return grids


def _ints(key, value):
    out = []
    for v in as_list(value):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not float(v).is_integer() or v < 1:
            raise ConfigError(key, f"must be a positive integer or a list of them, got {v!r}")
        out.append(int(v))
    if not out:
        raise ConfigError(key, "empty list")
    return out


def _unique(values):
    seen = []
    for v in values:
        if v not in seen:
            seen.append(v)
    return seen


def synthetic_names(n_poses=4, n_remeshed=1):
    """Shape names of the synthetic dataset (as :func:`pcgau.synthetic.write_dataset` names them)."""
    return [f"pose{i}" for i in range(n_poses)] + [f"remesh{i}" for i in range(n_remeshed)]


def _dataset(name, entry, methods, cache, collect=False):
    key = f"datasets.{name}"
    if not NAME_RE.match(name) or "__" in name or name in RESERVED:
        raise ConfigError(key, f"dataset name {name!r} must be letters, digits, '_', '.', '+', '-' (no '__'), not {'/'.join(RESERVED)}")
    gen, pattern = entry.get("generate"), entry.get("meshes")
    if (gen is None) == (pattern is None):
        raise ConfigError(key, "give exactly one of 'meshes' (a glob of your files) or 'generate' (synthetic shapes)")
    n, bad = {}, {}  # shape -> vertex count; shape -> message of an unusable mesh
    if gen is not None:
        gen = dict(gen)
        gen.setdefault("seed", 0)
        gen.setdefault("n_poses", 4)
        gen.setdefault("n_remeshed", 1)
        from . import synthetic

        low = getattr(synthetic, "MIN_RESOLUTION", 0)
        if gen.get("resolution", low) < low:
            raise ConfigError(f"{key}.generate.resolution", f"must be at least {low} vertices, got {gen['resolution']}")
        names = synthetic_names(gen["n_poses"], gen["n_remeshed"])
        meshes = {s: PATHS["mesh"].format(dataset=name, shape=s) for s in names}
        corr = entry.get("correspondence", "vts")
        if corr not in ("vts", "none"):
            raise ConfigError(f"{key}.correspondence", "a synthetic dataset corresponds by its .vts files: use vts or none")
        kind = "synthetic"
    else:
        files = sorted(glob.glob(os.path.expanduser(str(pattern))))
        files = [f for f in files if os.path.isfile(f)]
        if not files:
            raise ConfigError(f"{key}.meshes", f"glob {pattern!r} matches no file")
        meshes = {}
        for f in files:
            stem = os.path.splitext(os.path.basename(f))[0]
            if stem in meshes:
                raise ConfigError(f"{key}.meshes", f"two meshes named {stem!r}: {meshes[stem]} and {f}")
            if not NAME_RE.match(stem) or "__" in stem:
                raise ConfigError(f"{key}.meshes", f"mesh name {stem!r} ({f}) must be letters, digits, '_', '.', '+', '-' without '__'")
            meshes[stem] = f
        if "correspondence" not in entry:
            raise ConfigError(f"{key}.correspondence", f"missing; choose one of {', '.join(CORRESPONDENCES)}")
        corr = entry["correspondence"]
        kind = "user"
        if cache is not None:
            for s, f in meshes.items():
                try:
                    n[s] = cache.vertex_count(f)
                except InputError as exc:  # names the file and the problem
                    if not collect:
                        raise
                    bad[s] = str(exc)
    if corr not in CORRESPONDENCES:
        raise ConfigError(f"{key}.correspondence", f"unknown {corr!r}; choose one of {', '.join(CORRESPONDENCES)}")
    shapes = sorted(meshes)
    if len(shapes) < 2:
        raise ConfigError(key, f"needs at least two shapes to match, found {len(shapes)}")
    pairs = _pairs(f"{key}.pairs", entry.get("pairs", "all"), shapes)
    ds = Dataset(name, kind, meshes, corr, pairs, [], entry.get("landmarks"), generate=gen or {}, n=n, up=entry.get("up", "auto"),
                 bad=bad)
    if corr == "identity" and n:
        counts = {c for c in n.values() if c is not None}
        if len(counts) > 1:
            raise ConfigError(f"{key}.correspondence", f"identity needs equal vertex counts, found {sorted(counts)}")
    rows = None  # corresponded points per pair, when known: the landmarks index them
    if corr == "vts" and kind == "user":
        for s in shapes:
            if not os.path.isfile(ds.vts(s)):
                raise ConfigError(f"{key}.correspondence", f"vts: missing {ds.vts(s)} beside {meshes[s]}")
        if cache is not None:
            rows = _check_vts(f"{key}.correspondence", ds)
    if corr == "map":
        ds.maps = _maps(f"{key}.maps", entry.get("maps"), pairs)
        if cache is not None:
            _check_maps(f"{key}.maps", ds)
    elif entry.get("maps") is not None:
        raise ConfigError(f"{key}.maps", "only used with correspondence: map")
    if corr == "identity" and n:
        rows = min(n.values())
    _check_landmarks(f"{key}.landmarks", ds, rows)
    ds.methods = list(entry.get("methods", methods))
    for m in ds.methods:
        if m not in registry.method_names():
            raise ConfigError(f"{key}.methods", f"unknown method {m!r}; choose from {', '.join(registry.method_names())}")
    skipped = [m for m in ds.methods if registry.method(m).needs_gt] if corr == "none" else []
    if skipped:
        ds.methods = [m for m in ds.methods if m not in skipped]
        ds.notes.append(f"{_labels(skipped)} skipped: no ground-truth correspondence (correspondence: none); no errors are computed")
    skipped = [m for m in ds.methods if registry.method(m).needs_descriptors] if ds.landmarks is None else []
    if skipped:  # the workflow's NO17 descriptors need landmarks
        ds.methods = [m for m in ds.methods if m not in skipped]
        ds.notes.append(f"{_labels(skipped)} skipped: no landmarks given")
    if not ds.methods:
        ds.notes.append("no matching method left: only bases and their metrics are computed")
    return ds


def _labels(methods):
    return " and ".join(registry.method(m).label for m in methods)


def _pairs(key, spec, shapes):
    ordered = [(a, b) for a, b in itertools.permutations(shapes, 2)]
    if spec == "all":
        return ordered
    if isinstance(spec, dict):
        if set(spec) - {"random", "seed"} or "random" not in spec:
            raise ConfigError(key, "a random selection is {random: N, seed: S}")
        import numpy as np

        count = int(spec["random"])
        if not 1 <= count <= len(ordered):
            raise ConfigError(key, f"random: {count} must be between 1 and the {len(ordered)} ordered pairs")
        idx = np.random.default_rng(int(spec.get("seed", 0))).choice(len(ordered), size=count, replace=False)
        return [ordered[i] for i in sorted(idx)]
    if isinstance(spec, (list, tuple)):
        out = []
        for p in spec:
            if not isinstance(p, (list, tuple)) or len(p) != 2:
                raise ConfigError(key, f"each pair is [source, target], got {p!r}")
            a, b = str(p[0]), str(p[1])
            for s in (a, b):
                if s not in shapes:
                    raise ConfigError(key, f"unknown shape {s!r}; shapes are {', '.join(shapes[:8])}{'...' if len(shapes) > 8 else ''}")
            if a == b:
                raise ConfigError(key, f"a pair needs two different shapes, got [{a}, {b}]")
            if (a, b) not in out:
                out.append((a, b))
        if not out:
            raise ConfigError(key, "empty list of pairs")
        return out
    raise ConfigError(key, f"use all, a list of [source, target], or {{random: N, seed: S}}; got {spec!r}")


def _maps(key, pattern, pairs):
    if not pattern:
        raise ConfigError(key, "correspondence: map needs a 'maps' file pattern such as /data/{source}_to_{target}.txt")
    pattern = os.path.expanduser(str(pattern))
    templated = "{source}" in pattern or "{target}" in pattern
    if not templated and len(pairs) > 1:
        raise ConfigError(key, f"a single map file serves one pair, but {len(pairs)} pairs are selected; use {{source}} and {{target}} in the pattern or list the pair")
    out = {}
    for a, b in pairs:
        try:
            path = pattern.format(source=a, target=b) if templated else pattern
        except (KeyError, IndexError, ValueError):
            raise ConfigError(key, f"bad pattern {pattern!r}: only {{source}} and {{target}} may be used") from None
        if not os.path.isfile(path):
            raise ConfigError(key, f"no map file {path} for the pair ({a}, {b})")
        out[(a, b)] = path
    return out


def _check_landmarks(key, ds, rows=None):
    """Landmarks against the correspondence: vertex ids (identity, none: every shape; map: every
    pair's target) within the mesh, ``.vts`` rows below ``rows``, ``{fps: N}`` with N at most
    the corresponded points (``rows``, or each map pair's target vertex count)."""
    lm = ds.landmarks
    if lm is None:
        return
    if isinstance(lm, dict) and "fps" in lm:
        if set(lm) != {"fps"} or isinstance(lm["fps"], bool) or not isinstance(lm["fps"], int) or lm["fps"] < 1:
            raise ConfigError(key, "a farthest-point selection is {fps: N} with N >= 1")
        if ds.correspondence == "none":
            raise ConfigError(key, "{fps: N} picks corresponding points: it needs a correspondence (not none)")
        counts = [rows] if rows is not None else [ds.n[t] for _, t in ds.pairs if t in ds.n] if ds.correspondence == "map" else []
        if counts and lm["fps"] > min(counts):
            raise ConfigError(key, f"fps: {lm['fps']} exceeds the {min(counts)} corresponded points")
        return
    if isinstance(lm, dict):
        if ds.correspondence != "none":
            raise ConfigError(key, "per-shape landmarks are for correspondence: none; otherwise give one list")
        missing = [s for s in ds.shapes if s not in lm]
        if missing:
            raise ConfigError(key, f"no landmarks for shape(s) {', '.join(missing[:5])}")
        lists = {s: _landmark_list(f"{key}.{s}", lm[s]) for s in ds.shapes}
        if len({len(v) for v in lists.values()}) > 1:
            raise ConfigError(key, "every shape needs the same number of landmarks")
        ds.landmarks = lists
        values = [(s, v) for s, v in lists.items()]
    else:
        ds.landmarks = _landmark_list(key, lm)
        values = [(s, ds.landmarks) for s in ds.shapes] if ds.correspondence in ("identity", "none") else []
        if ds.correspondence == "map":
            values = [(t, ds.landmarks) for t in sorted({t for _, t in ds.pairs})]
        if ds.correspondence == "vts" and rows is not None and max(ds.landmarks) >= rows:
            raise ConfigError(key, f"vts row {max(ds.landmarks)} out of range: the .vts files have {rows} rows (0-based rows 0..{rows - 1})")
    for s, v in values:
        n = ds.n.get(s)
        if n is not None and max(v) >= n:
            raise ConfigError(key, f"vertex id {max(v)} out of range for {ds.meshes[s]} ({n} vertices)")


def _check_vts(key, ds):
    """Read every ``.vts`` file of a user dataset: integers, 1-based ids within the mesh, the
    same row count in every file. Returns that row count."""
    from .correspondence import read_vts

    rows = {}
    for s in ds.shapes:
        try:
            rows[s] = len(read_vts(ds.vts(s), ds.n.get(s)))
        except InputError as exc:  # names the .vts file and the problem
            raise ConfigError(key, str(exc)) from None
    counts = sorted(set(rows.values()))
    if len(counts) > 1:
        a = min(rows, key=lambda s: (rows[s] != counts[-1], s))
        b = min(rows, key=lambda s: (rows[s] == counts[-1], s))
        raise ConfigError(key, f"{ds.vts(b)} has {rows[b]} rows but {ds.vts(a)} has {rows[a]}: .vts files must list the same template points")
    return counts[0]


def _check_maps(key, ds):
    """Read every map file of a user dataset: one 0-based source id per target vertex."""
    from .correspondence import read_map

    for (a, b), path in ds.maps.items():
        try:
            read_map(path, ds.n.get(a), ds.n.get(b))
        except InputError as exc:  # names the map file and the problem
            raise ConfigError(key, f"{exc} (source {a}, target {b})") from None


def _landmark_list(key, value):
    if not isinstance(value, (list, tuple)) or not value:
        raise ConfigError(key, f"must be a non-empty list of vertex ids, got {value!r}")
    out = []
    for v in value:
        if isinstance(v, bool) or not isinstance(v, int) or v < 0:
            raise ConfigError(key, f"must hold 0-based non-negative integers, got {v!r}")
        out.append(int(v))
    return out


MESH_CHECKS = 3  # version of the mesh checks: a cached verdict from other checks is not reused


class _MeshCache:
    """What loading each mesh gave (its vertex count and the text of its
    :class:`~pcgau.errors.MeshWarning`, or the one-line message of its error), keyed by
    path, size, modification time and :data:`MESH_CHECKS`. ``warnings`` maps each mesh
    accepted with a warning, from the file or the cache, to that warning's text."""

    def __init__(self, path):
        self.path = os.fspath(path) if path else None
        self.data = {}
        self.dirty = False
        self.warnings = {}
        if path and os.path.isfile(path):
            try:
                with open(path) as fh:
                    self.data = json.load(fh)
            except (OSError, ValueError):
                self.data = {}

    def vertex_count(self, mesh):
        st = os.stat(mesh)
        key = os.path.abspath(mesh)
        rec = self.data.get(key)
        if rec and (rec.get("size"), rec.get("mtime_ns"), rec.get("checks")) == (st.st_size, st.st_mtime_ns, MESH_CHECKS):
            if "error" in rec:
                raise InputError(mesh, rec["error"])
            if rec.get("warning"):
                self.warnings[mesh] = rec["warning"]
            return rec["n"]
        from .mesh import check_connected, load_mesh, validate_mesh

        rec = {"size": st.st_size, "mtime_ns": st.st_mtime_ns, "checks": MESH_CHECKS}
        try:
            V, F = load_mesh(mesh, check=False)  # InputError names the file and the problem
            warning = validate_mesh(V, F, mesh, warn=False)  # the plan prints it (make_plan)
            check_connected(V, F, mesh)
        except InputError as exc:
            self.data[key] = dict(rec, error=exc.problem)
            self.dirty = True
            raise InputError(mesh, exc.problem) from None
        self.data[key] = dict(rec, n=int(V.shape[0]), **({"warning": warning} if warning else {}))
        self.dirty = True
        if warning:
            self.warnings[mesh] = warning
        return int(V.shape[0])

    def save(self):
        if not (self.path and self.dirty):
            return
        try:
            os.makedirs(os.path.dirname(os.path.abspath(self.path)), exist_ok=True)
            tmp = self.path + ".tmp"
            with open(tmp, "w") as fh:
                json.dump(self.data, fh)
            os.replace(tmp, self.path)
        except OSError:
            pass


def resources_mb(stage, n=None, q=registry.DEFAULTS["q"], k=200, max_full=12000):
    """A memory estimate (MB) for one job of ``stage`` on a mesh of ``n`` vertices.

    ``q`` Gaussians, ``k`` atoms (or LB eigenpairs), evaluation matrices kept in full up to
    ``max_full`` vertices. Generous by design: Python with numpy, scipy and h5py takes about
    300 MB before any data. Used as the rules' ``mem_mb`` so that a cluster executor (SLURM,
    Kubernetes) can place the jobs; an unknown ``n`` is taken as 20000.
    """
    n = int(n or 20000)
    full = n <= max_full
    MB = 1e-6 * 8  # one float64 in MB
    est = {
        "synthetic": 100,
        "shape": 60 * n * MB,
        "fps": 10 * n * MB,
        "geodesics": 1.5 * n * q * MB,  # the (n, q) float32 matrix, its shared-memory copy
        "descriptors": 8 * n * k * MB + 6 * n * 20 * k * MB,
        # the bases and ZoomOut's products; NO17's (k^2, k^2) operator (formed up to k = 80)
        "fmap": 6 * n * k * MB + (k * k) ** 2 * MB * (k <= 80),
        "evalgeo": (1.5 * n * n * 4e-6) if full else 20 * n * MB,  # float32 matrix + shm copy
        "metrics": (n * n * 4e-6 + 6 * 512 * n * MB) if full else 40 * 512 * n * MB,
        "figure": 40 * n * MB,
    }
    # map, then AGE: the full matrix, or exact bounded searches in ~200 MB blocks
    est["pair"] = est["fmap"] + ((n * n * 4e-6) if full else 200 + 10 * n * MB)
    # a basis job: the basis's own memory model (pcgau.registry.Basis.memory)
    est = registry.basis(stage).memory_mb(n, k, q=q) if stage in registry.basis_names() else est[stage]
    return int(min(300 + est, 512000))


def schema_error_line(text):
    """One line from Snakemake's schema-validation error: ``<key>: <problem>``.

    ``text`` is the message of the WorkflowError raised by ``snakemake.utils.validate``, which
    holds the jsonschema message (``ValidationError: ...``) and the instance path
    (``On instance['a']['b']:``) among a dump of the schema.
    """
    message = next((ln.split(":", 1)[1].strip() for ln in text.splitlines() if ln.startswith("ValidationError:")), None)
    where = next((ln for ln in text.splitlines() if ln.startswith("On instance")), "")
    keys = re.findall(r"\[(?:'([^']*)'|(\d+))\]", where)
    key = ".".join(a or b for a, b in keys) or "(top level)"
    if message is None:
        message = " ".join(text.split())[:300]
    hint = SCHEMA_HINTS.get(key.split(".")[-1]) if "is not valid under any of the given schemas" in message else None
    return f"config {key}: {message}" + (f"; {hint}" if hint else "")


SCHEMA_HINTS = {
    "pairs": "use all, a list of [source, target], or {random: N, seed: S}",
    "landmarks": "use a list of vertex ids (or .vts rows), {fps: N}, or (correspondence: none) one list per shape",
}
