"""Atomic writing: a file (or several, or a folder of them) is written under a temporary name
beside its final one, flushed to disk and renamed when complete, so that a killed job never
leaves a half-written file under the final name; the next writer of the same path removes what
a killed one left. Used for every artifact, table, figure and generated mesh."""

import glob
import os
import secrets
import shutil
from contextlib import ExitStack, contextmanager


def _temp_parts(path):
    folder, name = os.path.split(os.path.abspath(os.fspath(path)))
    stem, ext = os.path.splitext(name)
    return folder, f".{stem}.tmp-", ext


def _temp_path(path):
    """A fresh temporary name beside ``path`` (same extension, so writers that go by the
    extension, like matplotlib, still work); stale ones of the same path are removed first."""
    folder, prefix, ext = _temp_parts(path)
    os.makedirs(folder, exist_ok=True)
    _remove_stale(path)
    return os.path.join(folder, f"{prefix}{secrets.token_hex(4)}{ext}")


def _remove_stale(path):
    """Remove what a killed writer of ``path`` left: its temporary files or folders. Only one
    writer of a path runs at a time (Snakemake locks its outputs), so any is stale."""
    folder, prefix, ext = _temp_parts(path)
    for old in glob.glob(os.path.join(glob.escape(folder), glob.escape(prefix) + "*" + glob.escape(ext))):
        if os.path.isdir(old) and not os.path.islink(old):
            shutil.rmtree(old, ignore_errors=True)
        else:
            try:
                os.unlink(old)
            except FileNotFoundError:
                pass


def _fsync(path):
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _publish(tmp, path):
    """Flush ``tmp`` to disk and rename it to ``path``."""
    _fsync(tmp)
    os.replace(tmp, path)


def _sync_folder(folder):
    try:
        _fsync(folder)
    except OSError:  # some file systems cannot fsync a directory; the rename is still atomic
        pass


@contextmanager
def atomic_path(path):
    """A temporary path to write ``path`` through: renamed to ``path`` when the block ends
    without error, removed otherwise.

        with atomic_path("results/figures/x.png") as tmp:
            fig.savefig(tmp)
    """
    path = os.fspath(path)
    tmp = _temp_path(path)
    try:
        yield tmp
        _publish(tmp, path)
        _sync_folder(os.path.dirname(os.path.abspath(path)))
    finally:
        if os.path.lexists(tmp):
            os.unlink(tmp)


@contextmanager
def atomic_paths(paths):
    """:func:`atomic_path` for several files written together (a figure and its PDF): a list
    of temporary paths, each renamed to its file when the block ends without error (each rename
    atomic), all removed otherwise.

        with atomic_paths(["x.png", "x.pdf"]) as (png, pdf):
            ...
    """
    with ExitStack() as stack:
        yield [stack.enter_context(atomic_path(p)) for p in paths]


@contextmanager
def atomic_dir(folder, name):
    """A temporary folder inside ``folder`` to write several files into; when the block ends
    without error each file is renamed into ``folder`` (each rename is atomic, so every file
    under its final name is complete), otherwise the temporary folder is removed. ``name``
    identifies the writer, so that what a killed one left is removed by the next.
    """
    folder = os.fspath(folder)
    marker = os.path.join(folder, name)
    tmp = _temp_path(marker)
    os.mkdir(tmp)
    try:
        yield tmp
        for entry in sorted(os.listdir(tmp)):
            _publish(os.path.join(tmp, entry), os.path.join(folder, entry))
        _sync_folder(folder)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
