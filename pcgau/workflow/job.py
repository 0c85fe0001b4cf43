"""What every workflow job (``workflow/scripts/*.py``) shares: its log, its one-line errors and
the parameters its artifact records.

A job script runs its body in ``with one_line_errors(stage, snakemake.log):``. The job's
output goes to its log file (``results/logs/<rule>/<job>.log``, see
:data:`pcgau.workflow.paths.PATHS`); an :class:`~pcgau.errors.InputError` ends the job with one
line, ``pcgau <stage>: <file or key>: <problem>``, written to the log and to the terminal, and
exit status 1.
"""

import os
import sys
import traceback
from contextlib import contextmanager

from ..errors import InputError
from ..io.store import remember_digests
from ..progress import show as show_progress


@contextmanager
def one_line_errors(stage="", log=None):
    """Turn an :class:`InputError` into one line on stderr and exit status 1 (for scripts).

    ``log``: the job's log file (a path, or Snakemake's ``snakemake.log``, whose first file is
    taken), or None. With one, what the body prints, Python's and the libraries' own output
    alike (file descriptors 1 and 2), is appended to it, and so is the error line or the
    traceback of a failed job; the error line also goes to the terminal (the stderr the job was
    started with), where Python prints a traceback as before.
    """
    with _output_to(_first(log)) as terminal, remember_digests():  # a job's inputs are hashed once
        show_progress()  # the library's progress messages go to the log too
        try:
            yield
        except InputError as exc:
            line = f"pcgau{' ' + stage if stage else ''}: {exc}"
            if terminal is not sys.stderr:
                print(line, file=sys.stderr, flush=True)  # the log
            print(line, file=terminal, flush=True)
            sys.exit(1)
        except Exception:
            if terminal is not sys.stderr:
                traceback.print_exc()  # the log; the terminal gets it when the job exits
            raise


def _first(log):
    """The path of a log: ``log`` itself, the first of a list of them, or None."""
    if log is None or isinstance(log, (str, os.PathLike)):
        return log
    return next(iter(log), None)


@contextmanager
def _output_to(path):
    """Send file descriptors 1 and 2 to the end of ``path`` (nothing without one); yields a
    stream on the stderr of before (``sys.stderr`` itself without a path). Python's stdout is
    line-buffered meanwhile, so that the log keeps the order of what was printed."""
    if path is None:
        yield sys.stderr
        return
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    terminal = os.fdopen(os.dup(2), "w")
    buffered = getattr(sys.stdout, "line_buffering", None)
    _line_buffering(True)
    try:
        os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
        os.dup2(fd, 1)
        os.dup2(fd, 2)
        os.close(fd)
        yield terminal
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in saved:
            os.close(fd)
        terminal.close()
        _line_buffering(buffered)


def _line_buffering(on):
    if on is not None and hasattr(sys.stdout, "reconfigure"):
        sys.stdout.reconfigure(line_buffering=on)


def provenance(wildcards, **extra):
    """The parameters an artifact records: its wildcards (the names in its path, as text) and
    ``extra``, the values the job computed with (as the plan handed them to it)."""
    return {**dict(wildcards.items()), **extra}
