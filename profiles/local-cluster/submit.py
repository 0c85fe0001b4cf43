#!/usr/bin/env python3
"""A stand-in batch system on this machine, for Snakemake's generic cluster executor.

    submit.py JOBSCRIPT      queue a job: print its id, run it in the background, return at once
    status.py JOBID          running | success | failed
    cancel.py JOBID ...      stop jobs

Each job runs in its own sandbox, ``.snakemake/local-cluster/<job>/sandbox/``, which holds
copies of the job's declared input files and nothing else (absolute input paths, such as a
user's meshes, stay where they are). Afterwards the files it made are copied back to the
working directory, and the job is ``success`` only if it exited with 0 and every declared
output came back. So a rule that reads a file it does not declare fails here, as it would on
a node that does not share the working directory.

``<job>/undeclared.txt`` lists what the job touched beyond its declared inputs, outputs, log
and benchmark: files it made, and files opened or directories listed by the rule's script
(seen by audit/sitecustomize.py) in the sandbox or in the real working directory. Standard
library only.
"""

import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import uuid

STATE = os.path.join(".snakemake", "local-cluster")
CD = re.compile(r"^cd (?P<dir>'[^']*'|\S+) && ", re.M)
AUDIT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "audit")


def properties(jobscript_text):
    """The job's properties (rule, input, output, log, ...) from the ``# properties = {...}`` line."""
    for line in jobscript_text.splitlines():
        if line.startswith("# properties = "):
            return json.loads(line[len("# properties = ") :])
    raise SystemExit("local-cluster: no '# properties' line in the jobscript")


def submit(jobscript):
    with open(jobscript) as fh:
        text = fh.read()
    props = properties(text)
    name = f"{props.get('rule', props.get('groupid', 'group'))}-{props.get('jobid', 'x')}-{uuid.uuid4().hex[:8]}"
    jobdir = os.path.abspath(os.path.join(STATE, name))
    os.makedirs(jobdir)
    with open(os.path.join(jobdir, "jobscript.sh"), "w") as fh:
        fh.write(text)
    with open(os.path.join(jobdir, "log.txt"), "w") as log:
        proc = subprocess.Popen(
            [sys.executable, os.path.abspath(__file__), "--run", jobdir],
            stdin=subprocess.DEVNULL,
            stdout=log,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
    with open(os.path.join(jobdir, "pid"), "w") as fh:
        fh.write(str(proc.pid))
    print(jobdir)  # the job id given to status.py and cancel.py


def _copy(src, dst):
    os.makedirs(os.path.dirname(dst) or ".", exist_ok=True)
    if os.path.isdir(src):
        shutil.copytree(src, dst, dirs_exist_ok=True)
    else:
        shutil.copy2(src, dst)


def _files(root):
    out = set()
    for d, dirs, files in os.walk(root):
        if d == root:
            dirs[:] = [x for x in dirs if x != ".snakemake"]
        out.update(os.path.relpath(os.path.join(d, f), root) for f in files)
    return out


def _under(path, prefixes):
    return any(path == p or path.startswith(p.rstrip("/") + "/") for p in prefixes)


def _ancestors(paths):
    out = {"."}
    for p in paths:
        while "/" in p:
            p = p.rsplit("/", 1)[0]
            out.add(p)
    return out


def _temporary_of(path, outputs):
    """Inside a temporary beside a declared output (``.x.tmp-1234.h5``, a folder
    ``.stage.tmp-1234/``, ``x.h5.partial``), or a glob pattern for such names: how outputs are
    written atomically."""
    for o in outputs:
        d, name = os.path.split(o)
        rel = os.path.relpath(path, d or ".")
        first = rel.split(os.sep, 1)[0]
        if rel.startswith("..") or first == name:
            continue
        if (first.startswith(".") and "tmp" in first) or first.startswith(name):
            return True
    return False


def undeclared(props, made, audit_lines, benchmarks, sandbox, workdir):
    """What a job touched beyond its declared files: a sorted list of ``"<what> <path>"``."""
    inputs = [f for f in props.get("input", []) if not os.path.isabs(f)]
    declared = [f for f in props.get("output", []) + props.get("log", []) if not os.path.isabs(f)]
    outputs = declared + benchmarks
    out = {f"made {f}" for f in made if not _under(f, outputs)}
    for line in audit_lines:
        kind, _, path = line.rstrip("\n").partition("\t")
        if path == sandbox or path.startswith(sandbox + os.sep):
            rel = os.path.relpath(path, sandbox)
            if rel == ".snakemake" or rel.startswith(".snakemake" + os.sep):
                continue
            ok = {
                "open": _under(rel, inputs + outputs) or rel in _ancestors(outputs),
                "write": _under(rel, outputs),
                "list": rel in _ancestors(inputs + declared) or _under(rel, inputs + declared),
            }.get(kind, False)
            if not (ok or _temporary_of(rel, outputs)):
                out.add(f"{kind} {rel}")
        else:
            out.add(f"{kind} {path} (outside the sandbox)")
    return sorted(out)


def run(jobdir):
    with open(os.path.join(jobdir, "jobscript.sh")) as fh:
        text = fh.read()
    props = properties(text)
    m = CD.search(text)
    if not m:
        return _finish(jobdir, "failed", "no 'cd WORKDIR && ' in the jobscript")
    workdir = os.path.realpath(shlex.split(m.group("dir"))[0])
    sandbox = os.path.join(os.path.realpath(jobdir), "sandbox")
    os.makedirs(sandbox)
    for f in props.get("input", []):
        if not os.path.isabs(f):
            _copy(os.path.join(workdir, f), os.path.join(sandbox, f))
    before = _files(sandbox)
    script = os.path.join(jobdir, "jobscript.sandbox.sh")
    with open(script, "w") as fh:
        fh.write(text[: m.start()] + f"cd {shlex.quote(sandbox)} && " + text[m.end() :])
    audit = os.path.join(jobdir, "audit.log")
    env = dict(
        os.environ,
        LOCAL_CLUSTER_AUDIT=audit,
        LOCAL_CLUSTER_WORKDIR=workdir,
        PYTHONPATH=os.pathsep.join(filter(None, [AUDIT, os.environ.get("PYTHONPATH")])),
    )
    rc = subprocess.call(["sh", script], cwd=sandbox, env=env)
    sys.stdout.flush()
    made = sorted(_files(sandbox) - before)
    for f in made:
        _copy(os.path.join(sandbox, f), os.path.join(workdir, f))
    with open(os.path.join(jobdir, "log.txt")) as fh:  # the job's own log names its benchmark file
        benchmarks = re.findall(r"^\s+benchmark: (\S+)$", fh.read(), re.M)
    lines = open(audit).readlines() if os.path.exists(audit) else []
    extra = undeclared(props, made, lines, benchmarks, sandbox, workdir)
    with open(os.path.join(jobdir, "undeclared.txt"), "w") as fh:
        fh.write("".join(e + "\n" for e in extra))
    missing = [f for f in props.get("output", []) if not os.path.exists(os.path.join(workdir, f))]
    if rc != 0:
        return _finish(jobdir, "failed", f"job exited with status {rc}")
    if missing:
        return _finish(jobdir, "failed", f"declared outputs not made: {missing}")
    shutil.rmtree(sandbox, ignore_errors=True)
    return _finish(jobdir, "success")


def _finish(jobdir, status, why=""):
    if why:
        print(f"local-cluster: {why}", flush=True)
    tmp = os.path.join(jobdir, "status.tmp")
    with open(tmp, "w") as fh:
        fh.write(status)
    os.replace(tmp, os.path.join(jobdir, "status"))


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--run":
        run(sys.argv[2])
    elif len(sys.argv) == 2:
        submit(sys.argv[1])
    else:
        sys.exit(__doc__)
