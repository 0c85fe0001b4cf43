"""HDF5 artifacts: one file per unit of work, written atomically, with provenance.

Each artifact holds named datasets and attributes: the parameters that made it
(``params``), the package version (``pcgau_version``, :data:`VERSION`), the versions of Python, numpy, scipy
and h5py (``environment``), the SHA-256 digests of its input files (``inputs``) and of each
of its own datasets (``datasets_sha256``). No attribute records a time or a host, so the same
inputs give the same attributes, and the same bytes, on every run.

A file is written under a temporary name in its folder (``.<stem>.tmp-<random><ext>``),
flushed to disk and renamed when complete, so a killed job never leaves a half-written
artifact under the final name; a later write of the same path removes the temporary files a
killed writer left. :func:`~pcgau.io.atomic.atomic_path` and :func:`~pcgau.io.atomic.atomic_dir`
do the same for other files (tables, figures, generated meshes).

Reading checks what can go wrong with a cached file: one that cannot be opened as HDF5
(truncated, garbage, empty), lacks an expected dataset, or whose data no longer match their
stored digests raises :class:`InputError` with one line naming the file and how to rebuild
it, never returns garbage.
"""

import hashlib
import json
import os
import platform
import re
from contextlib import contextmanager
from importlib import metadata

import h5py
import numpy as np

from ..errors import InputError
from .atomic import atomic_path

try:
    import tomllib
except ImportError:  # Python 3.10
    tomllib = None


#: while :func:`remember_digests` is active: file identity -> SHA-256 (see :func:`file_digest`)
_DIGESTS = None


@contextmanager
def remember_digests():
    """Within the block, :func:`file_digest` hashes each file once.

    For a workflow job (:func:`pcgau.workflow.job.one_line_errors`), whose inputs do not change
    while it runs and which records the same ones in an artifact per k: FAUST's 190 MB evaluation
    geodesics were hashed 9 times by a map job, 13 of its 22 s. A file is known by its identity
    (device, inode, size, modification and change times), so one written again is hashed again
    (except a rewrite in place to the same size within the same tick of the file clock, a few
    ms: a job's inputs are not rewritten while it runs, and its own artifacts are replaced by a
    rename, which gives a new inode).
    """
    global _DIGESTS
    outer = _DIGESTS
    if outer is None:
        _DIGESTS = {}
    try:
        yield
    finally:
        _DIGESTS = outer


def file_digest(path, chunk=1 << 20):
    """SHA-256 hex digest of a file (read once per file inside :func:`remember_digests`)."""
    key = None
    if _DIGESTS is not None:
        st = os.stat(path)
        key = (st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns)
        if key in _DIGESTS:
            return _DIGESTS[key]
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(chunk), b""):
            h.update(block)
    digest = h.hexdigest()
    if key is not None:
        _DIGESTS[key] = digest
    return digest


def array_digest(value):
    """SHA-256 hex digest of an array's dtype, shape and bytes (C order)."""
    a = np.asarray(value)
    h = hashlib.sha256(f"{a.dtype.str}{a.shape}".encode())
    if a.dtype.kind == "O":  # variable-length strings or bytes
        h.update(json.dumps(a.tolist(), default=repr).encode())
    elif a.size:  # no bytes to add for an empty array (a point cloud's faces)
        h.update(memoryview(np.ascontiguousarray(a)).cast("B"))
    return h.hexdigest()


DISTRIBUTION = __name__.partition(".")[0]  # this package's distribution name, as pip knows it


def package_version(root=None):
    """The version of the pcgau code that runs, read without importing the package.

    In a source tree (an editable install, or a checkout on ``PYTHONPATH``) it is the version
    in the ``pyproject.toml`` beside the package (``root``: the folder holding ``pcgau/``): the
    installed metadata may then be another copy's, or older than the file. Otherwise (a regular
    install) it is the installed distribution's, from :mod:`importlib.metadata`; ``"unknown"``
    when there is neither.
    """
    root = root or os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    version = _pyproject_version(os.path.join(root, "pyproject.toml"))
    if version is not None:
        return version
    try:
        return metadata.version(DISTRIBUTION)
    except metadata.PackageNotFoundError:
        return "unknown"


def _pyproject_version(path):
    """``project.version`` of the pyproject.toml at ``path`` if it is pcgau's, else None."""
    try:
        with open(path, "rb") as fh:
            text = fh.read().decode()
    except (OSError, UnicodeDecodeError):
        return None
    if tomllib is not None:
        try:
            project = tomllib.loads(text).get("project", {})
        except tomllib.TOMLDecodeError:
            return None
    else:  # the [project] table's name and version lines
        table = re.search(r"^\[project\]\s*$(.*?)(?=^\[|\Z)", text, re.M | re.S)
        project = dict(re.findall(r'^(name|version)\s*=\s*"([^"]*)"', table.group(1), re.M)) if table else {}
    return project.get("version") if project.get("name") == DISTRIBUTION else None


VERSION = package_version()
"""The version an artifact records (``pcgau_version``)."""


def rebuild_hint(path):
    """How to rebuild an artifact of the workflow (its path is a Snakemake target)."""
    return f"delete it or rerun snakemake with --forcerun {path}"


def environment():
    """Versions of the software that determines the numbers: Python, numpy, scipy, h5py."""
    env = {"python": platform.python_version()}
    for pkg in ("numpy", "scipy", "h5py"):
        try:
            env[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            env[pkg] = None
    return env


def write_artifact(path, datasets, params=None, inputs=(), compression=None):
    """Write ``datasets`` (name -> array) to ``path`` atomically.

    Attributes: ``params`` (stored as JSON and one attribute per scalar), ``pcgau_version``,
    ``environment`` (JSON: Python, numpy, scipy, h5py versions), ``inputs`` (JSON: input
    path, as given, -> SHA-256 of the file) and ``datasets_sha256`` (JSON: dataset name ->
    :func:`array_digest`, checked by :func:`read_artifact`). ``compression``: an HDF5 filter
    (``"gzip"``) for the datasets of more than 1024 values, with the byte shuffle that makes
    floats compress (the workflow's (n, q) geodesics by about a quarter); lossless, so the data
    and their digests are unchanged.

    A failure to write (full disk, no permission) raises :class:`InputError` naming ``path``;
    the file previously there, if any, is left unchanged.
    """
    path = os.fspath(path)
    inputs = {os.fspath(p): file_digest(p) for p in inputs}
    try:
        _write_h5(path, datasets, params, inputs, compression)
    except OSError as exc:
        raise InputError(
            path, f"cannot write ({exc.strerror or _h5_reason(exc)}); the file previously there, if any, is unchanged"
        ) from None


def _write_h5(path, datasets, params, inputs, compression):
    with atomic_path(path) as tmp:
        with h5py.File(tmp, "w") as f:
            digests = {}
            for name, value in datasets.items():
                value = np.asarray(value)
                kw = {"compression": compression, "shuffle": True} if compression and value.size > 1024 else {}
                f.create_dataset(name, data=value, **kw)
                digests[name] = array_digest(value)
            params = dict(params or {})
            f.attrs["params"] = json.dumps(params, sort_keys=True, default=_jsonable)
            for key, val in params.items():
                if isinstance(val, (int, float, str, bool, np.integer, np.floating)):
                    f.attrs[f"param.{key}"] = val
            f.attrs["pcgau_version"] = VERSION
            f.attrs["environment"] = json.dumps(environment(), sort_keys=True)
            f.attrs["inputs"] = json.dumps(inputs, sort_keys=True)
            f.attrs["datasets_sha256"] = json.dumps(digests, sort_keys=True)


def _jsonable(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return str(value)


# ----- reading ------------------------------------------------------------------------------------


def _h5_reason(exc):
    """The short reason of an h5py error: "Unable to ... (the reason)" -> "the reason"."""
    reason = " ".join(str(exc).split())
    inner = re.search(r"\(([^()]*)\)\s*$", reason)
    return (inner.group(1) if inner else reason)[:120]


def _open_error(path, exc, stage="open as HDF5"):
    reason = _h5_reason(exc)
    return InputError(path, f"unreadable or corrupted HDF5 artifact (cannot {stage}: {reason}); {rebuild_hint(path)}")


def _check_digests(path, f, data):
    """Raise :class:`InputError` if a dataset read does not match its stored digest."""
    stored = f.attrs.get("datasets_sha256")
    if stored is None:  # written before digests were stored
        return
    stored = json.loads(stored)
    bad = [name for name, value in data.items() if name in stored and array_digest(value) != stored[name]]
    gone = [name for name in stored if name not in f]
    if bad or gone:
        what = (
            f"data of dataset(s) {', '.join(bad)} differ from the digests stored when it was written"
            if bad
            else f"dataset(s) {', '.join(gone)} written with it are missing"
        )
        raise InputError(path, f"corrupted artifact: {what}; {rebuild_hint(path)}")


def read_artifact(path, required=(), verify=True):
    """Read all datasets and the parameters of an artifact.

    Returns (datasets: dict name -> ndarray, params: dict). A missing file, one that cannot be
    opened as HDF5, one that lacks a ``required`` dataset, or (``verify``) one whose datasets
    do not match their stored digests raises :class:`InputError`: one line with the path, the
    problem and how to rebuild the file.
    """
    path = os.fspath(path)
    if not os.path.exists(path):
        raise InputError(path, "no such artifact (run snakemake to build it)")
    stage = "open as HDF5"
    try:
        with h5py.File(path, "r") as f:
            stage = "read its contents"
            missing = [r for r in required if r not in f]
            if missing:
                raise InputError(
                    path, f"incomplete artifact: lacks dataset(s) {', '.join(missing)}; {rebuild_hint(path)}"
                )
            data = {name: f[name][()] for name in f.keys() if isinstance(f[name], h5py.Dataset)}
            if verify:
                _check_digests(path, f, data)
            params = json.loads(f.attrs.get("params", "{}"))
    except InputError:
        raise
    except (OSError, ValueError, KeyError) as exc:
        raise _open_error(path, exc, stage) from None
    return data, params


def verify_artifact(path):
    """None if every dataset of the artifact matches its stored digest, else the problem
    (one line); raises :class:`InputError` if it cannot be opened."""
    try:
        read_artifact(path)
    except InputError as exc:
        if "corrupted artifact" in exc.problem:
            return exc.problem.split(";")[0]
        raise
    return None


def describe_artifact(path):
    """Lines describing an artifact: datasets with shape and dtype, every attribute (the
    provenance), and whether the datasets match their stored digests."""
    path = os.fspath(path)
    lines = [path]
    try:
        with h5py.File(path, "r") as f:
            lines.append("datasets:")
            f.visititems(
                lambda name, obj: (
                    lines.append(f"  {name}  {obj.shape}  {obj.dtype}") if isinstance(obj, h5py.Dataset) else None
                )
            )
            lines.append("attributes:")
            for key in sorted(f.attrs):
                val = f.attrs[key]
                if key in ("params", "inputs", "environment", "datasets_sha256"):
                    val = json.dumps(json.loads(val), indent=None, sort_keys=True)
                lines.append(f"  {key} = {val}")
            has_digests = "datasets_sha256" in f.attrs
    except (OSError, ValueError, KeyError) as exc:
        raise _open_error(path, exc) from None
    if has_digests:
        problem = verify_artifact(path)
        lines.append(f"integrity: {problem}" if problem else "integrity: every dataset matches its stored SHA-256")
    else:
        lines.append("integrity: no stored digests (written by an older pcgau)")
    return lines
