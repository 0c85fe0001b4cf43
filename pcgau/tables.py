"""The paper's tables from per-pair and per-shape records: plain functions on lists of dicts.

A record is the ``params`` of a metrics artifact: identifying keys (dataset, source/target or
shape, basis, method, k and the PC-GAU parameters q, sigma, normalize) plus the values
(``age``; ``egdc``, ``mgd``, ``dis``, ...). LB rows have no q/sigma/normalize; in Table 1 and
Table 2 each PC-GAU parameter setting is compared with LB at the same k.

    rows = pair_rows(records)
    write_table(rows, PAIR_COLUMNS, "results/tables/pairs")   # .csv, .md, .html

Relative error and failed maps (see :func:`relative_error` and :func:`failed_basis`): each pair
matched by both bases with the same method, k and PC-GAU setting is compared by
``RE = (AGE_pcgau - AGE_lb) / AGE_lb``; a map is *failed* when its AGE exceeds
:data:`FAIL_RATIO` times the other basis's AGE on that pair. Table 2 gives the distribution of
RE (median, min, max) and the failure counts beside the means; :func:`failed_rows` names the
failed pairs.
"""

import csv
import html
import math
import os
import statistics
from collections import defaultdict

PARAMS = ("k", "q", "sigma", "normalize")
PAIR_COLUMNS = ("dataset", "source", "target", "basis", "method", "age") + PARAMS
SHAPE_COLUMNS = ("dataset", "shape", "basis") + PARAMS + (
    "egdc", "mgd", "dis", "orthonormality", "approximation_error", "dirichlet_mean")
TABLE1_COLUMNS = ("dataset",) + PARAMS + ("shapes", "egdc_pcgau", "egdc_lb", "mgd_pcgau", "mgd_lb", "dis_pcgau", "dis_lb")
TABLE2_COLUMNS = ("dataset", "method") + PARAMS + ("pairs", "age_pcgau", "age_lb", "mre",
                                                   "median_re", "min_re", "max_re", "failed_pcgau", "failed_lb")
# One row per pair compared (both bases, same dataset, method, k and PC-GAU setting).
COMPARISON_COLUMNS = ("dataset", "method") + PARAMS + ("source", "target", "age_pcgau", "age_lb", "re", "ratio", "failed")
FAILED_COLUMNS = COMPARISON_COLUMNS

FAIL_RATIO = 1.5
"""A map is failed when its AGE exceeds ``FAIL_RATIO`` times the AGE of the other basis's map of
the same pair (same dataset, method, k and PC-GAU setting): the only threshold of the failure
flag, used by :func:`failed_basis`, Table 2's ``failed_*`` columns, the failed-maps table, the
relative-error figure and their captions. In terms of RE: PC-GAU failed when
``RE > FAIL_RATIO - 1``, LB failed when ``RE < 1 / FAIL_RATIO - 1``."""


def _pick(record, columns):
    return {c: record.get(c) for c in columns}


def _mean(values):
    values = [v for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))]
    return sum(values) / len(values) if values else None


def _sort_key(row, columns):
    return tuple((v is None, str(type(v)), v if v is not None else 0) for v in (row.get(c) for c in columns))


def pair_rows(records):
    """One row per dataset, source, target, basis, parameters and method (``age`` may be None
    when the dataset has no ground truth)."""
    rows = [_pick(r, PAIR_COLUMNS) for r in records]
    return sorted(rows, key=lambda r: _sort_key(r, ("dataset", "source", "target", "basis", "method") + PARAMS))


def shape_rows(records):
    """One row per dataset, shape, basis and parameters."""
    rows = [_pick(r, SHAPE_COLUMNS) for r in records]
    return sorted(rows, key=lambda r: _sort_key(r, ("dataset", "shape", "basis") + PARAMS))


def _pcgau_groups(rows, keys):
    """PC-GAU rows grouped by ``keys`` + q, sigma, normalize; LB rows by ``keys`` alone."""
    pc, lb = defaultdict(list), defaultdict(list)
    for r in rows:
        if r["basis"] == "lb":
            lb[tuple(r[c] for c in keys)].append(r)
        else:
            pc[tuple(r[c] for c in keys) + (r["q"], r["sigma"], r["normalize"])].append(r)
    return pc, lb


def table1(rows):
    """The paper's Table 1: mean EGDC and MGD (and Dis) over the shapes of each dataset.

    ``rows``: :func:`shape_rows`. One row per dataset, k and PC-GAU setting, over the shapes
    that have both bases.
    """
    keys = ("dataset", "k")
    pc, lb = _pcgau_groups(rows, keys)
    out = []
    for key, group in pc.items():
        lb_by_shape = {r["shape"]: r for r in lb.get(key[:2], [])}
        both = [(r, lb_by_shape[r["shape"]]) for r in group if r["shape"] in lb_by_shape]
        row = dict(zip(keys + ("q", "sigma", "normalize"), key), shapes=len(both))
        for m in ("egdc", "mgd", "dis"):
            row[f"{m}_pcgau"] = _mean([a[m] for a, _ in both])
            row[f"{m}_lb"] = _mean([b[m] for _, b in both])
        out.append(_pick(row, TABLE1_COLUMNS))
    return sorted(out, key=lambda r: _sort_key(r, ("dataset",) + PARAMS))


def relative_error(age_pcgau, age_lb):
    """``RE = (AGE_pcgau - AGE_lb) / AGE_lb`` of one pair: negative when PC-GAU is better.

    Never divides by zero: when ``AGE_lb == 0``, RE is ``0.0`` if ``AGE_pcgau == 0`` too (two
    exact maps: no difference) and ``+inf`` otherwise (PC-GAU infinitely worse; that map is
    failed by :func:`failed_basis`). Table 2's ``mre`` keeps the paper's definition, the mean
    over the pairs with ``AGE_lb > 0`` only.
    """
    if age_lb > 0:
        return (age_pcgau - age_lb) / age_lb
    return 0.0 if age_pcgau == 0 else math.inf


def error_ratio(age_pcgau, age_lb):
    """The worse map's AGE over the better one's, ``>= 1`` (1.0 when both are 0, inf when only
    the better one is 0)."""
    lo, hi = sorted((age_pcgau, age_lb))
    if lo > 0:
        return hi / lo
    return 1.0 if hi == 0 else math.inf


def failed_basis(age_pcgau, age_lb, ratio=FAIL_RATIO):
    """Which basis's map of a pair failed: ``"pcgau"`` when ``AGE_pcgau > ratio * AGE_lb``,
    ``"lb"`` when ``AGE_lb > ratio * AGE_pcgau``, else None (with ``ratio >= 1`` at most one
    holds; two exact maps, both AGE 0, never fail; one exact map and one not: the other failed).
    """
    if age_pcgau > ratio * age_lb:
        return "pcgau"
    if age_lb > ratio * age_pcgau:
        return "lb"
    return None


def _matched_pairs(rows):
    """``(key, [(pcgau row, AGE_lb), ...])`` per dataset, method, k and PC-GAU setting (key:
    dataset, method, k, q, sigma, normalize), over the pairs that both bases matched with an AGE."""
    rows = [r for r in rows if r.get("age") is not None and not math.isnan(r["age"])]
    keys = ("dataset", "method", "k")
    pc, lb = _pcgau_groups(rows, keys)
    out = []
    for key, group in pc.items():
        lb_by_pair = {(r["source"], r["target"]): r["age"] for r in lb.get(key[:3], [])}
        out.append((key, [(r, lb_by_pair[(r["source"], r["target"])]) for r in group if (r["source"], r["target"]) in lb_by_pair]))
    return out


def pair_comparisons(rows):
    """One row per pair matched by both bases (:data:`COMPARISON_COLUMNS`): both AGEs, ``re``
    (:func:`relative_error`), ``ratio`` (:func:`error_ratio`) and ``failed`` (:func:`failed_basis`:
    ``"pcgau"``, ``"lb"`` or None).

    ``rows``: :func:`pair_rows`; rows without an AGE (no ground truth) are left out.
    """
    out = []
    for key, both in _matched_pairs(rows):
        setting = dict(zip(("dataset", "method", "k", "q", "sigma", "normalize"), key))
        for r, b in both:
            a = r["age"]
            out.append(_pick(dict(setting, source=r["source"], target=r["target"], age_pcgau=a, age_lb=b,
                                  re=relative_error(a, b), ratio=error_ratio(a, b), failed=failed_basis(a, b)),
                             COMPARISON_COLUMNS))
    return sorted(out, key=lambda r: _sort_key(r, ("dataset", "method") + PARAMS + ("source", "target")))


def failed_rows(rows):
    """The failed maps: the :func:`pair_comparisons` rows whose ``failed`` is set."""
    return [r for r in pair_comparisons(rows) if r["failed"]]


def failed_summary(rows):
    """One sentence on the failed maps of :func:`pair_rows` ``rows``, saying so when there are
    none (for the failed-maps table's Markdown and HTML, which have no rows then)."""
    comparisons = pair_comparisons(rows)
    failed = [r for r in comparisons if r["failed"]]
    rule = (f"a map is failed when its AGE exceeds {FAIL_RATIO:g} x the other basis's AGE on the same pair "
            "(same dataset, method, k and PC-GAU setting)")
    if not comparisons:
        return f"No pair has an AGE for both bases (no ground truth): nothing to compare; {rule}."
    if not failed:
        return f"No failed map among the {len(comparisons)} pairs compared; {rule}."
    n_pc = sum(r["failed"] == "pcgau" for r in failed)
    return (f"{len(failed)} failed map{'s' if len(failed) != 1 else ''} among the {len(comparisons)} pairs compared "
            f"(PC-GAU {n_pc}, LB {len(failed) - n_pc}); {rule}.")


def table2(rows):
    """The paper's Table 2: per dataset and method, mean AGE of PC-GAU and LB over the pairs
    matched with both, and the mean relative error ``mre = mean((AGE_pcgau - AGE_lb) / AGE_lb)``
    (over the pairs with ``AGE_lb > 0``); then the distribution of the per-pair RE
    (:func:`relative_error`): ``median_re``, ``min_re``, ``max_re`` (the worst pair for PC-GAU),
    and the number of failed maps of each basis, ``failed_pcgau`` and ``failed_lb``
    (:func:`failed_basis`, threshold :data:`FAIL_RATIO`).

    ``rows``: :func:`pair_rows`; rows without an AGE (no ground truth) are left out.
    """
    keys = ("dataset", "method", "k")
    out = []
    for key, both in _matched_pairs(rows):
        both = [(r["age"], b) for r, b in both]
        row = dict(zip(keys + ("q", "sigma", "normalize"), key), pairs=len(both))
        row["age_pcgau"] = _mean([a for a, _ in both])
        row["age_lb"] = _mean([b for _, b in both])
        row["mre"] = _mean([(a - b) / b for a, b in both if b > 0])
        re = [relative_error(a, b) for a, b in both]
        row["median_re"] = statistics.median(re) if re else None
        row["min_re"] = min(re) if re else None
        row["max_re"] = max(re) if re else None
        failed = [failed_basis(a, b) for a, b in both]
        row["failed_pcgau"] = failed.count("pcgau")
        row["failed_lb"] = failed.count("lb")
        out.append(_pick(row, TABLE2_COLUMNS))
    return sorted(out, key=lambda r: _sort_key(r, ("dataset", "method") + PARAMS))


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


def to_html(rows, columns, title, description="", digits=4, summary=""):
    """A small standalone HTML page holding the table (for the report); ``summary``, when given,
    is a bold paragraph above the table and replaces the "no rows" mark of an empty one."""
    head = "".join(f"<th>{html.escape(c)}</th>" for c in columns)
    body = "\n".join("<tr>" + "".join(f"<td>{html.escape(_cell(r.get(c), digits))}</td>" for c in columns) + "</tr>" for r in rows)
    style = ("body{font-family:sans-serif;font-size:13px;margin:12px}table{border-collapse:collapse}"
             "th,td{border:1px solid #bbb;padding:3px 8px;text-align:right}th{background:#eee}"
             "td:first-child,th:first-child{text-align:left}")
    desc = f"<p>{html.escape(description)}</p>" if description else ""
    desc += f"<p><strong>{html.escape(summary)}</strong></p>" if summary else ""
    empty = "" if rows or summary else "<p><em>no rows</em></p>"
    return (f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
            f"<style>{style}</style></head><body><h3>{html.escape(title)}</h3>{desc}"
            f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>{empty}</body></html>\n")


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


def write_table(rows, columns, stem, title=None, description="", summary=""):
    """Write ``stem``.csv, ``stem``.md and ``stem``.html; ``summary`` (a sentence, e.g. saying
    that the table is empty and why) opens the .md and the .html (the .csv has the header only)."""
    write_csv(rows, columns, stem + ".csv")
    with open(stem + ".md", "w") as fh:
        fh.write((summary + "\n\n" if summary else "") + to_markdown(rows, columns))
    with open(stem + ".html", "w") as fh:
        fh.write(to_html(rows, columns, title or os.path.basename(stem), description, summary=summary))


def write_notes(notes, stem):
    """The run's notes (skipped methods, ...) as ``stem``.md and ``stem``.html."""
    items = notes or ["nothing was skipped"]
    with open(stem + ".md", "w") as fh:
        fh.write("# Notes\n\n" + "".join(f"- {n}\n" for n in items))
    with open(stem + ".html", "w") as fh:
        fh.write("<!doctype html><html><head><meta charset='utf-8'><title>Notes</title></head>"
                 "<body style='font-family:sans-serif'><h3>Notes</h3><ul>"
                 + "".join(f"<li>{html.escape(n)}</li>" for n in items) + "</ul></body></html>\n")


def sweep_rows(rows, param, reference):
    """Pair rows for a sweep of ``param``: PC-GAU rows with every other parameter at its
    ``reference`` value (dict q, sigma, normalize, k), and LB rows at the reference k (all k
    when ``param`` is k)."""
    def same(r, key):
        v, ref = r.get(key), reference[key]
        return v == ref if not isinstance(ref, float) else v is not None and abs(float(v) - ref) <= 1e-9 * max(1.0, abs(ref))

    out = []
    for r in rows:
        others = [p for p in PARAMS if p != param and (r["basis"] != "lb" or p == "k")]
        if all(same(r, p) for p in others):
            out.append(r)
    return out


def benchmark_records(folder):
    """(rule, seconds) of every benchmark file under ``folder``/<rule>/..., as Snakemake writes
    them (a TSV whose first column ``s`` is the wall-clock time)."""
    out = []
    for root, _, files in os.walk(folder):
        for name in files:
            if not name.endswith(".tsv"):
                continue
            rule = os.path.relpath(root, folder).split(os.sep)[0]
            rule = os.path.splitext(name)[0] if rule == "." else rule
            with open(os.path.join(root, name)) as fh:
                lines = fh.read().splitlines()
            for line in lines[1:]:
                try:
                    out.append((rule, float(line.split("\t")[0])))
                except ValueError:
                    pass
    return sorted(out)
