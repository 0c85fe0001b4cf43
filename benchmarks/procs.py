"""Whole-process, interleaved measurements: the procedure behind every published ratio.

Each measurement is a fresh process (its own imports, caches and BLAS threads). The
commands of one row alternate (A B, B A, A B, ...) so that a drift of the machine hits both.
A row reports the median and the range of its measurements and the cores that *other*
processes kept busy meanwhile (from ``/proc/stat`` minus our own children's CPU time), which
is what "measured under load" means: above ``OTHERS_MAX`` cores the row is marked loaded and
must be rerun before anyone quotes it.
"""

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

OTHERS_MAX = 0.25  # cores used by other processes, on average over the row


def _busy_seconds():
    """CPU seconds the whole machine spent busy since boot (user, nice, system, irq, softirq, steal)."""
    with open("/proc/stat") as fh:
        vals = [int(v) for v in fh.readline().split()[1:]]
    return (sum(vals[:3]) + sum(vals[5:8])) / os.sysconf("SC_CLK_TCK")


def _children_seconds():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run_json(argv):
    """Run ``argv`` to completion; its last stdout line is JSON (it must hold ``seconds``)."""
    res = subprocess.run(argv, capture_output=True, text=True)
    if res.returncode != 0:
        raise RuntimeError(f"{' '.join(argv)} failed: {res.stderr.strip().splitlines()[-1:]}")
    return json.loads(res.stdout.strip().splitlines()[-1])


def interleaved(commands, reps, log=None):
    """Run every command of ``commands`` (label -> argv) ``reps`` times, alternating the order.

    Returns ``{"runs": {label: [json, ...]}, "others": cores busy in other processes,
    "load": (1-min load average before, after), "loaded": bool}``.
    """
    labels = list(commands)
    runs = {label: [] for label in labels}
    load0 = os.getloadavg()[0]
    busy0, ours0, wall0 = _busy_seconds(), _children_seconds(), time.monotonic()
    for r in range(reps):
        for label in labels if r % 2 == 0 else labels[::-1]:
            out = run_json(commands[label])
            runs[label].append(out)
            if log:
                log(f"{label}: {out['seconds']:.3f} s")
    wall = time.monotonic() - wall0
    others = max(0.0, (_busy_seconds() - busy0) - (_children_seconds() - ours0)) / wall
    return {"runs": runs, "others": others, "load": (load0, os.getloadavg()[0]), "loaded": others > OTHERS_MAX}


def summary(values):
    """``median (min-max)`` of seconds."""
    return f"{statistics.median(values):.2f} ({min(values):.2f}-{max(values):.2f})"


def seconds(result):
    """``{label: [seconds, ...]}`` of an :func:`interleaved` result."""
    return {label: [r["seconds"] for r in runs] for label, runs in result["runs"].items()}


def ratio_row(task, result, ours, ref, note):
    """The Markdown row of a comparison: ``task``, the two sides' :func:`summary`, the ratio of
    their medians (``ours`` over ``ref``, labels of ``result``), ``note`` and the conditions."""
    secs = seconds(result)
    ratio = statistics.median(secs[ours]) / statistics.median(secs[ref])
    return f"| {task} | {summary(secs[ours])} | {summary(secs[ref])} | {ratio:.2f} | {note}; {conditions(result)} |"


def conditions(result):
    """The note every row carries: repetitions, other processes' load, and the verdict."""
    reps = len(next(iter(result["runs"].values())))
    note = (
        f"median (range) of {reps} fresh processes each, interleaved; other processes "
        f"{result['others']:.2f} cores busy, load average {result['load'][0]:.2f} -> {result['load'][1]:.2f}"
    )
    return note + ("; LOADED: rerun before quoting" if result["loaded"] else "")


def data_dir():
    """The real meshes: ``PCGAU_DATA``, default ``../shared/data`` beside the repository."""
    repo = Path(__file__).resolve().parent.parent
    path = Path(os.environ.get("PCGAU_DATA", repo.parent / "shared" / "data"))
    return path if path.is_absolute() else (repo / path).resolve()


def main_cases(doc, cases, header, measure, child, child_args, argv=None):
    """The command line of a benchmark made of cases: ``--cases``, ``--reps`` and the hidden
    ``--child`` (its ``child_args`` values go to ``child``); prints the Markdown ``header``, then
    ``measure(case, reps, workdir)``'s row for each case, in one temporary folder."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cases", default=",".join(cases), help=f"comma-separated, of {', '.join(cases)}")
    ap.add_argument("--reps", type=int, default=5, help="measurements of each implementation (median, range)")
    ap.add_argument("--child", nargs=child_args, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        return child(*args.child)
    chosen = args.cases.split(",")
    unknown = sorted(set(chosen) - set(cases))
    if unknown:
        ap.error(f"unknown case(s) {', '.join(unknown)}; choose from {', '.join(cases)}")
    print(header, flush=True)
    with tempfile.TemporaryDirectory(prefix="pcgau-bench-") as work:
        for case in chosen:
            print(measure(case, args.reps, work), flush=True)
    return 0


def log_for(case):
    """A progress printer for :func:`interleaved`, on stderr."""
    return lambda msg: print(f"  {case} {msg}", file=sys.stderr, flush=True)
