"""The tables on disk: CSV, Markdown and a self-contained HTML copy for the report; the run's
benchmark records. The rows themselves are made by :mod:`pcgau.evaluation.tables`."""

import csv
import html
import math
import os
import statistics
from collections import defaultdict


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
