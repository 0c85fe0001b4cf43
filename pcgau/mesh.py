"""Triangle meshes: loading, validation, unit-area normalization, mass and stiffness.

A mesh is a pair of arrays ``V`` (n, 3) float64 and ``F`` (m, 3) int64. Vertex count and
order are those of the file, exactly: ground truth is given by vertex index.
"""

import hashlib
import os
import re
import sys
import warnings

import numpy as np
import scipy.sparse as sp

from .errors import InputError, MeshWarning

MESH_EXTENSIONS = (".off", ".ply", ".obj", ".stl", ".mat")


def load_mesh(path, normalize=False, check=True, warn=True):
    """Read a triangle mesh.

    ``.off .ply .obj .stl`` files (read by pymeshlab; polygons are triangulated) and MATLAB
    ``.mat`` files holding a struct (or top-level variables) with ``VERT``/``TRIV`` or
    ``X, Y, Z``/``TRIV`` (1-based faces), as the method's reference code stores them.

    Every problem is an :class:`InputError` naming the file: a missing, empty or unreadable
    file, an unsupported extension, content of another format than the extension says (an
    OBJ file named ``.off``), binary garbage, and anything pymeshlab would otherwise drop
    silently on reading (vertices with NaN or infinite coordinates, faces indexing missing
    vertices or repeating one, STL facets with non-finite corners). Vertex count and order
    are those of the file, so that ground truth given by vertex index stays valid; nothing
    is repaired, merged or dropped. With ``check`` the mesh must also pass
    :func:`validate_mesh`, which refuses what the method cannot use and warns once
    (:class:`~pcgau.errors.MeshWarning` naming the file) about what it can although it is
    unusual: a self-contact (two vertices at one position) or non-manifold edges.

    Parameters
    ----------
    path : str or path-like
    normalize : bool
        Scale (no translation) to unit total area.
    check : bool
        Run :func:`validate_mesh` (finite coordinates, valid faces, no isolated vertex, no
        zero-area triangle, no cut seam).
    warn : bool
        Let :func:`validate_mesh` issue its :class:`~pcgau.errors.MeshWarning`.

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
    if normalize:
        V = normalize_area(V, F)
    return V, F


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
    files here (:func:`pcgau.meshfile.read_plain_off`), the others by pymeshlab, refusing what
    pymeshlab would drop or renumber."""
    if ext == ".mat":
        return _load_mat(path)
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
    if F.shape[0] == 0:
        raise InputError(path, "no triangles (a point cloud is not a mesh)")
    return V, F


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
        raise InputError(path, f"{n - V.shape[0]} of {n} vertices have NaN or infinite coordinates")
    if F.shape[0] < m:
        raise InputError(path, f"{m - F.shape[0]} of {m} faces index vertices outside 0..{n - 1} or repeat a vertex")


def _load_mat(path):
    import scipy.io

    try:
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


def _triangle_keys(F):
    """Each triangle as its sorted vertex ids, one opaque 24-byte key per face."""
    T = np.ascontiguousarray(np.sort(np.asarray(F, dtype=np.int64), axis=1))
    return T.view(np.dtype((np.void, 3 * 8))).ravel()


def connectivity_digest(F):
    """A digest of the set of triangles of ``F``, each as its set of vertex ids: equal for
    meshes of one connectivity, whatever the order of the faces and of the corners in each
    (TOSCA's centaurs list 1-2% of theirs in another order)."""
    return hashlib.sha256(np.sort(_triangle_keys(F)).tobytes()).hexdigest()[:16]


def shared_triangles(F1, F2):
    """Share of the triangles (as sets of vertex ids) of the longer of two face lists that the
    other has too: 1 for one connectivity; about 0 for two meshes whose vertex orders are
    unrelated (then ``identity`` is no correspondence)."""
    k1, k2 = np.unique(_triangle_keys(F1)), np.unique(_triangle_keys(F2))
    return len(np.intersect1d(k1, k2, assume_unique=True)) / max(len(k1), len(k2))


IDENTITY_MIN_SHARED = 0.5  # below this share of common triangles, identity is refused


def face_areas(V, F):
    """Area of each triangle, (m,) float64."""
    return 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1)


def validate_mesh(V, F, name=None, warn=None):
    """Raise :class:`InputError` naming ``name`` if the mesh cannot be used by the method;
    warn once (:class:`MeshWarning`) about what it can use although it is unusual.

    Nothing is repaired: correspondences index the file's vertices, so dropping or merging
    vertices would silently shift every ground-truth index.

    Refused, because the method's numbers are not defined (or wrong) there:

    - fewer than one triangle, or arrays of the wrong shape;
    - NaN or infinite coordinates;
    - faces indexing vertices outside ``0..n-1``;
    - isolated vertices (used by no triangle): they have no area (zero lumped mass, so the
      mass matrix is singular), no Laplacian row and no geodesic distance to the rest;
    - zero-area triangles: their cotangent weights are infinite or NaN (0/0);
    - a cut seam: boundary edges that coincide pairwise with other boundary edges (both
      copies of a vertex on the boundary, as in a UV-seam export or a triangle soup). The
      surface is cut there: geodesics cannot cross the seam, the Laplacian sees a boundary,
      and the geodesic errors measured across it are wrong (on a FAUST shape, a 53-edge
      seam changes the first 60 LB eigenvalues by 10% on average and makes distances
      across it up to 30 times too long).

    Accepted with one :class:`MeshWarning` (a line naming the mesh and the counts):

    - vertices at the position of another vertex that do not make a seam: a self-contact
      (the surface touches itself, as in the remeshed FAUST ``tr_reg_007``); every
      copy keeps its triangles, and the mesh is the surface as it is;
    - non-manifold edges (shared by more than two triangles): the cotangent Laplacian sums
      the cotangents of all the triangles on the edge, and the edge graph of the geodesics
      is unchanged.

    Accepted silently: open boundaries (holes; the cotangent Laplacian then has natural,
    Neumann, boundary conditions), non-manifold vertices (bow-ties), near-degenerate but
    non-zero triangles. Connectivity is checked separately (:func:`check_connected`).

    Parameters
    ----------
    V : (n, 3) float, F : (m, 3) int
    name : str, the file (or label) the messages name; ``"mesh"`` when None
    warn : bool or None
        Issue the :class:`MeshWarning`. None (the default) warns when ``name`` is given:
        the bases validate their arrays without a name and stay silent, so that a mesh
        loaded by :func:`load_mesh` is warned about once.

    Returns
    -------
    The warning's text without the name (``"2 vertices share a position ...; accepted,
    nothing merged"``), or None when the mesh is unremarkable.
    """
    label = "mesh" if name is None else name
    V, F = np.asarray(V), np.asarray(F)
    _check_usable(label, V, F)
    found = _unusual(label, V, F)  # (what was found, what was not done about it); a cut seam raises
    if not found:
        return None
    problem = f"{'; '.join(note for note, _ in found)}; accepted, nothing {' or '.join(done for _, done in found)}"
    if warn or (warn is None and name is not None):
        warnings.warn(MeshWarning(label, problem), stacklevel=_outside_pcgau())
    return problem


def _check_usable(label, V, F):
    """Refuse (:class:`InputError` naming ``label``) what :func:`validate_mesh` refuses, but a cut
    seam: arrays of the wrong shape, non-finite coordinates, faces indexing missing vertices,
    isolated vertices and zero-area triangles."""
    if V.ndim != 2 or V.shape[1] != 3 or V.shape[0] == 0:
        raise InputError(label, f"vertices must be an (n, 3) array, got shape {V.shape}")
    if F.ndim != 2 or F.shape[1] != 3 or F.shape[0] == 0:
        raise InputError(label, f"faces must be an (m, 3) array of triangles, got shape {F.shape}")
    bad = ~np.isfinite(V).all(axis=1)
    if bad.any():
        raise InputError(
            label, f"{int(bad.sum())} vertices have NaN or infinite coordinates (first: {int(np.argmax(bad))})"
        )
    if F.min() < 0 or F.max() >= V.shape[0]:
        raise InputError(
            label, f"faces index vertices outside 0..{V.shape[0] - 1} (min {int(F.min())}, max {int(F.max())})"
        )
    used = np.zeros(V.shape[0], bool)
    used[F.ravel()] = True
    if not used.all():
        raise InputError(
            label,
            f"{int((~used).sum())} vertices belong to no triangle (first: {int(np.argmax(~used))}); "
            "they have no area (zero lumped mass: the mass matrix is singular) and no distance to "
            "the rest, so neither basis is defined there (pcgau removes nothing: ground truth indexes "
            "the file's vertices)",
        )
    areas = face_areas(V, F)
    tol = 1e-14 * max(float(np.median(areas)), np.finfo(float).tiny)
    if (areas <= tol).any():
        raise InputError(
            label,
            f"{int((areas <= tol).sum())} degenerate (zero-area) triangles (first: {int(np.argmax(areas <= tol))}): "
            "their cotangent weights are infinite",
        )


def _unusual(label, V, F):
    """What :func:`validate_mesh` accepts with a warning, as a list of (note, what pcgau did not
    do about it): vertices sharing a position (self-contact; refused by :func:`_check_no_seam`
    when they make a cut seam) and non-manifold edges. Empty when the mesh is unremarkable."""
    found = []
    n = V.shape[0]
    E = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    keys, counts = np.unique(E[:, 0] * n + E[:, 1], return_counts=True)  # 1-D: faster than rows
    edges = np.column_stack([keys // n, keys % n])
    _, position, shared = np.unique(V, axis=0, return_inverse=True, return_counts=True)
    position = position.ravel()  # vertex -> id of its position
    coincident = np.flatnonzero(shared[position] > 1)
    if coincident.size:
        _check_no_seam(label, edges[counts == 1], position)
        i = int(coincident[0])
        j = int(coincident[(position[coincident] == position[i]) & (coincident != i)][0])
        found.append(
            (
                f"{coincident.size} vertices share a position with another vertex (self-contact, e.g. {i} and {j})",
                "merged",
            )
        )
    many = counts > 2
    if many.any():
        a, b = edges[np.argmax(many)]
        found.append(
            (f"{int(many.sum())} non-manifold edges (shared by more than two triangles, e.g. {a}-{b})", "removed")
        )
    return found


def _check_no_seam(name, boundary, position):
    """Refuse boundary edges that lie on other boundary edges (a cut seam).

    ``boundary``: (b, 2) vertex pairs; ``position``: (n,) position id of each vertex.
    """
    if not len(boundary):
        return
    ends = np.sort(position[boundary], axis=1)
    _, group, size = np.unique(ends, axis=0, return_inverse=True, return_counts=True)
    group = group.ravel()
    on_seam = np.flatnonzero(size[group] > 1)
    if not on_seam.size:
        return
    e = on_seam[0]
    other = on_seam[(group[on_seam] == group[e]) & (on_seam != e)][0]
    (a, b), (c, d) = boundary[e], boundary[other]
    if position[c] != position[a]:
        c, d = d, c
    raise InputError(
        name,
        f"the surface is cut along a seam: {on_seam.size} boundary edges lie on other boundary edges "
        f"(e.g. edge {a}-{b} on edge {c}-{d}), as in a UV-seam export or a triangle soup; geodesics "
        "cannot cross the seam and the Laplacian sees a boundary there, so distances, bases and "
        "errors near it are wrong (pcgau merges nothing: ground truth indexes the file's vertices)",
    )


def _outside_pcgau():
    """The ``stacklevel`` that attributes a warning to the first caller outside pcgau."""
    frame, level = sys._getframe(1), 1  # the function that calls warnings.warn
    while frame is not None and frame.f_globals.get("__name__", "").startswith("pcgau."):
        frame, level = frame.f_back, level + 1
    return level


def boundary_edges(F):
    """Edges used by exactly one triangle (the border of holes): (b, 2) int64, sorted rows."""
    E = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    edges, counts = np.unique(E, axis=0, return_counts=True)
    return edges[counts == 1]


def normalize_area(V, F):
    """Scale ``V`` (no translation) so that the total surface area is 1; (n, 3) float64."""
    return np.asarray(V, dtype=np.float64) / np.sqrt(face_areas(V, F).sum())


def massmatrix(V, F):
    """Lumped mass: diagonal ``A`` with one third of the adjacent triangles' area per vertex.

    Returns a (n, n) scipy.sparse.csr_matrix (diagonal).
    """
    a = np.zeros(V.shape[0])
    np.add.at(a, F.ravel(), np.repeat(face_areas(V, F) / 3.0, 3))
    return sp.diags(a).tocsr()


def mass_vector(mass):
    """The diagonal of a lumped mass given as a sparse/dense matrix or a vector; (n,) float64."""
    if sp.issparse(mass):
        return np.asarray(mass.diagonal(), dtype=np.float64)
    mass = np.asarray(mass, dtype=np.float64)
    return np.diag(mass).copy() if mass.ndim == 2 else mass


def cotmatrix(V, F):
    """Cotangent stiffness ``S`` (positive semi-definite): ``S_ij = -(cot a_ij + cot b_ij) / 2``.

    Rows sum to zero; ``f.T @ S @ f`` is the Dirichlet energy of ``f``. (n, n) csr_matrix.
    """
    n = V.shape[0]
    rows, cols, vals = [], [], []
    for i, j, o in ((1, 2, 0), (2, 0, 1), (0, 1, 2)):
        u = V[F[:, i]] - V[F[:, o]]
        w = V[F[:, j]] - V[F[:, o]]
        cot = np.einsum("ij,ij->i", u, w) / np.linalg.norm(np.cross(u, w), axis=1)
        rows += [F[:, i], F[:, j]]
        cols += [F[:, j], F[:, i]]
        vals += [-0.5 * cot, -0.5 * cot]
    W = sp.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)).tocsr()
    return (W - sp.diags(np.asarray(W.sum(axis=1)).ravel())).tocsr()


def connected_components(F, n):
    """Label the connected components of the triangle graph: (count, labels (n,) int)."""
    from scipy.sparse.csgraph import connected_components as cc

    E = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    G = sp.coo_matrix((np.ones(len(E)), (E[:, 0], E[:, 1])), shape=(n, n))
    return cc(G, directed=False)


def largest_component(V, F):
    """Keep the largest connected component.

    Returns
    -------
    V : (n', 3) float64, F : (m', 3) int64, kept : (n',) int64
        ``kept[i]`` is the original index of new vertex ``i``.
    """
    count, labels = connected_components(F, V.shape[0])
    if count == 1:
        return V, F, np.arange(V.shape[0])
    big = np.argmax(np.bincount(labels))
    kept = np.flatnonzero(labels == big)
    remap = -np.ones(V.shape[0], np.int64)
    remap[kept] = np.arange(len(kept))
    F2 = remap[F]
    F2 = F2[(F2 >= 0).all(axis=1)]
    return V[kept], F2, kept


def check_connected(V, F, name="mesh"):
    """Raise :class:`InputError` if the mesh has more than one connected component."""
    count, labels = connected_components(F, V.shape[0])
    if count > 1:
        sizes = np.sort(np.bincount(labels))[::-1]
        raise InputError(
            name,
            f"mesh is disconnected ({count} components of {', '.join(map(str, sizes[:4]))}{'...' if count > 4 else ''} vertices); "
            "keep its largest component (pcgau basis --largest-component, pcgau.largest_component) or repair the file",
        )
