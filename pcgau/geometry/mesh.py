"""Triangle meshes as arrays: validation, unit-area normalization, connected components, the
triangles two meshes share (files: :mod:`.load`; mass and stiffness: :mod:`.laplacian`).

A mesh is a pair of arrays ``V`` (n, 3) float64 and ``F`` (m, 3) int64. Vertex count and
order are those of the file, exactly: ground truth is given by vertex index.

:func:`validate_mesh` decides what the method can use. Refused, because the method's numbers
are not defined (or wrong) there:

- arrays of the wrong shape (no faces at all, F of shape (0, 3), is a point cloud: checked by
  :func:`pcgau.geometry.cloud.validate_cloud` instead);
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
  is unchanged;
- repeated triangles (the same three vertices twice): each copy counts in the mass and the
  Laplacian, as the file says (its edges are non-manifold edges too).

Accepted silently: open boundaries (holes; the cotangent Laplacian then has natural,
Neumann, boundary conditions), non-manifold vertices (bow-ties), near-degenerate but
non-zero triangles. Connectivity is checked separately: :func:`keep_body` drops stray pieces
(other components with at most 2% of the vertices and of the area) and refuses larger ones.
"""

import hashlib

import numpy as np
import scipy.sparse as sp

from ..errors import InputError, check_finite_coordinates, counted, warn_mesh
from .cloud import NO_FACES, cloud_area, is_cloud, validate_cloud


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
    unrelated (then ``identity`` is no correspondence). 1 for two point clouds (no triangles:
    nothing tells that their orders differ)."""
    k1, k2 = np.unique(_triangle_keys(F1)), np.unique(_triangle_keys(F2))
    if not max(len(k1), len(k2)):
        return 1.0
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

    What is refused, what is accepted with a warning and what silently: see the module's
    docstring.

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
    if F.shape == NO_FACES.shape:  # a point cloud (pcgau.geometry.cloud): nothing to warn about
        return validate_cloud(V, label)
    F = _check_usable(label, V, F)
    found = _unusual(label, V, F)  # (what was found, what was not done about it); a cut seam raises
    if not found:
        return None
    done = " or ".join(dict.fromkeys(done for _, done in found))  # "merged or removed", each verb once
    problem = f"{'; '.join(note for note, _ in found)}; accepted, nothing {done}"
    if warn or (warn is None and name is not None):
        warn_mesh(label, problem)
    return problem


def _check_usable(label, V, F):
    """Refuse (:class:`InputError` naming ``label``) what :func:`validate_mesh` refuses, but a cut
    seam: arrays of the wrong shape, non-finite coordinates, faces that are not vertex ids or index
    missing vertices, isolated vertices and zero-area triangles. Returns F as int64 (a MATLAB
    ``TRIV`` comes as whole floats)."""
    if V.ndim != 2 or V.shape[1] != 3 or V.shape[0] == 0:
        raise InputError(label, f"vertices must be an (n, 3) array, got shape {V.shape}")
    if F.ndim != 2 or F.shape[1] != 3 or F.shape[0] == 0:
        raise InputError(label, f"faces must be an (m, 3) array of triangles, got shape {F.shape}")
    check_finite_coordinates(label, V)
    if not np.issubdtype(F.dtype, np.integer):
        whole = np.issubdtype(F.dtype, np.number) and np.all(np.isfinite(F)) and np.all(F == np.round(F))
        if not whole:
            raise InputError(label, f"faces must be vertex ids (whole numbers), got {F.dtype} values that are not")
        F = F.astype(np.int64)
    if F.min() < 0 or F.max() >= V.shape[0]:
        raise InputError(
            label, f"faces index vertices outside 0..{V.shape[0] - 1} (min {int(F.min())}, max {int(F.max())})"
        )
    used = np.zeros(V.shape[0], bool)
    used[F.ravel()] = True
    if not used.all():
        raise InputError(
            label,
            f"{counted((~used).sum(), 'vertex', 'vertices')} in no triangle (first: {int(np.argmax(~used))}); "
            "they have no area (zero lumped mass: the mass matrix is singular) and no distance to "
            "the rest, so neither basis is defined there (pcgau removes nothing: ground truth indexes "
            "the file's vertices)",
        )
    areas = face_areas(V, F)
    tol = 1e-14 * max(float(np.median(areas)), np.finfo(float).tiny)
    if (areas <= tol).any():
        raise InputError(
            label,
            f"{counted((areas <= tol).sum(), 'degenerate (zero-area) triangle')} "
            f"(first: {int(np.argmax(areas <= tol))}): "
            "their cotangent weights are infinite",
        )
    return F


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
    keys = _triangle_keys(F)
    _, first, repeats = np.unique(keys, return_index=True, return_counts=True)
    if (repeats > 1).any():  # each copy counts in the mass and the Laplacian (its edges are then non-manifold)
        f = int(first[np.argmax(repeats > 1)])
        g = int(np.flatnonzero(keys == keys[f])[1])
        extra = counted(len(F) - len(first), "repeated triangle")
        found.append((f"{extra} (the same three vertices, e.g. faces {f} and {g})", "removed"))
    many = counts > 2
    if many.any():
        a, b = edges[np.argmax(many)]
        found.append(
            (f"{counted(many.sum(), 'non-manifold edge')} (shared by more than two triangles, e.g. {a}-{b})", "removed")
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


def boundary_edges(F):
    """Edges used by exactly one triangle (the border of holes): (b, 2) int64, sorted rows."""
    E = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    edges, counts = np.unique(E, axis=0, return_counts=True)
    return edges[counts == 1]


def surface_area(V, F):
    """The total area: of the triangles, or of a point cloud's lumped mass
    (:func:`pcgau.geometry.cloud.cloud_area`)."""
    return cloud_area(V) if is_cloud(F) else float(face_areas(V, F).sum())


def normalize_area(V, F):
    """Scale ``V`` (no translation) so that the total surface area (:func:`surface_area`) is 1;
    (n, 3) float64."""
    return np.asarray(V, dtype=np.float64) / np.sqrt(surface_area(V, F))


def shape_components(V, F):
    """:func:`connected_components` of a mesh; a point cloud is one component (its neighbour
    graph is connected by construction: :func:`pcgau.geometry.cloud.knn_graph`)."""
    if is_cloud(F):
        return 1, np.zeros(V.shape[0], np.int64)
    return connected_components(F, V.shape[0])


def connected_components(F, n):
    """Label the connected components of the triangle graph: (count, labels (n,) int)."""
    from scipy.sparse.csgraph import connected_components as cc

    E = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    G = sp.coo_matrix((np.ones(len(E)), (E[:, 0], E[:, 1])), shape=(n, n))
    return cc(G, directed=False)


STRAY_MAX_SHARE = 0.02  # other components holding at most this share of the vertices and of the area are stray


def largest_component(V, F):
    """Keep the largest connected component (by vertex count).

    Returns
    -------
    V : (n', 3) float64, F : (m', 3) int64, kept : (n',) int64
        ``kept[i]`` is the original index of new vertex ``i`` (faces keep their order).
    """
    count, labels = shape_components(V, F)
    if count == 1:
        return V, F, np.arange(V.shape[0])
    return _restrict(V, F, labels == np.argmax(np.bincount(labels)))


def _restrict(V, F, keep):
    """The vertices where ``keep`` (n,) bool is true and the faces among them, with ``kept``."""
    kept = np.flatnonzero(keep)
    remap = -np.ones(V.shape[0], np.int64)
    remap[kept] = np.arange(len(kept))
    F2 = remap[F]
    return V[kept], F2[(F2 >= 0).all(axis=1)], kept


def _describe(count, labels):
    sizes = np.sort(np.bincount(labels))[::-1]
    return f"{count} components of {', '.join(map(str, sizes[:4]))}{'...' if count > 4 else ''} vertices"


def keep_body(V, F, name="mesh", force=False):
    """The mesh without its stray pieces: ``(V, F, kept, note)``.

    A mesh whose components other than the largest (by vertex count) hold together at most
    :data:`STRAY_MAX_SHARE` (2%) of its vertices *and* of its area (a few stray triangles of a
    scan) is kept on its largest component: ``kept`` (n',) int64 the file's id of each kept
    vertex, ``note`` one line saying what was dropped. A connected mesh gives ``(V, F, None,
    None)``. Larger other components (two bodies, a detached limb) are an :class:`InputError`
    naming ``name``, unless ``force`` keeps the largest component anyway.
    """
    n = V.shape[0]
    count, labels = shape_components(V, F)
    if count == 1:
        return V, F, None, None
    big = np.argmax(np.bincount(labels))
    area = np.bincount(labels[F[:, 0]], weights=face_areas(V, F), minlength=count)
    share_v = 1 - np.count_nonzero(labels == big) / n
    share_a = 1 - area[big] / area.sum()
    shares = f"{100 * share_v:.2g}% of the vertices and {100 * share_a:.2g}% of the area"
    if not force and max(share_v, share_a) > STRAY_MAX_SHARE:
        raise InputError(
            name,
            f"mesh is disconnected ({_describe(count, labels)}); the smaller components hold {shares}, "
            f"more than the {100 * STRAY_MAX_SHARE:g}% dropped as stray pieces: keep its largest component "
            "explicitly (pcgau --largest-component, load_shape(largest=True)) or split the file",
        )
    V2, F2, kept = _restrict(V, F, labels == big)
    note = (
        f"{count - 1} stray piece{'s' * (count > 2)} of {n - len(kept)} vertices dropped ({shares}); "
        f"its largest component ({len(kept)} vertices) is used"
    )
    return V2, F2, kept, note


def check_connected(V, F, name="mesh"):
    """Raise :class:`InputError` if the mesh has more than one connected component."""
    count, labels = shape_components(V, F)
    if count > 1:
        raise InputError(
            name,
            f"mesh is disconnected ({_describe(count, labels)}); "
            "keep its largest component (--largest-component, load_shape(largest=True)) or repair the file",
        )
