"""Reading triangle meshes from files: every problem one :class:`~pcgau.errors.InputError` naming the file.

A mesh is a pair of arrays ``V`` (n, 3) float64 and ``F`` (m, 3) int64. Vertex count and
order are those of the file, exactly: ground truth is given by vertex index.
"""

import os
import re

import numpy as np

from ..errors import InputError, MeshNote, counted, warn_mesh
from .cloud import NO_FACES, is_cloud
from .mesh import normalize_area, validate_mesh

CLOUD_EXTENSIONS = (".xyz", ".txt")
"""Point clouds as text: one point a line, its first three numbers x y z (further columns, such
as normals or colours, are ignored; ``#`` comments and blank lines skipped)."""
MESH_EXTENSIONS = (".off", ".ply", ".obj", ".stl", ".mat") + CLOUD_EXTENSIONS


def load_mesh(path, normalize=False, check=True, warn=True):
    """Read a triangle mesh or a point cloud.

    ``.off .ply .obj .stl`` files (read by pymeshlab; polygons are triangulated) and MATLAB
    ``.mat`` files holding a struct (or top-level variables) with ``VERT``/``TRIV`` or
    ``X, Y, Z``/``TRIV`` (1-based faces), as the method's reference code stores them. A point
    cloud (``F`` of shape (0, 3), :mod:`pcgau.geometry.cloud`): a ``.off``, ``.ply`` or ``.obj``
    file without faces, or a ``.xyz``/``.txt`` file of ``x y z`` lines (:data:`CLOUD_EXTENSIONS`).

    Every problem is an :class:`InputError` naming the file: a missing, empty or unreadable
    file, an unsupported extension, content of another format than the extension says (an
    OBJ file named ``.off``), binary garbage, and anything pymeshlab would otherwise drop
    silently on reading (vertices with NaN or infinite coordinates, faces indexing missing
    vertices or repeating one, STL facets with non-finite corners). Vertex count and order
    are those of the file, so that ground truth given by vertex index stays valid; nothing
    is repaired, merged or dropped. With ``check`` the mesh must also pass
    :func:`validate_mesh`, which refuses what the method cannot use and warns once
    (:class:`~pcgau.errors.MeshWarning` naming the file) about what it can although it is
    unusual: a self-contact (two vertices at one position) or non-manifold edges; a mesh file
    without faces gets one :class:`~pcgau.errors.MeshNote` (:func:`faceless_note`: it is read as a point cloud).

    Parameters
    ----------
    path : str or path-like
    normalize : bool
        Scale (no translation) to unit total area.
    check : bool
        Run :func:`validate_mesh` (finite coordinates, valid faces, no isolated vertex, no
        zero-area triangle, no cut seam).
    warn : bool
        Issue the :class:`~pcgau.errors.MeshWarning`: :func:`validate_mesh`'s, and the
        :class:`~pcgau.errors.MeshNote` of a mesh file without faces (:func:`faceless_note`; with ``check``).

    Returns
    -------
    V : (n, 3) float64
    F : (m, 3) int64
    """
    path = os.fspath(path)
    ext = _check_mesh_file(path)
    V, F = _read_mesh(path, ext)
    if check:
        validate_mesh(V, F, path, warn=warn)
        note = faceless_note(path, F)
        if note and warn:
            warn_mesh(path, note, MeshNote)
    if normalize:
        V = normalize_area(V, F)
    return V, F


def faceless_note(path, F):
    """The one-line note of a mesh file (``.off``, ``.ply``, ``.obj``) read without faces: it is
    read as a point cloud. None for a mesh with faces and for a ``.xyz``/``.txt`` file (a
    cloud by its format, :data:`CLOUD_EXTENSIONS`)."""
    ext = os.path.splitext(os.fspath(path))[1].lower()
    if not is_cloud(F) or ext in CLOUD_EXTENSIONS:
        return None
    return "no faces; read as a point cloud"


def _check_mesh_file(path):
    """Refuse (:class:`InputError`) a path that is not a readable, non-empty file whose extension
    pcgau reads and whose content is of that format; returns the extension in lower case."""
    if os.path.isdir(path):
        raise InputError(path, "is a directory, not a mesh file")
    if not os.path.isfile(path):
        raise InputError(path, "no such file")
    if not os.access(path, os.R_OK):
        raise InputError(path, "cannot read (permission denied)")
    if os.path.getsize(path) == 0:
        raise InputError(path, "empty file")
    ext = os.path.splitext(path)[1].lower()
    content = sniff_format(path)
    if ext not in MESH_EXTENSIONS:
        hint = f"; its content looks like {content.upper()}: rename it to .{content}" if content else ""
        what = f"unsupported extension {ext!r}" if ext else "no file extension"
        raise InputError(path, f"{what} (pcgau reads {' '.join(MESH_EXTENSIONS)}){hint}")
    if content is not None and content != ext[1:]:
        raise InputError(path, f"named {ext} but its content is {content.upper()}: rename it to .{content}")
    return ext


def _read_mesh(path, ext):
    """V, F of a file that passed :func:`_check_mesh_file`: MATLAB files by scipy, plain OFF
    files here (:func:`pcgau.geometry.meshfile.read_plain_off`), the others by pymeshlab, refusing what
    pymeshlab would drop or renumber."""
    if ext == ".mat":
        return _load_mat(path)
    if ext in CLOUD_EXTENSIONS:
        return _load_points(path), NO_FACES
    from .meshfile import check_face_indices, read_plain_off

    plain = read_plain_off(path) if ext == ".off" else None
    if plain is not None:
        return plain

    declared = _declared_counts(path, ext)
    check_face_indices(path, ext, declared)  # pymeshlab would crash on a vertex the file does not have
    V, F = _load_pymeshlab(path, ext)
    _check_nothing_dropped(path, V, F, declared)
    return V, F


def sniff_format(path):
    """The format a file's first bytes announce: ``off``, ``ply``, ``obj``, ``stl``, ``mat`` or None.

    OFF and PLY by their header keyword, MATLAB by its ``MATLAB`` text header, binary STL by
    its size (84 + 50 bytes per facet), ASCII STL by ``solid`` ... ``facet``, OBJ by ``v``
    lines among its first lines. None for anything else (garbage, an unknown format).
    """
    size = os.path.getsize(path)
    with open(path, "rb") as fh:
        head = fh.read(1 << 14)
    if head.startswith(b"MATLAB"):
        return "mat"
    if head.startswith(b"ply"):
        return "ply"
    if len(head) >= 84 and 84 + 50 * int.from_bytes(head[80:84], "little") == size:
        return "stl"
    text = head.decode("latin-1")
    lines = [ln.strip() for ln in text.splitlines()[:200]]
    lines = [ln for ln in lines if ln and not ln.startswith("#")]
    if not lines:
        return None
    if re.fullmatch(r"(ST)?C?N?4?n?OFF", lines[0].split()[0]):
        return "off"
    if lines[0].startswith("solid") and "facet" in text:
        return "stl"
    if lines[0].split()[0] in OBJ_KEYWORDS and any(ln.startswith(("v ", "v\t")) for ln in lines):
        return "obj"
    return None


OBJ_KEYWORDS = {
    "v",
    "vt",
    "vn",
    "vp",
    "f",
    "l",
    "p",
    "o",
    "g",
    "s",
    "mtllib",
    "usemtl",
    "cstype",
    "deg",
    "curv",
    "surf",
    "parm",
    "end",
}


def _load_pymeshlab(path, ext):
    import pymeshlab

    ms = pymeshlab.MeshSet()
    cwd = os.getcwd()
    try:
        ms.load_new_mesh(os.path.abspath(path))
    except Exception as exc:  # pymeshlab raises its own PyMeshLabException
        msg = " ".join(str(exc).split()) or type(exc).__name__
        details = msg.rsplit("Error details:", 1)[-1].strip() if "Error details:" in msg else msg
        raise InputError(path, f"cannot read mesh: not a valid {ext[1:].upper()} file ({details})") from None
    finally:
        os.chdir(cwd)  # pymeshlab moves to the file's folder and stays there when loading fails
    m = ms.current_mesh()
    V = np.ascontiguousarray(m.vertex_matrix(), dtype=np.float64)
    F = np.ascontiguousarray(m.face_matrix(), dtype=np.int64)
    if V.shape[0] == 0:
        raise InputError(path, "no vertices")
    return V, F if F.shape[0] else NO_FACES  # no faces: a point cloud


def _declared_counts(path, ext):
    """Vertex and face counts a file declares: OFF and PLY headers, OBJ ``v``/``f`` lines, STL
    facets (binary count or ASCII ``facet`` lines; no vertex count: STL corners are merged).

    Returns (n, m) with n None for STL, or None for formats (binary OFF ...) that declare no
    counts.
    """
    with open(path, "rb") as fh:
        if ext == ".obj":
            heads = [line.lstrip()[:2] for line in fh]
            return heads.count(b"v ") + heads.count(b"v\t"), heads.count(b"f ") + heads.count(b"f\t")
        if ext == ".stl":
            count = int.from_bytes(fh.read(84)[80:84], "little")
            if 84 + 50 * count == os.path.getsize(path):  # binary
                return None, count
            fh.seek(0)
            return None, sum(line.lstrip().startswith(b"facet") for line in fh)
        head = fh.read(1 << 16).decode("latin-1").split("end_header")[0]
    lines = [ln.split() for ln in head.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if ext == ".off" and lines and re.fullmatch(r"(ST)?C?N?OFF", lines[0][0]) and "BINARY" not in lines[0]:
        counts = lines[0][1:] or (lines[1] if len(lines) > 1 else [])
        if len(counts) >= 2 and all(c.isdigit() for c in counts[:2]):
            return int(counts[0]), int(counts[1])
    if ext == ".ply":
        elements = {ln[1]: ln[2] for ln in lines if len(ln) == 3 and ln[0] == "element" and ln[2].isdigit()}
        if "vertex" in elements and "face" in elements:
            return int(elements["vertex"]), int(elements["face"])
    return None


def _check_nothing_dropped(path, V, F, declared):
    """Refuse a file whose vertices or faces pymeshlab silently dropped on reading.

    pymeshlab skips vertices with NaN or infinite coordinates (renumbering the others),
    faces that index missing vertices or repeat a vertex, and STL facets with such corners;
    ground truth is given by vertex index, so such a file is an error rather than a silently
    different mesh.
    """
    if declared is None:
        return
    n, m = declared
    if n is None:  # STL: facets only
        if F.shape[0] < m:
            raise InputError(
                path, f"{m - F.shape[0]} of {m} facets have NaN or infinite coordinates or repeat a corner"
            )
        return
    if V.shape[0] != n:
        raise InputError(path, f"NaN or infinite coordinates at {n - V.shape[0]} of {counted(n, 'vertex', 'vertices')}")
    if F.shape[0] < m:
        raise InputError(path, f"{m - F.shape[0]} of {m} faces index vertices outside 0..{n - 1} or repeat a vertex")


def _load_mat(path):
    import warnings

    import scipy.io

    try:
        with warnings.catch_warnings():  # the shared FAUST .mat files repeat a variable named "None"
            warnings.simplefilter("ignore", scipy.io.matlab.MatReadWarning)
            data = scipy.io.loadmat(path, squeeze_me=True, struct_as_record=False)
    except Exception as exc:
        raise InputError(path, f"cannot read MATLAB file ({' '.join(str(exc).split())})") from None
    candidates = [data] + [v for k, v in data.items() if not k.startswith("__")]
    for c in candidates:
        get = (lambda key, c=c: c.get(key)) if isinstance(c, dict) else (lambda key, c=c: getattr(c, key, None))
        tri = get("TRIV")
        if tri is None:
            continue
        vert = get("VERT")
        if vert is None and all(get(a) is not None for a in "XYZ"):
            vert = np.column_stack([np.ravel(get(a)) for a in "XYZ"])
        if vert is None:
            continue
        try:
            V, F = np.asarray(vert, dtype=np.float64), np.asarray(tri, dtype=np.float64)
        except (TypeError, ValueError):
            raise InputError(path, "VERT (or X, Y, Z) and TRIV must be numeric arrays") from None
        V, F = (V.reshape(1, 3) if V.shape == (3,) else V), (F.reshape(1, 3) if F.shape == (3,) else F)
        for label, A in (("VERT", V), ("TRIV", F)):
            if A.ndim != 2 or A.shape[1] != 3 or A.shape[0] == 0:
                raise InputError(path, f"{label} must be an (n, 3) array, got shape {A.shape}")
        if not (np.isfinite(F).all() and (F == np.round(F)).all() and F.min() >= 1):
            raise InputError(path, "TRIV must hold 1-based integer vertex indices")
        return V, F.astype(np.int64) - 1
    raise InputError(path, "no struct with VERT/TRIV or X,Y,Z/TRIV found")


def _load_points(path):
    """The points (n, 3) float64 of a ``.xyz``/``.txt`` file: the first three numbers of each line."""
    rows = []
    with open(path, "rb") as fh:
        for number, line in enumerate(fh, 1):
            fields = line.split(b"#", 1)[0].split()
            if not fields:
                continue
            try:
                rows.append([float(x) for x in fields[:3]])
            except ValueError:
                rows = None
            if rows is None or len(rows[-1]) < 3:
                raise InputError(path, f"line {number}: not a point (x y z numbers expected)")
    if not rows:
        raise InputError(path, "no points")
    return np.array(rows, dtype=np.float64)
