#!/usr/bin/env python3
"""Status of a local-cluster job (see submit.py): prints running, success or failed."""

import os
import sys

jobdir = sys.argv[1]
try:
    with open(os.path.join(jobdir, "status")) as fh:
        print(fh.read().strip())
except FileNotFoundError:
    try:
        with open(os.path.join(jobdir, "pid")) as fh:
            os.kill(int(fh.read()), 0)  # the job's runner is still there
        print("running")
    except (FileNotFoundError, ValueError):
        print("running")  # just submitted
    except ProcessLookupError:
        print("failed")  # the runner died without writing a status (killed)
