#!/usr/bin/env python3
"""Status of a local-cluster job (see submit.py): prints running, success or failed."""

import os
import sys


def read_status(jobdir):
    try:
        with open(os.path.join(jobdir, "status")) as fh:
            return fh.read().strip()
    except FileNotFoundError:
        return None


jobdir = sys.argv[1]
status = read_status(jobdir)
if status is None:
    try:
        with open(os.path.join(jobdir, "pid")) as fh:
            os.kill(int(fh.read()), 0)  # the job's runner is still there
        status = "running"
    except (FileNotFoundError, ValueError):
        status = "running"  # just submitted
    except ProcessLookupError:
        # the runner has ended: it wrote its status just now, or it was killed before it could
        status = read_status(jobdir) or "failed"
print(status)
