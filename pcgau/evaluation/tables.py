"""The paper's tables from per-pair and per-shape records: plain functions on lists of dicts.

A record is the ``params`` of a metrics artifact: identifying keys (dataset, source/target or
shape, ``basis`` (a name of :mod:`pcgau.registry`), method, k and the basis's parameters, e.g.
PC-GAU's q, sigma, normalize) plus the values (``age``; ``egdc``, ``mgd``, ``dis``, ...). Every
table takes ``bases``, the basis names in column order with the *reference* basis last (the
basis that relative errors are computed against; by default the bases found in the records,
:data:`~pcgau.registry.DEFAULTS` ``reference`` last).

    rows = pair_rows(records)
    write_table(rows, pair_columns(rows), "results/tables/pairs")   # .csv, .md, .html (pcgau.io.tablefiles)

Table 1 and Table 2 have one row per dataset, (method,) k and combination of the bases'
settings, and one column group per basis: ``egdc_<basis>``, ``age_<basis>``, ... The parameter
columns are named by the parameter (``q``, ``sigma``), or ``<basis>_<param>`` when two bases of
the table have a parameter of that name.

Relative error and failed maps (see :func:`relative_error` and :func:`failed_basis`): each pair
matched by a basis and by the reference with the same method and k is compared by
``RE = (AGE_basis - AGE_reference) / AGE_reference``; a map is *failed* when its AGE exceeds
:data:`FAIL_RATIO` times the other's on that pair. Table 2 gives the mean RE (``mre``, the
paper's MRE), its distribution (median, min, max) and the failure counts beside the means;
:func:`failed_rows` names the failed pairs.
"""

import itertools
import statistics
from collections import defaultdict

from .. import registry
from .common import aged, bases_of, basis_spec, mean, param_names, pick, sort_key
from .relative import FAIL_RATIO, relative_error


def shape_metric_columns():
    """The columns of the registered shape metrics (:mod:`pcgau.evaluation.shape_metrics`), in order."""
    return tuple(c for m in registry.metrics("shape") for c in m.columns)


def table1_metrics():
    """The shape-metric columns Table 1 averages (each metric's ``table1``): Dis, EGDC, MGD."""
    return tuple(c for m in registry.metrics("shape") for c in m.table1)


def shapes_caption():
    """The description of the shapes table: each shape metric's caption, in order."""
    return "; ".join(m.caption for m in registry.metrics("shape")) + "."


def param_columns(bases):
    """``[(column, basis, param), ...]``: the parameter columns of Tables 1 and 2, named by the
    parameter, or ``<basis>_<param>`` when two of ``bases`` have a parameter of that name."""
    owned = [(b, p.name) for b in bases for p in (basis_spec(b).grid_params if basis_spec(b) else ())]
    count = defaultdict(int)
    for _, p in owned:
        count[p] += 1
    return [(p if count[p] == 1 else f"{b}_{p}", b, p) for b, p in owned]


def setting_of(row):
    """The file slug of a row's basis setting (``pcgau_q1000_s0.05_n1``, ``lb``): the ``slug`` of
    the artifact, or rebuilt from the basis's parameters."""
    if row.get("slug") or row.get("setting"):
        return row.get("setting") or row["slug"]
    spec = basis_spec(row["basis"])
    if spec is None:
        return row["basis"]
    return spec.file_slug({p.name: row[p.name] for p in spec.grid_params if row.get(p.name) is not None})


def _params_of(row):
    spec = basis_spec(row["basis"])
    return {p.name: row.get(p.name) for p in (spec.grid_params if spec else ())}


def pair_metric_columns():
    """The columns of the registered pair metrics (:mod:`pcgau.evaluation.pair_metrics`): ``age``, ..."""
    return tuple(c for m in registry.metrics("pair") for c in m.columns)


def pairs_caption():
    """What the pair metrics' columns are: each one's caption, in order."""
    return "; ".join(m.caption for m in registry.metrics("pair"))


def pair_columns(bases):
    """Columns of the pairs table for ``bases``."""
    head = ("dataset", "source", "target", "basis", "setting", "method")
    return head + pair_metric_columns() + ("k",) + tuple(param_names(bases))


def shape_columns(bases):
    """Columns of the shapes table for ``bases``."""
    return ("dataset", "shape", "basis", "setting", "k") + tuple(param_names(bases)) + shape_metric_columns()


def _rows(records, columns, keys):
    rows = [pick(dict(r, setting=setting_of(r)), columns) for r in records]
    return sorted(rows, key=lambda r: sort_key(r, keys))


def pair_rows(records, bases=None):
    """One row per dataset, source, target, basis setting, method and k (``age`` may be None
    when the dataset has no ground truth); columns :func:`pair_columns`."""
    bases = bases or bases_of(records)
    return _rows(
        records,
        pair_columns(bases),
        ("dataset", "source", "target", "basis", "method", "k") + tuple(param_names(bases)),
    )


def shape_rows(records, bases=None):
    """One row per dataset, shape, basis setting and k; columns :func:`shape_columns`."""
    bases = bases or bases_of(records)
    return _rows(records, shape_columns(bases), ("dataset", "shape", "basis", "k") + tuple(param_names(bases)))


def per_pair_columns(bases, methods):
    """Columns of the per-pair table: the pair, ``age_<basis>_<method>`` for every basis and method."""
    return ("dataset", "source", "target") + tuple(f"age_{b}_{m}" for b in bases for m in methods) + ("figure1",)


def per_pair_rows(rows, pairs, settings, k, methods=None):
    """One row per pair of ``pairs`` (``[(dataset, source, target, figure or None), ...]``, in
    that order): the AGE of each basis at its setting ``settings`` (basis -> the setting's slug)
    and each method at ``k``, from the rows of :func:`pair_rows` (None where there is none, as
    without ground truth), and the pair's Figure 1 file (``figure1``; None when the pair is not
    drawn). ``methods``: their order (default: the registry's, those found in ``rows``)."""
    found = {r["method"] for r in rows}
    methods = list(methods) if methods is not None else [m for m in registry.method_names() if m in found]
    age = {
        (r["dataset"], r["source"], r["target"], r["basis"], r["method"]): r["age"]
        for r in rows
        if r["k"] == k and r["setting"] == settings.get(r["basis"])
    }
    out = []
    for dataset, source, target, figure in pairs:
        row = {"dataset": dataset, "source": source, "target": target, "figure1": figure}
        row.update({f"age_{b}_{m}": age.get((dataset, source, target, b, m)) for b in settings for m in methods})
        out.append(row)
    return out, per_pair_columns(list(settings), methods)


def _combinations(rows, keys, bases):
    """``[(key values, {basis: setting}, {basis: params})]``: per value of ``keys``, every
    combination of one setting of each of ``bases`` found there (in sorted order); a basis with
    no row there has the setting None (so its columns are empty and no pair or shape counts)."""
    found = defaultdict(lambda: defaultdict(dict))  # key -> basis -> setting -> params
    for r in rows:
        if r["basis"] in bases:
            found[tuple(r[c] for c in keys)][r["basis"]][r["setting"]] = _params_of(r)
    out = []
    for key in sorted(found, key=lambda k: sort_key(dict(zip(keys, k)), keys)):
        per = found[key]
        choices = [
            sorted(per[b], key=lambda st: sort_key(per[b][st], list(per[b][st]))) if b in per else [None] for b in bases
        ]
        for combo in itertools.product(*choices):
            out.append((key, dict(zip(bases, combo)), {b: per.get(b, {}).get(st, {}) for b, st in zip(bases, combo)}))
    return out


def _with_params(row, params, bases):
    for column, b, p in param_columns(bases):
        row[column] = params[b].get(p)
    return row


def table1_columns(bases):
    """Columns of Table 1 for ``bases``."""
    return (
        ("dataset", "k")
        + tuple(c for c, _, _ in param_columns(bases))
        + ("shapes",)
        + tuple(f"{m}_{b}" for m in table1_metrics() for b in bases)
    )


def table1(rows, bases=None):
    """The paper's Table 1: mean EGDC and MGD (and Dis) over the shapes of each dataset.

    ``rows``: :func:`shape_rows`. One row per dataset, k and combination of settings of
    ``bases`` (default :func:`bases_of`), over the shapes that have every basis.
    """
    bases = bases or bases_of(rows)
    by = defaultdict(dict)
    for r in rows:
        by[(r["dataset"], r["k"], r["setting"])][r["shape"]] = r
    out = []
    for (dataset, k), settings, params in _combinations(rows, ("dataset", "k"), bases):
        per = {b: by[(dataset, k, st)] for b, st in settings.items()}
        shapes = sorted(set.intersection(*(set(v) for v in per.values())))
        row = _with_params({"dataset": dataset, "k": k}, params, bases)
        row["shapes"] = len(shapes)
        for m in table1_metrics():
            for b in bases:
                row[f"{m}_{b}"] = mean([per[b][s][m] for s in shapes])
        out.append(pick(row, table1_columns(bases)))
    return out


def _re_columns(bases):
    """Table 2's RE columns per compared basis: unsuffixed when one basis is compared."""
    stats = ("mre", "median_re", "min_re", "max_re")
    compared = bases[:-1]
    return [(b, s, s if len(compared) == 1 else f"{s}_{b}") for b in compared for s in stats]


def table2_columns(bases, symmetry=False, partial=False):
    """Columns of Table 2 for ``bases`` (the reference last); with ``symmetry`` (a dataset has a
    mirrored ground truth: :func:`has_symmetry`), also ``age_up_to_sym_<basis>`` and
    ``mirrored_<basis>``; with ``partial`` (a pair has partial ground truth: :func:`has_partial`),
    ``coverage`` beside the AGEs."""
    sym = tuple(f"age_up_to_sym_{b}" for b in bases) + tuple(f"mirrored_{b}" for b in bases) if symmetry else ()
    return (
        ("dataset", "method", "k")
        + tuple(c for c, _, _ in param_columns(bases))
        + ("pairs",)
        + (("coverage",) if partial else ())
        + tuple(f"age_{b}" for b in bases)
        + tuple(c for _, _, c in _re_columns(bases))
        + tuple(f"failed_{b}" for b in bases)
        + sym
    )


def _failure_columns(row, per, pairs, bases):
    """Table 2's ``failed_<basis>`` of a row: each basis's failed maps against the reference
    (the last of ``bases``), the reference's against the best of the others."""
    reference = bases[-1]
    for b in bases[:-1]:
        row[f"failed_{b}"] = sum(per[b][p] > FAIL_RATIO * per[reference][p] for p in pairs)
    if len(bases) > 1:
        row[f"failed_{reference}"] = sum(
            per[reference][p] > FAIL_RATIO * min(per[b][p] for b in bases[:-1]) for p in pairs
        )


def has_symmetry(rows):
    """Whether any of the pair rows has an AGE up to symmetry (a dataset with ``symmetry:``)."""
    return any(r.get("age_up_to_sym") is not None for r in rows)


def has_partial(rows):
    """Whether any of the pair rows has partial ground truth (``coverage`` below 1)."""
    return any(r.get("coverage") is not None and r["coverage"] < 1 for r in rows)


def _symmetry_columns(row, per, pairs, bases):
    """Table 2's up-to-symmetry columns of a row: the mean of ``age_up_to_sym`` over ``pairs`` and
    the count of mirrored maps, per basis; empty where the dataset has no mirrored ground truth."""
    for b in bases:
        rows = [per[b][p] for p in pairs if per[b][p].get("age_up_to_sym") is not None]
        row[f"age_up_to_sym_{b}"] = mean([r["age_up_to_sym"] for r in rows])
        row[f"mirrored_{b}"] = sum(bool(r.get("mirrored")) for r in rows) if rows else None


def table2(rows, bases=None):
    """The paper's Table 2: per dataset, method, k and combination of the bases' settings, the
    mean AGE of every basis over the pairs matched with all of them (``age_<basis>``); for each
    basis compared with the reference (the last of ``bases``), the mean relative error
    ``mre = mean((AGE - AGE_reference) / AGE_reference)`` over the same pairs (two exact maps:
    RE 0; see :func:`relative_error`) and the distribution of the per-pair RE:
    ``median_re``, ``min_re``, ``max_re`` (the basis's worst pair), suffixed ``_<basis>`` when
    more than one basis is compared; ``failed_<basis>``: the pairs where that basis's map
    failed against the reference, and for the reference, against the best of the others
    (:func:`failed_basis`, threshold :data:`FAIL_RATIO`).

    Where a pair has partial ground truth (:func:`has_partial`), ``coverage`` is the mean over the
    pairs of the share of the target's ground-truth points with a counterpart (the AGEs average
    over those points). Where a dataset has a mirrored ground truth (:func:`has_symmetry`), also the mean AGE up to
    symmetry over the same pairs (``age_up_to_sym_<basis>``, the literature's) and the number of
    mirrored maps (``mirrored_<basis>``); the RE and failure columns stay those of the AGE.

    ``rows``: :func:`pair_rows`; rows without an AGE (no ground truth) are left out.
    """
    rows = aged(rows)
    bases = bases or bases_of(rows)
    reference = bases[-1] if bases else None
    symmetry, partial = has_symmetry(rows), has_partial(rows)
    found = defaultdict(dict)  # (dataset, method, k, setting) -> (source, target) -> row
    for r in rows:
        found[(r["dataset"], r["method"], r["k"], r["setting"])][(r["source"], r["target"])] = r
    out = []
    for key, settings, params in _combinations(rows, ("dataset", "method", "k"), bases):
        per_row = {b: found[key + (st,)] for b, st in settings.items()}
        per = {b: {p: r["age"] for p, r in v.items()} for b, v in per_row.items()}
        pairs = sorted(set.intersection(*(set(v) for v in per.values())))
        row = _with_params(dict(zip(("dataset", "method", "k"), key)), params, bases)
        row["pairs"] = len(pairs)
        row["coverage"] = mean([per_row[reference][p].get("coverage") or 1.0 for p in pairs]) if partial else None
        for b in bases:
            row[f"age_{b}"] = mean([per[b][p] for p in pairs])
        for b, stat, column in _re_columns(bases):
            both = [(per[b][p], per[reference][p]) for p in pairs]
            re = [relative_error(a, r) for a, r in both]
            row[column] = {
                "mre": lambda re=re: mean(re),
                "median_re": lambda re=re: statistics.median(re) if re else None,
                "min_re": lambda re=re: min(re) if re else None,
                "max_re": lambda re=re: max(re) if re else None,
            }[stat]()
        _failure_columns(row, per, pairs, bases)
        if symmetry:
            _symmetry_columns(row, per_row, pairs, bases)
        out.append(pick(row, table2_columns(bases, symmetry, partial)))
    return out


# ----- output ---------------------------------------------------------------------------------
