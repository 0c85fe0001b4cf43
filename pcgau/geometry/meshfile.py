"""Checks of a mesh file's face indices before pymeshlab reads it: its OBJ and OFF readers
corrupt memory on a face that names a vertex the file does not have, and the process then dies
(a segmentation fault, at once or later) instead of raising. Seen on a truncated OBJ whose first
``v`` line lost its ``v``, and on an OFF face with index 507 in a 500-vertex file (a worker of
the test suite died on it once on 2026-12-16; 20 lone processes on the same file did not)."""

import re
import warnings

import numpy as np

from ..errors import InputError


def check_face_indices(path, ext, declared):
    """Refuse (:class:`InputError`, naming the line) a face of an ASCII OBJ or OFF file that
    refers to a vertex the file does not have. ``declared``: the file's ``(n, m)`` counts, or
    None when it declares none (then nothing is checked)."""
    if declared is None or declared[0] is None:
        return
    if ext == ".obj":
        _check_obj(path, declared[0])
    elif ext == ".off":
        _check_off(path, *declared)


def _out_of_range(path, number, i, n):
    return InputError(
        path, f"line {number}: a face refers to vertex {i}, but the file has {n} vertices (truncated or corrupted?)"
    )


def _check_obj(path, n_total):
    """Indices are 1-based, or negative (relative to the vertices read so far); tokens that are
    not integers are left to pymeshlab."""
    n_seen = 0
    with open(path, "rb") as fh:
        for number, line in enumerate(fh, 1):
            head = line.lstrip()[:2]
            if head in (b"v ", b"v\t"):
                n_seen += 1
            elif head in (b"f ", b"f\t"):
                for token in line.split()[1:]:
                    try:
                        i = int(token.split(b"/")[0])
                    except ValueError:
                        continue
                    if not (1 <= i <= n_total or -n_seen <= i <= -1):
                        raise _out_of_range(path, number, i, n_total)


def _check_off(path, n, m):
    """The m face lines after the n vertex lines: ``c i_1 ... i_c [colour]``, 0-based indices."""
    with open(path, "rb") as fh:
        text = fh.read().decode("latin-1")
    lines = text.splitlines()
    if "#" in text or not all(map(len, map(str.strip, lines))):  # comments or blank lines: skip them
        rows = [(k, ln) for k, ln in enumerate(lines, 1) if ln.strip() and not ln.lstrip().startswith("#")]
    else:
        rows = list(enumerate(lines, 1))
    header = rows[0][1].split()
    start = 1 if len(header) > 1 and re.fullmatch(r"\d+", header[1]) else 2  # counts on the OFF line, or the next
    faces = rows[start + n : start + n + m]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            flat = np.fromstring(" ".join(ln for _, ln in faces), dtype=np.int64, sep=" ")
    except ValueError:  # a token that is not an integer (a colour, garbage): line by line below
        flat = None
    regular = flat is not None and len(faces) > 0 and flat.size % len(faces) == 0
    if regular:  # the usual file: every face line "c i_1 ... i_c" with the same c, parsed at once
        table = flat.reshape(len(faces), -1)
        regular = bool((table[:, 0] == table.shape[1] - 1).all())
    if regular:
        bad = np.flatnonzero(((table[:, 1:] < 0) | (table[:, 1:] >= n)).any(axis=1))
        if bad.size == 0:
            return
        faces = faces[bad[0] : bad[0] + 1]
    for number, line in faces:
        tokens = line.split()
        try:
            c = int(tokens[0])
            idx = np.array(tokens[1 : 1 + c], dtype=np.int64)
        except (ValueError, IndexError):
            continue  # not a face line pcgau can read: pymeshlab's own error names it
        bad = idx[(idx < 0) | (idx >= n)]
        if bad.size:
            raise _out_of_range(path, number, int(bad[0]), n)


def read_plain_off(path):
    """``(V, F)`` of a plain ASCII OFF file, read here without pymeshlab (whose import and plugin
    loading cost about 0.3 s a process, more than the file itself), or None for any other file.

    Plain: an ``OFF`` line, a line of counts ``n m [e]``, then exactly n lines of three finite
    coordinates and m lines ``3 i j k`` of valid, distinct vertex ids, and nothing else (blank
    lines only at the end); ``m = 0`` is a point cloud (F of shape (0, 3)). Everything else
    (comments, colours, normals, polygons, counts on the ``OFF`` line, a face that pymeshlab
    would drop) returns None and goes to pymeshlab, so that its errors and its reading stay the
    same; a plain file gives the same arrays either way.
    """
    with open(path, "rb") as fh:
        text = fh.read().decode("latin-1")
    if "#" in text:
        return None
    lines = text.rstrip().splitlines()
    if len(lines) < 2 or lines[0].strip() != "OFF":
        return None
    counts = lines[1].split()
    if len(counts) not in (2, 3) or not all(c.isdigit() for c in counts):
        return None
    n, m = int(counts[0]), int(counts[1])
    if n == 0 or len(lines) != 2 + n + m:
        return None
    vertex_lines, face_lines = lines[2 : 2 + n], lines[2 + n :]
    if any(len(ln.split()) != 3 for ln in vertex_lines) or any(len(ln.split()) != 4 for ln in face_lines):
        return None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            V = np.fromstring(" ".join(vertex_lines), dtype=np.float64, sep=" ")
            T = np.fromstring(" ".join(face_lines), dtype=np.int64, sep=" ")
    except ValueError:
        return None
    if V.size != 3 * n or T.size != 4 * m or not np.isfinite(V).all():
        return None
    V, T = V.reshape(n, 3), T.reshape(m, 4)
    F = np.ascontiguousarray(T[:, 1:])
    if m == 0:
        return V, F
    if (T[:, 0] != 3).any() or F.min() < 0 or F.max() >= n:
        return None
    if ((F[:, 0] == F[:, 1]) | (F[:, 1] == F[:, 2]) | (F[:, 0] == F[:, 2])).any():
        return None
    return V, F
