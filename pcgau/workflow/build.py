"""Building the workflow's plan: :func:`make_plan` expands the (schema-validated) config into a
:class:`~pcgau.workflow.plan.Plan`, checking what a schema cannot: the bases' grids and their
limits on k, the methods and their parameters (:func:`config_values`, from the registry), each
dataset (:mod:`pcgau.workflow.datasets`) and every mesh against the vertices the run needs of
it. A problem is a :class:`~pcgau.workflow.config.ConfigError` of one line.
"""

import sys

from .. import registry
from ..defaults import DEFAULTS
from ..errors import NOTE_PREFIX, InputError
from ..geometry.geodesics import check_method
from .config import ConfigError, positive_ints, unique
from .datasets import parse_dataset, usable_pairs
from .meshcache import MeshCache
from .plan import Plan
from .settings import basis_grids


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
        way. The workflow's jobs load such a mesh without repeating the warning. A mesh file
        without faces gets ``pcgau note: <file>: no faces; read as a point cloud`` instead
        (``Plan.mesh_notes``).

    Raises :class:`ConfigError` (one line) on the first problem found; bad correspondences
    and parameters always raise.
    """
    if bad_meshes not in ("raise", "collect"):
        raise ValueError(f"bad_meshes must be 'raise' or 'collect', got {bad_meshes!r}")
    collect = bad_meshes == "collect"
    ks = positive_ints("k", config.get("k", DEFAULTS["k"]))
    reference, grids = _bases(config, ks)
    methods = _methods(config)
    plan = _parameters(config, grids, reference, ks)
    _add_datasets(plan, config, methods, MeshCache(cache_file) if check_meshes else None, collect, warn)
    grows = [m for ds in plan.datasets.values() for m in ds.methods if "k0" in registry.method(m).defaults]
    if grows and plan.k0 > min(ks):
        raise ConfigError("zoomout.k0", f"k0={plan.k0} exceeds k={min(ks)}: ZoomOut grows the map from k0 to k")
    _check_vertex_counts(plan, collect)
    return plan


def _bases(config, ks):
    """The reference basis and the grids of the run's bases (the reference always among
    them), each setting's limit on k checked."""
    reference = config.get("reference", DEFAULTS["reference"])
    bases = dict(config.get("bases") or {DEFAULTS["basis"]: {}})
    if bases.get(reference) is False:
        raise ConfigError("reference", f"the reference basis {reference!r} is left out (bases.{reference}: false)")
    bases.setdefault(reference, {})  # relative errors need the reference: run with its defaults when not listed
    grids = basis_grids(bases)
    for st in (st for grid in grids.values() for st in grid):
        limit = st.spec.k_limit(st.params) if st.spec.k_limit else None
        if limit is not None and max(ks) > limit[0]:
            raise ConfigError("k", f"k={max(ks)} exceeds {limit[1]}")
    return reference, grids


def _methods(config):
    """The matching methods of the run (by default ``DEFAULTS["methods"]``, as config/config.yaml)."""
    known = registry.method_names()
    methods = list(config.get("methods", DEFAULTS["methods"]))
    for m in methods:
        if m not in known:
            raise ConfigError("methods", f"unknown method {m!r}; choose from {', '.join(known)}")
    return methods


def _parameters(config, grids, reference, ks):
    """A :class:`Plan` without datasets: the bases and the parameters of the other stages."""
    ev = config.get("evaluation") or {}
    return Plan(
        datasets={},
        bases=grids,
        reference_basis=reference,
        ks=unique(ks),
        values=config_values(config),
        full_geodesics_max_n=int(ev.get("full_geodesics_max_n", DEFAULTS["full_geodesics_max_n"])),
        evaluation_geodesics=_evaluation_geodesics(ev),
        figures=dict(config.get("figures") or {}),
    )


def _evaluation_geodesics(ev):
    """``evaluation.geodesics``, checked: edges (the default, the paper's), heat or exact."""
    try:
        return check_method(ev.get("geodesics", DEFAULTS["evaluation_geodesics"]), "config evaluation.geodesics")
    except InputError as exc:
        raise ConfigError("evaluation.geodesics", exc.problem) from None


def config_values(config):
    """``{(section, key): value}`` of every parameter of a registered method or metric that has a
    config key (``zoomout.k0``, ``no17.icp``, ``metrics.s``; a plug-in's own), each checked by its Param."""
    values = {}
    for m in registry.methods() + registry.metrics("shape") + registry.metrics("pair"):
        for p in m.params:
            if p.config and p.config not in values:
                section, key = p.config
                raw = (config.get(section) or {}).get(key, p.default)
                try:
                    values[p.config] = p.parse(raw, f"config {section}.{key}")
                except InputError as exc:
                    raise ConfigError(f"{section}.{key}", exc.problem) from None
    return values


def _add_datasets(plan, config, methods, cache, collect, warn):
    """The enabled datasets of ``config``, their meshes loaded through ``cache`` (None: not
    loaded); one warning line per mesh accepted with a MeshWarning."""
    for name, entry in (config.get("datasets") or {}).items():
        entry = entry or {}
        if entry.get("enabled", True):
            plan.datasets[name] = parse_dataset(name, entry, methods, cache, collect)
    if cache is not None:
        cache.save()
        plan.mesh_warnings = [f"{mesh}: {text}" for mesh, text in cache.warnings.items()]
        plan.mesh_notes = [f"{mesh}: {text}" for mesh, text in cache.notes.items()]
        for line in plan.mesh_notes if warn else ():
            print(f"{NOTE_PREFIX}{line}", file=sys.stderr, flush=True)
        for line in plan.mesh_warnings if warn else ():
            print(f"pcgau warning: {line}", file=sys.stderr, flush=True)
    if not plan.datasets:
        raise ConfigError("datasets", "no dataset enabled")


def _check_vertex_counts(plan, collect):
    """Every mesh against the vertices the run needs of it (each setting's bound, the LB
    eigenpairs): a mesh with too few raises, or under ``collect`` is left out."""
    bounds = []  # (vertices needed, config key, "name=value") of each setting, the largest first
    for st in plan.settings():
        name, value = st.spec.vertex_bound(plan.kmax, st.params)
        bounds.append((value, "k" if name == "k" else f"bases.{st.basis}.{name}", f"{name}={value}"))
    bounds.sort(key=lambda b: -b[0])
    for ds in list(plan.datasets.values()):
        for shape in ds.n:
            n, error = ds.used(shape), None
            over = [b for b in bounds if n is not None and n <= b[0]]
            if over:
                error = ConfigError(
                    over[0][1], f"{over[0][2]} is not below the {n} vertices of {ds.meshes[shape]} (dataset {ds.name})"
                )
            elif n is not None and n <= plan.lb_k(ds.name):
                error = ConfigError(
                    "k", f"{plan.lb_k(ds.name)} LB eigenpairs need more than the {n} vertices of {ds.meshes[shape]}"
                )
            if error is not None and not collect:
                raise error
            if error is not None:
                ds.bad.setdefault(shape, str(error))
        if ds.bad:
            _leave_out_bad_meshes(plan, ds)


def _leave_out_bad_meshes(plan, ds):
    """Move the unusable meshes of ``ds`` to ``plan.bad_meshes``, with their pairs; drop the
    dataset when fewer than two shapes or no pair remain. Notes say what was left out."""
    for shape, message in sorted(ds.bad.items()):
        plan.bad_meshes[(ds.name, shape)] = (ds.meshes[shape], message)
        ds.notes.append(f"shape {shape} left out ({message})")
    ds.pairs = usable_pairs(ds)  # a random selection is drawn among the usable shapes
    ds.meshes = {s: f for s, f in ds.meshes.items() if s not in ds.bad}
    ds.n = {s: n for s, n in ds.n.items() if s not in ds.bad}
    ds.dropped = {s: v for s, v in ds.dropped.items() if s not in ds.bad}
    if len(ds.meshes) < 2 or not ds.pairs:
        del plan.datasets[ds.name]
        plan.left_out += [f"{ds.name}: {note}" for note in ds.notes]
        plan.left_out.append(
            f"{ds.name}: dataset left out: {len(ds.bad)} unusable mesh(es) leave "
            f"{len(ds.meshes)} shape(s) and {len(ds.pairs)} pair(s) to match"
        )
