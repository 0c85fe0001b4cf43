"""The registry: the bases, matching methods, metrics and figures this package knows, by name.

Only the mechanism lives here (the entries' types, registration, lookup and plug-in loading);
every built-in entry is registered beside its own code (:data:`BUILTINS`), and the command
line's options, the workflow config's schema, the plan's slugs and wildcards, the tables'
columns and the figures' files are derived from the entries. A new basis is one function and
one :func:`register` call::

    def random_basis(shape, k, seed=0):          # (n, k) atoms, A-orthonormal
        ...

    register(Basis("rand", "random", "tab:green", random_basis,
                   params=(Param("seed", 0, "random seed", ("bases", "rand", "seed")),)))

Plug-ins: the modules (or ``.py`` files) named in the environment variable ``PCGAU_PLUGINS``
(separated by ``,``) are imported, after the built-in entries, the first time the registry is
read, so that what they register is known to every process of a run: the command line, the
Snakefile and each workflow job (which inherit the environment)::

    PCGAU_PLUGINS=my_bases.py snakemake -c2 --config 'bases={my_basis: {}}'

This module imports nothing of the package but :mod:`pcgau.defaults` and :mod:`pcgau.errors`:
the entries import it, never the other way round (the built-in modules are loaded by name).
"""

import contextlib
import importlib
import importlib.util
import os
import re
import sys
from collections.abc import Callable
from dataclasses import dataclass, field

from .defaults import DEFAULTS, LB, PLUGINS_ENV, UPSAMPLE
from .errors import InputError, check_positive_int
from .params import Param, fmt_number, positive_finite, positive_int

__all__ = [
    "BUILTINS", "DEFAULTS", "LB", "PLUGINS_ENV", "UPSAMPLE", "Basis", "Built", "Figure", "Method", "Metric", "Param",
    "basis", "basis_names", "bases", "entries", "figure", "figures", "fmt_number", "load_plugins", "method",
    "method_names", "methods", "metric", "metrics", "param_names", "positive_finite", "positive_int", "register",
    "registered", "unregister",
]  # fmt: skip

BUILTINS = (
    "pcgau.bases.pcgau",
    "pcgau.bases.lb",
    "pcgau.bases.variants",
    "pcgau.bases.auto",
    "pcgau.matching.methods",
    "pcgau.matching.zoomout",
    "pcgau.matching.partial",
    "pcgau.evaluation.shape_metrics",
    "pcgau.evaluation.pair_metrics",
    "pcgau.figures.transfer",
    "pcgau.figures.atoms",
    "pcgau.figures.dirichlet",
    "pcgau.figures.spatial",
    "pcgau.figures.locality",
    "pcgau.figures.cut",
)
"""The modules that register the built-in entries, imported by name on the first lookup. Their
order is the entries' order (the command line's choices, the tables' columns, the report's
figures) whichever of them was imported first; plug-ins follow, in registration order."""


@dataclass(frozen=True)
class Built:
    """What a basis build returns: the atoms and the datasets stored beside them.

    atoms : (n, k) float64, orthonormal in the shape's mass
    extras : ``{name: array or number}``, e.g. LB's eigenvalues ``evals``, the ``sigma`` that
        ``pcgau_auto`` chose (written into the basis artifact by the command line and the workflow)
    """

    atoms: object
    extras: dict = field(default_factory=dict)


def _built(value):
    return value if isinstance(value, Built) else Built(value)


@dataclass(frozen=True)
class Basis:
    """A functional basis.

    compute : ``(shape, k, **params) -> Phi (n, k)`` or :class:`Built`, orthonormal in
        ``shape.mass``, on a :class:`pcgau.geometry.shape.Shape`; may also take ``workers=``
    params : its :class:`Param` besides k; those with a ``config`` key name its files (the slug,
        :meth:`file_slug`, with the parser :meth:`from_slug` and the regex :meth:`wildcard`)
    check : ``(shape, k, path, **params)``: raise :class:`InputError` before a long computation
        when the parameters do not fit the mesh ``path`` (default: k below the vertex count)
    memory : ``(n, k, **params) -> MB`` a job needs beyond the Python process (default 30 n k float64)
    needs_lb : it uses the LB eigenpairs (``shape.lb``); the workflow fills them from the LB file
    needs_geodesics : its atoms come from the geodesic distances of every vertex to ``q``
        farthest-point centres (a parameter ``q``); the workflow computes those once per mesh
        and q and calls ``from_geodesics``
    from_geodesics : ``(shape, D (n, q), centers (q,), k, **params) -> Phi or Built``
    summary : the parameters shown in the command line's progress and JSON output
    k_limit : ``params -> (largest k, why)`` when the parameters bound the number of atoms
    n_limit : ``(k, params) -> (name, value)``: a mesh needs more than ``value`` vertices, a
        bound set by the parameter ``name`` (default ``("k", k)``)
    threads : the threads a workflow job of this basis uses
    """

    name: str
    label: str
    color: str
    compute: Callable
    params: tuple = ()
    check: Callable = None
    memory: Callable = None
    needs_geodesics: bool = False
    needs_lb: bool = False
    from_geodesics: Callable = None
    summary: tuple = ()
    k_limit: Callable = None
    n_limit: Callable = None
    threads: int = 1

    @property
    def defaults(self):
        return {p.name: p.default for p in self.params}

    @property
    def grid_params(self):
        """The parameters the workflow config sets (``bases.<name>.<param>``), in order."""
        return tuple(p for p in self.params if p.config)

    def build(self, shape, k, workers=None, **params):
        """:class:`Built` of ``compute`` (``workers`` passed when it takes them)."""
        if workers is not None and "workers" in _keywords(self.compute):
            params["workers"] = workers
        return _built(self.compute(shape, k, **params))

    def build_from_geodesics(self, shape, D, centers, k, **params):
        return _built(self.from_geodesics(shape, D, centers, k, **params))

    def file_slug(self, params=None):
        """The file-name slug of this basis with ``params`` (defaults filled in): its name, then
        each config parameter's slug text and value (``pcgau_q1000_s0.05_n1``)."""
        values = dict(self.defaults, **(params or {}))
        return self.name + "".join(p.slug_text(values[p.name]) for p in self.grid_params)

    def wildcard(self):
        """The regex of this basis's slugs (a workflow wildcard constraint)."""
        return re.escape(self.name) + "".join(p.slug_regex() for p in self.grid_params)

    def from_slug(self, slug):
        """The params dict of ``slug`` if it is one of this basis's slugs, else None."""
        m = re.fullmatch(
            re.escape(self.name) + "".join(p.slug_regex(group=True) for p in self.grid_params),
            slug,
        )
        return None if m is None else {p.name: p.from_text(t) for p, t in zip(self.grid_params, m.groups())}

    def validate(self, shape, k, path, **params):
        if self.check:
            return self.check(shape, k, path, **params)
        check_positive_int("k", k, shape.n - 1, f"the number of vertices of {path} minus one")

    def memory_mb(self, n, k, **params):
        return self.memory(n, k, **params) if self.memory else 30 * n * k * 8e-6

    def vertex_bound(self, k, params):
        """``(name, value)``: a mesh needs more than ``value`` vertices (see ``n_limit``)."""
        return self.n_limit(k, params) if self.n_limit else ("k", k)


@dataclass(frozen=True)
class Method:
    """A way of estimating the functional map C and the point-wise map of a pair.

    run : ``(M, N, Phi_M, Phi_N, k, corr, landmarks, descriptors, alt, **params) -> C, p2p``
        (see :func:`pcgau.pipeline.match`; a method ignores the inputs it does not use)
    params : its :class:`Param`; each ``config`` key (``("zoomout", "k0")``) is a key of the
        workflow config, each name a keyword of ``run`` and an option of ``pcgau match``
    needs_gt : needs the ground-truth correspondence
    needs_descriptors : needs NO17's descriptors (so ``n_lb`` LB eigenpairs and, in the
        workflow, landmarks)
    run_sizes : optional ``(M, N, Phi_M, Phi_N, ks, corr, ...) -> [(C, p2p) per k]``, the maps
        of ``run`` at several k from shared work; without it each k is a call of ``run``
    """

    name: str
    label: str
    run: Callable
    params: tuple = ()
    needs_gt: bool = False
    needs_descriptors: bool = False
    run_sizes: Callable = None

    @property
    def defaults(self):
        return {p.name: p.default for p in self.params}

    def param(self, name):
        return next(p for p in self.params if p.name == name)


@dataclass(frozen=True)
class Metric:
    """A metric of a basis on one shape (``scope="shape"``: the workflow's ``shape_metrics`` job,
    ``shapes.csv``, and Table 1 for ``table1`` columns) or of a map between a pair
    (``scope="pair"``: the ``pair`` job, ``pairs.csv``).

    compute : shape: ``(ctx, ks, **params) -> [(arrays, values) per k]``, ``ctx`` a
        :class:`pcgau.evaluation.shape_metrics.ShapeContext` (the shape, the atoms, the evaluation
        geodesics); pair: ``(ctx, **params) -> (arrays, values)``, ``ctx`` a
        :class:`pcgau.evaluation.pair_metrics.PairContext` (the shapes, the map, the ground
        truth, the evaluation geodesics). ``arrays`` are datasets of the artifact (per vertex,
        atom or corresponded point), ``values`` one number per column
    columns : the table columns of ``values``, in order
    caption : what the columns are, one clause of the table's description
    params : its :class:`Param` (``config`` keys under ``metrics:``)
    table1 : the columns that Table 1 averages per dataset and basis
    """

    name: str
    compute: Callable
    columns: tuple
    caption: str
    params: tuple = ()
    scope: str = "shape"
    table1: tuple = ()

    @property
    def defaults(self):
        return {p.name: p.default for p in self.params}


@dataclass(frozen=True)
class Figure:
    """A figure of the workflow's report, drawn per dataset by the ``fig_dataset`` job.

    title : its name in the report (what its caption calls it)
    inputs : ``(plan, dataset) -> {name: path or [paths]}``, the artifacts it reads (through the
        plan's public paths: ``plan.basis_file``, ``plan.shape_metric_files``, ...)
    draw : ``(inputs, paths, fig) -> None``: ``inputs`` the named files, ``paths`` the files to
        write (the PNG first, then its other formats), ``fig`` the dataset's figure parameters
    caption : path of its ``.rst`` caption (Snakemake report syntax)
    per_pair : drawn once per pair of ``figures.pairs`` (Figure 1); ``inputs`` then takes
        ``(plan, dataset, pair)``
    """

    name: str
    title: str
    inputs: Callable
    draw: Callable
    caption: str
    per_pair: bool = False


_KINDS = {Basis: "basis", Method: "method", Metric: "metric", Figure: "figure"}
_TABLES = {kind: {} for kind in _KINDS.values()}
_ORDER = {}  # (kind, name) -> (index of the registering module in BUILTINS, or after them; registration count)
_LOADED = {"done": False}


def _keywords(fn):
    import inspect

    return inspect.signature(fn).parameters


def load_plugins():
    """Import the built-in entries' modules, then those named in ``PCGAU_PLUGINS`` (once per
    process); a plug-in that fails to import is an :class:`InputError` naming it."""
    if _LOADED["done"]:
        return
    _LOADED["done"] = True  # before importing: an entry's module may read the registry
    for module in BUILTINS:
        importlib.import_module(module)
    for entry in filter(None, (e.strip() for e in os.environ.get(PLUGINS_ENV, "").split(","))):
        try:
            _import_plugin(entry)
        except Exception as exc:  # any failure of the plug-in's own code, said on one line
            raise InputError(PLUGINS_ENV, f"cannot import {entry}: {type(exc).__name__}: {exc}") from None


def _import_plugin(entry):
    if not entry.endswith(".py"):
        importlib.import_module(entry)
        return
    name = "pcgau_plugin_" + re.sub(r"\W", "_", os.path.splitext(os.path.basename(entry))[0])
    spec = importlib.util.spec_from_file_location(name, entry)
    if spec is None or not os.path.isfile(entry):
        raise ImportError("no such file")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)


def register(entry):
    """Add a :class:`Basis`, :class:`Method`, :class:`Metric` or :class:`Figure` (its name must be
    new among its kind); returns it."""
    kind = _KINDS[type(entry)]
    table = _TABLES[kind]
    if not re.fullmatch(r"[a-z][a-z0-9_]*", entry.name) or entry.name in table:
        raise ValueError(f"{kind} name {entry.name!r} must be new, lower-case letters, digits and '_'")
    module = sys._getframe(1).f_globals.get("__name__")
    rank = BUILTINS.index(module) if module in BUILTINS else len(BUILTINS)
    _ORDER[(kind, entry.name)] = (rank, len(_ORDER))
    table[entry.name] = entry
    return entry


def unregister(entry):
    """Remove an entry (or the basis or method of that name)."""
    if isinstance(entry, str):
        kind = "basis" if entry in _TABLES["basis"] else "method"
        _TABLES[kind].pop(entry)
    else:
        kind = _KINDS[type(entry)]
        _TABLES[kind].pop(entry.name)
    _ORDER.pop((kind, entry if isinstance(entry, str) else entry.name))


@contextlib.contextmanager
def registered(entry):
    """Register an entry for the duration of a ``with`` block."""
    register(entry)
    try:
        yield entry
    finally:
        unregister(entry)


def entries(kind):
    """Every registered entry of ``kind`` (``basis``, ``method``, ``metric``, ``figure``), in order:
    the built-in ones in the order of :data:`BUILTINS`, then the plug-ins'."""
    load_plugins()
    return tuple(sorted(_TABLES[kind].values(), key=lambda e: _ORDER[(kind, e.name)]))


def _get(kind, name):
    load_plugins()
    table = _TABLES[kind]
    if name not in table:
        raise InputError(kind, f"unknown {kind} {name!r}; choose one of {', '.join(e.name for e in entries(kind))}")
    return table[name]


def basis(name):
    """The :class:`Basis` ``name``; an unknown name is an :class:`InputError`."""
    return _get("basis", name)


def method(name):
    """The :class:`Method` ``name``; an unknown name is an :class:`InputError`."""
    return _get("method", name)


def metric(name):
    return _get("metric", name)


def figure(name):
    return _get("figure", name)


def bases():
    return entries("basis")


def methods():
    return entries("method")


def metrics(scope="shape"):
    return tuple(m for m in entries("metric") if m.scope == scope)


def figures():
    return entries("figure")


def basis_names():
    return tuple(b.name for b in bases())


def method_names():
    return tuple(m.name for m in methods())


def param_names():
    """Every parameter name declared by a registered basis."""
    return {p.name for b in bases() for p in b.params}
