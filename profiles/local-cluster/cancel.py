#!/usr/bin/env python3
"""Cancel local-cluster jobs (see submit.py): stop each job's process group."""

import os
import signal
import sys

for jobdir in sys.argv[1:]:
    try:
        with open(os.path.join(jobdir, "pid")) as fh:
            os.killpg(int(fh.read()), signal.SIGTERM)  # the runner leads its own session
    except (OSError, ValueError):
        pass
