"""Loaded by every Python process of a local-cluster job (submit.py puts this folder first on
PYTHONPATH). In the rules' script processes only (``.snakemake/scripts/...``), it logs each
file opened and each directory listed under the working directory, for submit.py to compare
with the job's declared inputs and outputs. Files opened by C libraries (HDF5) are not seen,
but a sandbox that holds only the declared inputs makes those fail loudly anyway.
"""

import os
import sys

_LOG = os.environ.get("LOCAL_CLUSTER_AUDIT")
_ROOT = os.environ.get("LOCAL_CLUSTER_WORKDIR")
_EVENTS = {"open": "open", "os.listdir": "list", "os.scandir": "list", "glob.glob": "list"}


def _install():
    busy = []

    def hook(event, args):
        kind = _EVENTS.get(event)
        if kind is None or busy or not args:
            return
        path = args[0]
        if isinstance(path, bytes):
            path = os.fsdecode(path)
        if not isinstance(path, str):
            return  # a file descriptor
        if kind == "open" and len(args) > 2:
            mode, flags = args[1], args[2]
            if (isinstance(mode, str) and any(c in mode for c in "wax+")) or (
                mode is None and isinstance(flags, int) and flags & (os.O_WRONLY | os.O_RDWR | os.O_CREAT)
            ):
                kind = "write"
        path = os.path.abspath(path or ".")
        if not (path == _ROOT or path.startswith(_ROOT + os.sep)):
            return
        if kind == "open" and path.endswith((".py", ".pyc", ".so")):
            return  # code (the workflow's folder may be the working directory)
        if event == "os.listdir" and (
            path in {os.path.abspath(p or ".") for p in sys.path} or os.path.isfile(os.path.join(path, "__init__.py"))
        ):
            return  # the import system looking for modules
        busy.append(1)
        try:
            with open(_LOG, "a") as fh:
                fh.write(f"{kind}\t{path}\n")
        finally:
            busy.pop()

    sys.addaudithook(hook)


if _LOG and _ROOT and sys.argv and f"{os.sep}.snakemake{os.sep}scripts{os.sep}" in (sys.argv[0] or ""):
    _install()
