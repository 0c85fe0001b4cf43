"""HDF5 artifacts: one file per unit of work, written atomically, with provenance.

Each artifact holds named datasets and attributes: the parameters that made it, the package
version and the SHA-256 digests of its input files. A file is written under a temporary name
in the same folder and renamed when complete, so a killed job never leaves a half-written
artifact under the final name.
"""

import hashlib
import json
import os
import tempfile

import h5py
import numpy as np

from . import __version__
from .errors import InputError


def file_digest(path, chunk=1 << 20):
    """SHA-256 hex digest of a file."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(chunk), b""):
            h.update(block)
    return h.hexdigest()


def write_artifact(path, datasets, params=None, inputs=(), compression=None):
    """Write ``datasets`` (name -> array) to ``path`` atomically.

    Attributes: ``params`` (stored as JSON and one attribute per scalar), ``pcgau_version``,
    and ``inputs`` (JSON: input path, as given, -> SHA-256).
    """
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=".h5", dir=folder)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; give the file the usual mode
    try:
        with h5py.File(tmp, "w") as f:
            for name, value in datasets.items():
                value = np.asarray(value)
                kw = {"compression": compression} if compression and value.size > 1024 else {}
                f.create_dataset(name, data=value, **kw)
            params = dict(params or {})
            f.attrs["params"] = json.dumps(params, sort_keys=True, default=_jsonable)
            for key, val in params.items():
                if isinstance(val, (int, float, str, bool, np.integer, np.floating)):
                    f.attrs[f"param.{key}"] = val
            f.attrs["pcgau_version"] = __version__
            f.attrs["inputs"] = json.dumps({os.fspath(p): file_digest(p) for p in inputs}, sort_keys=True)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _jsonable(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return str(value)


def read_artifact(path, required=()):
    """Read all datasets and the parameters of an artifact.

    Returns (datasets: dict name -> ndarray, params: dict). An unreadable file, or one that
    lacks a ``required`` dataset, raises :class:`InputError` naming the path and how to
    rebuild it.
    """
    path = os.fspath(path)
    hint = f"delete it and rerun (snakemake --forcerun {path}) to rebuild it"
    try:
        with h5py.File(path, "r") as f:
            missing = [r for r in required if r not in f]
            if missing:
                raise InputError(path, f"artifact lacks dataset(s) {', '.join(missing)}; {hint}")
            data = {name: f[name][()] for name in f.keys() if isinstance(f[name], h5py.Dataset)}
            params = json.loads(f.attrs.get("params", "{}"))
    except InputError:
        raise
    except FileNotFoundError:
        raise InputError(path, "no such artifact") from None
    except (OSError, ValueError) as exc:
        raise InputError(path, f"unreadable or corrupted HDF5 artifact ({' '.join(str(exc).split())[:120]}); {hint}") from None
    return data, params


def describe_artifact(path):
    """Lines describing an artifact: datasets with shape and dtype, then every attribute."""
    lines = [path]
    try:
        with h5py.File(path, "r") as f:
            lines.append("datasets:")
            f.visititems(lambda name, obj: lines.append(f"  {name}  {obj.shape}  {obj.dtype}") if isinstance(obj, h5py.Dataset) else None)
            lines.append("attributes:")
            for key in sorted(f.attrs):
                val = f.attrs[key]
                if key in ("params", "inputs"):
                    val = json.dumps(json.loads(val), indent=None, sort_keys=True)
                lines.append(f"  {key} = {val}")
    except (OSError, ValueError) as exc:
        raise InputError(path, f"unreadable or corrupted HDF5 artifact ({' '.join(str(exc).split())[:120]})") from None
    return lines
