"""Progress of the library's long steps, as messages on the ``pcgau`` logger (level INFO).

The command line and the workflow's jobs show them on stderr (a job's stderr is its log); in a
notebook, :func:`show` does the same, or configure :mod:`logging` as usual. The steps that report
are those that can take more than a few seconds on a large mesh: ZoomOut's growth (every 10
sizes) and NO17's descriptors.
"""

import logging
import sys

logger = logging.getLogger("pcgau")


def report(message, *args):
    """Log a progress message (``message % args``, formatted only when shown)."""
    logger.info(message, *args)


class _Stderr(logging.Handler):
    """Writes each message on its own line to the ``sys.stderr`` of the moment (so that
    a redirected or captured stderr gets it)."""

    def emit(self, record):
        try:
            print(f"  {record.getMessage()}", file=sys.stderr, flush=True)
        except Exception:  # a closed stream must not break the computation
            self.handleError(record)


def show():
    """Show the progress messages on stderr (once, however often called)."""
    if not any(isinstance(h, _Stderr) for h in logger.handlers):
        logger.addHandler(_Stderr())
    logger.setLevel(logging.INFO)
