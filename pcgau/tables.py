"""The paper's tables from per-pair and per-shape records: plain functions on lists of dicts.

A record is the ``params`` of a metrics artifact: identifying keys (dataset, source/target or
shape, ``basis`` (a name of :mod:`pcgau.registry`), method, k and the basis's parameters, e.g.
PC-GAU's q, sigma, normalize) plus the values (``age``; ``egdc``, ``mgd``, ``dis``, ...). Every
table takes ``bases``, the basis names in column order with the *reference* basis last (the
basis that relative errors are computed against; by default the bases found in the records,
:data:`~pcgau.registry.DEFAULTS` ``reference`` last).

    rows = pair_rows(records)
    write_table(rows, pair_columns(rows), "results/tables/pairs")   # .csv, .md, .html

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

import csv
import html
import itertools
import math
import os
import statistics
from collections import defaultdict

from . import registry

FAIL_RATIO = 1.5
"""A map is failed when its AGE exceeds ``FAIL_RATIO`` times the AGE of the other basis's map of
the same pair (same dataset, method and k): the only threshold of the failure flag, used by
:func:`failed_basis`, Table 2's ``failed_*`` columns, the failed-maps table, the relative-error
figure and their captions. In terms of RE: the compared basis failed when
``RE > FAIL_RATIO - 1``, the reference failed when ``RE < 1 / FAIL_RATIO - 1``."""

SHAPE_METRICS = ("egdc", "mgd", "dis", "orthonormality", "approximation_error", "dirichlet_mean")


def _pick(record, columns):
    return {c: record.get(c) for c in columns}


def _mean(values):
    values = [v for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))]
    return sum(values) / len(values) if values else None


def _sort_key(row, columns):
    return tuple((v is None, str(type(v)), v if v is not None else 0) for v in (row.get(c) for c in columns))


def _spec(name):
    return registry.basis(name) if name in registry.basis_names() else None


def param_names(bases):
    """The parameter names of ``bases`` (the workflow's grid parameters), each once, in order."""
    out = []
    for b in bases:
        spec = _spec(b)
        out += [p.name for p in (spec.grid_params if spec else ()) if p.name not in out]
    return out


def param_columns(bases):
    """``[(column, basis, param), ...]``: the parameter columns of Tables 1 and 2, named by the
    parameter, or ``<basis>_<param>`` when two of ``bases`` have a parameter of that name."""
    owned = [(b, p.name) for b in bases for p in (_spec(b).grid_params if _spec(b) else ())]
    count = defaultdict(int)
    for _, p in owned:
        count[p] += 1
    return [(p if count[p] == 1 else f"{b}_{p}", b, p) for b, p in owned]


def bases_of(rows, reference=None):
    """The basis names of ``rows`` in registry order (unknown names after them), the
    reference (default :data:`~pcgau.registry.DEFAULTS` ``reference``) last when present."""
    reference = reference or registry.DEFAULTS["reference"]
    found = {r["basis"] for r in rows}
    order = [b for b in registry.basis_names() if b in found] + sorted(found - set(registry.basis_names()))
    return [b for b in order if b != reference] + ([reference] if reference in found else [])


def setting_of(row):
    """The file slug of a row's basis setting (``pcgau_q1000_s0.05_n1``, ``lb``): the ``slug`` of
    the artifact, or rebuilt from the basis's parameters."""
    if row.get("slug") or row.get("setting"):
        return row.get("setting") or row["slug"]
    spec = _spec(row["basis"])
    if spec is None:
        return row["basis"]
    return spec.file_slug({p.name: row[p.name] for p in spec.grid_params if row.get(p.name) is not None})


def _params_of(row):
    spec = _spec(row["basis"])
    return {p.name: row.get(p.name) for p in (spec.grid_params if spec else ())}


def pair_columns(bases):
    """Columns of the pairs table for ``bases``."""
    return ("dataset", "source", "target", "basis", "setting", "method", "age", "k") + tuple(param_names(bases))


def shape_columns(bases):
    """Columns of the shapes table for ``bases``."""
    return ("dataset", "shape", "basis", "setting", "k") + tuple(param_names(bases)) + SHAPE_METRICS


def _rows(records, columns, keys):
    rows = [_pick(dict(r, setting=setting_of(r)), columns) for r in records]
    return sorted(rows, key=lambda r: _sort_key(r, keys))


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
    for key in sorted(found, key=lambda k: _sort_key(dict(zip(keys, k)), keys)):
        per = found[key]
        choices = [
            sorted(per[b], key=lambda st: _sort_key(per[b][st], list(per[b][st]))) if b in per else [None]
            for b in bases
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
        + tuple(f"{m}_{b}" for m in ("egdc", "mgd", "dis") for b in bases)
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
        for m in ("egdc", "mgd", "dis"):
            for b in bases:
                row[f"{m}_{b}"] = _mean([per[b][s][m] for s in shapes])
        out.append(_pick(row, table1_columns(bases)))
    return out


def relative_error(age, age_reference):
    """``RE = (AGE - AGE_reference) / AGE_reference`` of one pair: negative when the basis is better.

    Never divides by zero: when ``AGE_reference == 0``, RE is ``0.0`` if ``AGE == 0`` too (two
    exact maps: no difference) and ``+inf`` otherwise (infinitely worse; that map is failed by
    :func:`failed_basis`). Table 2's ``mre`` is the mean of these over every pair it counts, so
    a pair matched exactly by both bases (a shape with itself) counts as 0 instead of
    vanishing, and one the reference alone matches exactly makes the mean ``+inf``.
    """
    if age_reference > 0:
        return (age - age_reference) / age_reference
    return 0.0 if age == 0 else math.inf


def error_ratio(age, age_reference):
    """The worse map's AGE over the better one's, ``>= 1`` (1.0 when both are 0, inf when only
    the better one is 0)."""
    lo, hi = sorted((age, age_reference))
    if lo > 0:
        return hi / lo
    return 1.0 if hi == 0 else math.inf


def failed_basis(
    age, age_reference, ratio=FAIL_RATIO, names=(registry.DEFAULTS["basis"], registry.DEFAULTS["reference"])
):
    """Which map of a pair failed: ``names[0]`` (the compared basis) when ``AGE > ratio *
    AGE_reference``, ``names[1]`` (the reference) when ``AGE_reference > ratio * AGE``, else None
    (with ``ratio >= 1`` at most one holds; two exact maps, both AGE 0, never fail; one exact
    map and one not: the other failed).
    """
    if age > ratio * age_reference:
        return names[0]
    if age_reference > ratio * age:
        return names[1]
    return None


def _aged(rows):
    return [r for r in rows if r.get("age") is not None and not math.isnan(r["age"])]


def comparison_columns(bases):
    """Columns of :func:`pair_comparisons` (and the failed-maps table) for ``bases``."""
    return (
        ("dataset", "method", "k", "basis", "setting")
        + tuple(param_names(bases[:-1]))
        + ("source", "target", "reference", "reference_setting", "age", "age_reference", "re", "ratio", "failed")
    )


def pair_comparisons(rows, bases=None):
    """One row per pair matched by a basis and by the reference (the last of ``bases``) with
    the same dataset, method and k, per setting of each: both AGEs, ``re``
    (:func:`relative_error`), ``ratio`` (:func:`error_ratio`) and ``failed`` (:func:`failed_basis`:
    the name of the basis whose map failed, or None); columns :func:`comparison_columns`.

    ``rows``: :func:`pair_rows`; rows without an AGE (no ground truth) are left out.
    """
    rows = _aged(rows)
    bases = bases or bases_of(rows)
    if not bases:
        return []
    reference = bases[-1]
    ref = defaultdict(dict)  # (dataset, method, k, source, target) -> reference setting -> age
    for r in rows:
        if r["basis"] == reference:
            ref[(r["dataset"], r["method"], r["k"], r["source"], r["target"])][r["setting"]] = r["age"]
    out = []
    for r in rows:
        if r["basis"] == reference or r["basis"] not in bases:
            continue
        for st, b in sorted(ref.get((r["dataset"], r["method"], r["k"], r["source"], r["target"]), {}).items()):
            a = r["age"]
            row = dict(
                r,
                reference=reference,
                reference_setting=st,
                age=a,
                age_reference=b,
                re=relative_error(a, b),
                ratio=error_ratio(a, b),
                failed=failed_basis(a, b, names=(r["basis"], reference)),
            )
            out.append(_pick(row, comparison_columns(bases)))
    return sorted(
        out,
        key=lambda r: _sort_key(
            r, ("dataset", "method", "k", "basis", "setting", "reference_setting", "source", "target")
        ),
    )


def failed_rows(rows, bases=None):
    """The failed maps: the :func:`pair_comparisons` rows whose ``failed`` is set."""
    return [r for r in pair_comparisons(rows, bases) if r["failed"]]


def _label(name):
    spec = _spec(name)
    return spec.label if spec else name


def failed_summary(rows, bases=None):
    """One sentence on the failed maps of :func:`pair_rows` ``rows``, saying so when there are
    none (for the failed-maps table's Markdown and HTML, which have no rows then)."""
    bases = bases or bases_of(_aged(rows))
    comparisons = pair_comparisons(rows, bases)
    failed = [r for r in comparisons if r["failed"]]
    rule = (
        f"a map is failed when its AGE exceeds {FAIL_RATIO:g} x the other basis's AGE on the same pair "
        "(same dataset, method and k)"
    )
    if not comparisons:
        return f"No pair has an AGE for a basis and the reference (no ground truth, or one basis): nothing to compare; {rule}."
    if not failed:
        return f"No failed map among the {len(comparisons)} pairs compared; {rule}."
    counts = ", ".join(f"{_label(b)} {sum(r['failed'] == b for r in failed)}" for b in bases)
    return (
        f"{len(failed)} failed map{'s' if len(failed) != 1 else ''} among the {len(comparisons)} pairs compared "
        f"({counts}); {rule}."
    )


def _re_columns(bases):
    """Table 2's RE columns per compared basis: unsuffixed when one basis is compared."""
    stats = ("mre", "median_re", "min_re", "max_re")
    compared = bases[:-1]
    return [(b, s, s if len(compared) == 1 else f"{s}_{b}") for b in compared for s in stats]


def table2_columns(bases):
    """Columns of Table 2 for ``bases`` (the reference last)."""
    return (
        ("dataset", "method", "k")
        + tuple(c for c, _, _ in param_columns(bases))
        + ("pairs",)
        + tuple(f"age_{b}" for b in bases)
        + tuple(c for _, _, c in _re_columns(bases))
        + tuple(f"failed_{b}" for b in bases)
    )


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

    ``rows``: :func:`pair_rows`; rows without an AGE (no ground truth) are left out.
    """
    rows = _aged(rows)
    bases = bases or bases_of(rows)
    reference = bases[-1] if bases else None
    ages = defaultdict(dict)  # (dataset, method, k, setting) -> (source, target) -> age
    for r in rows:
        ages[(r["dataset"], r["method"], r["k"], r["setting"])][(r["source"], r["target"])] = r["age"]
    out = []
    for key, settings, params in _combinations(rows, ("dataset", "method", "k"), bases):
        per = {b: ages[key + (st,)] for b, st in settings.items()}
        pairs = sorted(set.intersection(*(set(v) for v in per.values())))
        row = _with_params(dict(zip(("dataset", "method", "k"), key)), params, bases)
        row["pairs"] = len(pairs)
        for b in bases:
            row[f"age_{b}"] = _mean([per[b][p] for p in pairs])
        for b, stat, column in _re_columns(bases):
            both = [(per[b][p], per[reference][p]) for p in pairs]
            re = [relative_error(a, r) for a, r in both]
            row[column] = {
                "mre": lambda: _mean(re),
                "median_re": lambda: statistics.median(re) if re else None,
                "min_re": lambda: min(re) if re else None,
                "max_re": lambda: max(re) if re else None,
            }[stat]()
        for b in bases[:-1]:
            row[f"failed_{b}"] = sum(per[b][p] > FAIL_RATIO * per[reference][p] for p in pairs)
        if len(bases) > 1:
            row[f"failed_{reference}"] = sum(
                per[reference][p] > FAIL_RATIO * min(per[b][p] for b in bases[:-1]) for p in pairs
            )
        out.append(_pick(row, table2_columns(bases)))
    return out


# ----- output ---------------------------------------------------------------------------------


def _cell(value, digits=4):
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return format(value, f".{digits}g")
    return str(value)


def write_csv(rows, columns, path):
    """CSV with a header; floats written in full precision, None as an empty cell."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(columns)
        for r in rows:
            w.writerow(["" if r.get(c) is None else (_cell(r[c]) if isinstance(r[c], bool) else r[c]) for c in columns])


def read_csv(path):
    """Rows of a CSV written by :func:`write_csv`, numbers parsed, empty cells as None."""

    def parse(v):
        if v == "":
            return None
        if v in ("true", "false"):
            return v == "true"
        for t in (int, float):
            try:
                return t(v)
            except ValueError:
                pass
        return v

    with open(path, newline="") as fh:
        return [{k: parse(v) for k, v in r.items()} for r in csv.DictReader(fh)]


def to_markdown(rows, columns, digits=4):
    """A GitHub-flavoured Markdown table."""
    lines = ["| " + " | ".join(columns) + " |", "|" + "|".join("---" for _ in columns) + "|"]
    lines += ["| " + " | ".join(_cell(r.get(c), digits) for c in columns) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def _html_cell(value, digits, link=None):
    text = html.escape(_cell(value, digits))
    if link is None or value is None:
        return text
    return f'<a href="{html.escape(link(value))}">{html.escape(os.path.basename(str(value)))}</a>'


def _html_table(rows, columns, digits=4, links=None):
    links = links or {}
    head = "".join(f"<th>{html.escape(c)}</th>" for c in columns)
    body = "\n".join(
        "<tr>" + "".join(f"<td>{_html_cell(r.get(c), digits, links.get(c))}</td>" for c in columns) + "</tr>"
        for r in rows
    )
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def to_html(rows, columns, title, description="", digits=4, summary="", extra=(), links=None):
    """A small standalone HTML page holding the table (for the report); ``summary``, when given,
    is a bold paragraph above the table and replaces the "no rows" mark of an empty one;
    ``extra``: further ``(heading, rows, columns)`` tables below it; ``links``: column -> a
    function of a cell's value giving the href of a link on its file name (a path)."""
    style = (
        "body{font-family:sans-serif;font-size:13px;margin:12px}table{border-collapse:collapse}"
        "th,td{border:1px solid #bbb;padding:3px 8px;text-align:right}th{background:#eee}"
        "td:first-child,th:first-child{text-align:left}"
    )
    desc = f"<p>{html.escape(description)}</p>" if description else ""
    desc += f"<p><strong>{html.escape(summary)}</strong></p>" if summary else ""
    empty = "" if rows or summary else "<p><em>no rows</em></p>"
    more = "".join(f"<h4>{html.escape(h)}</h4>{_html_table(r, c, digits)}" for h, r, c in extra)
    return (
        f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
        f"<style>{style}</style></head><body><h3>{html.escape(title)}</h3>{desc}"
        f"{_html_table(rows, columns, digits, links)}{empty}{more}</body></html>\n"
    )


def markdown_table(text):
    """The first pipe table of a Markdown text: (columns, rows as dicts, the other lines joined)."""
    columns, rows, other = None, [], []
    for line in text.splitlines():
        line = line.strip()
        if not (line.startswith("|") and line.endswith("|")):
            if line:
                other.append(line)
            continue
        cells = [c.strip() for c in line[1:-1].split("|")]
        if columns is None:
            columns = cells
        elif not all(set(c) <= set("-: ") for c in cells):
            rows.append(dict(zip(columns, cells)))
    return columns or [], rows, " ".join(other)


def write_table(rows, columns, stem, title=None, description="", summary="", extra=(), links=None):
    """Write ``stem``.csv, ``stem``.md and ``stem``.html; ``summary`` (a sentence, e.g. saying
    that the table is empty and why) opens the .md and the .html (the .csv has the header only);
    ``extra``, further ``(heading, rows, columns)`` tables, follow in the .md and the .html;
    ``links``: see :func:`to_html`."""
    write_csv(rows, columns, stem + ".csv")
    with open(stem + ".md", "w") as fh:
        fh.write(
            (summary + "\n\n" if summary else "")
            + to_markdown(rows, columns)
            + "".join(f"\n## {h}\n\n" + to_markdown(r, c) for h, r, c in extra)
        )
    with open(stem + ".html", "w") as fh:
        fh.write(
            to_html(
                rows, columns, title or os.path.basename(stem), description, summary=summary, extra=extra, links=links
            )
        )


def write_notes(notes, stem):
    """The run's notes (skipped methods, ...) as ``stem``.md and ``stem``.html."""
    items = notes or ["nothing was skipped"]
    with open(stem + ".md", "w") as fh:
        fh.write("# Notes\n\n" + "".join(f"- {n}\n" for n in items))
    with open(stem + ".html", "w") as fh:
        fh.write(
            "<!doctype html><html><head><meta charset='utf-8'><title>Notes</title></head>"
            "<body style='font-family:sans-serif'><h3>Notes</h3><ul>"
            + "".join(f"<li>{html.escape(n)}</li>" for n in items)
            + "</ul></body></html>\n"
        )


BENCHMARK_COLUMNS = ("rule", "jobs", "total_s", "median_s", "max_s", "max_rss_mb")


def benchmark_records(jobs):
    """One dict per job of ``jobs``, ``[(rule, benchmark file), ...]``: ``rule``, ``file``,
    ``s`` (wall-clock seconds) and ``max_rss_mb`` (peak resident memory in MB; None when
    Snakemake could not measure it, ``NA``), from the first measurement of each file (a TSV with
    a header, as Snakemake's ``benchmark:`` writes it). Files without a measurement are left out."""
    out = []
    for rule, path in jobs:
        with open(path) as fh:
            lines = [line.split("\t") for line in fh.read().splitlines() if line.strip()]
        if len(lines) < 2 or "s" not in lines[0]:
            continue
        row = dict(zip(lines[0], lines[1]))
        try:
            seconds = float(row["s"])
        except ValueError:
            continue
        try:
            rss = float(row.get("max_rss", "NA"))
        except ValueError:
            rss = None
        out.append({"rule": rule, "file": path, "s": seconds, "max_rss_mb": rss})
    return out


def benchmark_rows(records):
    """Per rule (by total time, largest first): ``jobs``, ``total_s``, ``median_s`` and
    ``max_s`` of the jobs' wall-clock seconds and ``max_rss_mb``, the largest peak memory
    (columns :data:`BENCHMARK_COLUMNS`)."""
    by = defaultdict(list)
    for r in records:
        by[r["rule"]].append(r)
    rows = []
    for rule, rs in by.items():
        s = [r["s"] for r in rs]
        rss = [r["max_rss_mb"] for r in rs if r["max_rss_mb"] is not None]
        rows.append(
            {
                "rule": rule,
                "jobs": len(rs),
                "total_s": round(sum(s), 3),
                "median_s": round(statistics.median(s), 3),
                "max_s": round(max(s), 3),
                "max_rss_mb": round(max(rss), 1) if rss else None,
            }
        )
    return sorted(rows, key=lambda r: (-r["total_s"], r["rule"]))
