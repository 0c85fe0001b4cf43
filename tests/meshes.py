"""Small generated meshes and file writers for the tests (no data files are committed)."""

import numpy as np

N_VERTS = 500  # vertices of torus() at its default size


def torus(nu=25, nv=20, bend=0.0):
    """A closed grid torus: V (nu*nv, 3), F (2*nu*nv, 3).

    ``bend`` thickens the tube along the ring (radius ``0.4 * (1 + bend * cos u)``), a
    smooth non-rigid deformation that keeps the connectivity.
    """
    u, w = np.meshgrid(2 * np.pi * np.arange(nu) / nu, 2 * np.pi * np.arange(nv) / nv, indexing="ij")
    r = 0.4 * (1 + bend * np.cos(u))
    V = np.stack([(1 + r * np.cos(w)) * np.cos(u), (1 + r * np.cos(w)) * np.sin(u), r * np.sin(w)], -1)
    i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    a, b = i * nv + j, (i + 1) % nu * nv + j
    c, d = (i + 1) % nu * nv + (j + 1) % nv, i * nv + (j + 1) % nv
    F = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    return V.reshape(-1, 3), F


def torus_renumbered(nu=25, nv=20, bend=0.0, seed=0):
    """:func:`torus` with its vertices in another order (the faces renumbered to match): the
    same surface and vertex count, but vertex i is not vertex i, so identity is no ground truth
    (as two remeshings that happen to have as many vertices)."""
    V, F = torus(nu, nv, bend)
    order = np.random.default_rng(seed).permutation(len(V))  # new vertex j is old vertex order[j]
    new_id = np.argsort(order)
    return V[order], new_id[F]


def write_off(path, V, F):
    """Write an OFF file (coordinates as numpy prints them, NaN included); return the path."""
    with open(path, "w") as fh:
        fh.write(f"OFF\n{len(V)} {len(F)} 0\n")
        np.savetxt(fh, V)
        np.savetxt(fh, np.column_stack([np.full(len(F), 3), F]), fmt="%d")
    return path


def write_ints(path, values):
    """Write one integer per line; return the path."""
    np.savetxt(path, np.asarray(values), fmt="%d")
    return path


def lumpy_torus(nu=30, nv=18, stretch=(1.0, 1.0, 1.0)):
    """A torus whose tube radius varies without symmetry along the ring (so that a map to
    a deformed copy is unambiguous), then stretched along the axes by ``stretch``: two
    different stretches give a non-isometric pair with ground truth = identity."""
    V, F = torus(nu, nv)
    u = np.repeat(2 * np.pi * np.arange(nu) / nu, nv)
    ring = V * np.array([1.0, 1.0, 0.0]) / np.linalg.norm(V[:, :2], axis=1, keepdims=True)
    profile = 1 + 0.35 * np.cos(u) + 0.25 * np.sin(2 * u + 1)
    return (ring + (V - ring) * profile[:, None]) * np.asarray(stretch), F


def unit_shape(V, F, name):
    """A :class:`~pcgau.geometry.shape.Shape` of the mesh (V, F) at unit area, with its mass and
    cotangent stiffness."""
    from pcgau.geometry import laplacian, mesh
    from pcgau.geometry.shape import Shape

    V = mesh.normalize_area(V, F)
    return Shape(name, V, F, laplacian.massmatrix(V, F), laplacian.cotmatrix(V, F))


def stretched_torus_pair(stretch, k):
    """``M, N, corr, PM, PN``: the lumpy torus and a copy stretched by ``stretch`` (the same
    connectivity, ground truth the identity), at unit area, with PC-GAU bases of k atoms (q=150,
    sigma=0.1): a small pair for the matching methods' tests."""
    from pcgau.bases.pcgau import pc_gau_basis
    from pcgau.geometry.correspondence import Correspondence

    M = unit_shape(*lumpy_torus(30, 18), "M")
    N = unit_shape(*lumpy_torus(30, 18, stretch=stretch), "N")
    PM, PN = (pc_gau_basis(S.V, S.F, S.mass, q=150, sigma=0.1, k=k) for S in (M, N))
    return M, N, Correspondence.identity(M.n, N.n), PM, PN


def grid(nx=21, ny=21):
    """The unit square as a triangulated (nx, ny) grid: an open surface (one boundary loop)."""
    x, y = np.meshgrid(np.linspace(0, 1, nx), np.linspace(0, 1, ny), indexing="ij")
    V = np.stack([x, y, np.zeros_like(x)], -1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(nx - 1), np.arange(ny - 1), indexing="ij")
    a, b, c, d = i * ny + j, (i + 1) * ny + j, (i + 1) * ny + j + 1, i * ny + j + 1
    F = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    return V, F


def torus_with_hole(nu=25, nv=20, bend=0.0, length=6):
    """:func:`torus` with a slit hole: the quads (i, 0) for i < ``length`` removed. Same vertices
    (none becomes isolated), so it corresponds to the closed torus by identity."""
    V, F = torus(nu, nv, bend)
    quads = np.arange(nu * nv).reshape(nu, nv)[:length, 0]
    keep = np.ones(len(F), bool)
    keep[quads] = keep[nu * nv + quads] = False
    return V, F[keep]


def write_ply(path, V, F):
    """Write an ASCII PLY file; return the path."""
    with open(path, "w") as fh:
        fh.write(
            f"ply\nformat ascii 1.0\nelement vertex {len(V)}\nproperty float x\nproperty float y\n"
            f"property float z\nelement face {len(F)}\nproperty list uchar int vertex_indices\nend_header\n"
        )
        np.savetxt(fh, V)
        np.savetxt(fh, np.column_stack([np.full(len(F), 3), F]), fmt="%d")
    return path


def write_obj(path, V, F):
    """Write an OBJ file (1-based faces); return the path."""
    with open(path, "w") as fh:
        np.savetxt(fh, V, fmt="v %.17g %.17g %.17g")
        np.savetxt(fh, F + 1, fmt="f %d %d %d")
    return path


# ----- one bad mesh per case ----------------------------------------------------------------------
# Each maker writes a file into a folder (its name: the case, so that the shape name in a workflow
# is the case) and returns its path; PROBLEMS[case] is what the one-line message must contain.
# All start from the 500-vertex grid torus.


def _torus_with(edit, writer=write_off, ext="off"):
    def make(folder, case):
        V, F = torus()
        V, F = edit(V.copy(), F.copy())
        return writer(folder / f"{case}.{ext}", V, F)

    return make


def _raw(data, ext="off"):
    def make(folder, case):
        path = folder / f"{case}.{ext}"
        path.write_bytes(data)
        return path

    return make


def _set(a, index, value):
    a[index] = value
    return a


def _two_tori(V, F):
    V2, F2 = torus(10, 8)
    return np.vstack([V, V2 + [5.0, 0, 0]]), np.vstack([F, F2 + len(V)])


def cut_along(V, F, path):
    """Cut the surface along an edge path (vertex ids): each interior vertex of the path gets a
    copy (appended, at the same position) used by the faces on the path's left, so that the
    path's two sides become boundary edges lying on each other (a seam, as a UV-seam export
    makes); the path's two ends stay whole. Returns V (n + len(path) - 2, 3), F."""
    V, F = V.copy(), F.copy()
    copy_of = {}
    for prev, v, nxt in zip(path[:-2], path[1:-1], path[2:]):
        fan = set(np.flatnonzero((F == v).any(1)).tolist())
        p = copy_of.get(prev, prev)  # the left side of the path already uses prev's copy
        todo = [f for f in fan if (list(F[f]) * 2)[list(F[f]).index(v) + 2] == p]  # the face with edge p -> v
        left = set()
        while todo:  # the faces reached from it around v without crossing the path
            f = todo.pop()
            left.add(f)
            for w in set(F[f].tolist()) - {v, p, nxt}:
                todo += [g for g in fan - left if w in F[g]]
        copy_of[v] = len(V)
        V = np.vstack([V, V[v]])
        for f in left:
            F[f][F[f] == v] = copy_of[v]
    return V, F


def _seam(V, F, length=6):
    """The torus cut along ``length`` edges of the ring j = 0 (vertices (i, 0), i <= length)."""
    return cut_along(V, F, [i * 20 for i in range(length + 1)])


def _two_tori(V, F):
    V2, F2 = torus(10, 8)
    return np.vstack([V, V2 + [5.0, 0, 0]]), np.vstack([F, F2 + len(V)])


BAD_MESHES = {
    "empty": _raw(b""),
    "garbage": _raw(np.random.default_rng(0).bytes(4096)),
    "objnamedoff": _torus_with(lambda V, F: (V, F), write_obj, "off"),
    "notamesh": _torus_with(lambda V, F: (V, F), write_off, "dat"),
    "nan": _torus_with(lambda V, F: (_set(V, (7, 1), np.nan), F)),
    "inf": _torus_with(lambda V, F: (_set(V, (7, 1), np.inf), F), write_ply, "ply"),
    "huge": _torus_with(lambda V, F: (_set(V, (7, 1), 1e200), F)),  # a corrupted file's coordinate
    "missingvertex": _torus_with(lambda V, F: (V, _set(F, (3, 2), 507))),
    "zeroarea": _torus_with(lambda V, F: (_set(V, 1, V[0]), F)),
    "seam": _torus_with(_seam),
    "disconnected": _torus_with(_two_tori),
    "isolated": _torus_with(lambda V, F: (np.vstack([V, [5.0, 5.0, 5.0]]), F)),
}
PROBLEMS = {
    "empty": "empty file",
    "garbage": "cannot read mesh: not a valid OFF file",
    "objnamedoff": "named .off but its content is OBJ: rename it to .obj",
    "notamesh": "unsupported extension '.dat' (pcgau reads .off .ply .obj .stl .mat .xyz .txt); "
    "its content looks like OFF",
    "nan": "NaN or infinite coordinates at 1 of 500 vertices",
    "inf": "NaN or infinite coordinates at 1 of 500 vertices",
    "huge": "coordinates beyond 1e50 in absolute value at 1 vertex (first: 7, 1e+200): "
    "its areas and distances would overflow",
    "missingvertex": "line 506: a face refers to vertex 507, but the file has 500 vertices",
    "zeroarea": "2 degenerate (zero-area) triangles (first: ",
    "seam": "the surface is cut along a seam: 12 boundary edges lie on other boundary edges "
    "(e.g. edge 0-20 on edge 0-500)",
    "disconnected": "mesh is disconnected (2 components of 500, 80 vertices)",
    "isolated": "1 vertex in no triangle (first: 500)",
}


# ----- odd meshes the method can use: accepted, with one warning or none ---------------------------
# Made like the bad ones (from the 500-vertex grid torus); WARNINGS[case] is the whole warning
# text after "<file>: ", or None when the mesh is accepted silently.


def _self_contact(V, F):
    """Two interior vertices on opposite sides of the hole, (0, 10) and (12, 10), pulled to the
    centre: the surface touches itself there (two spikes meeting), with no hole and no seam."""
    V[[10, 250]] = 0.0
    return V, F


def _fins(V, F, count=3):
    """``count`` extra triangles on existing edges, each closed by the vertex across the tube:
    ``count`` non-manifold edges, no new vertex (so the identity correspondence still holds)."""
    edges = F[[0, 100, 200, 300][:count], :2]
    return V, np.vstack([F, np.column_stack([edges, (edges[:, 0] + 10) % 20 + edges[:, 0] // 20 * 20])])


def _repeated(V, F):
    """Faces 0 and 100 listed twice, the copies' corners rotated (an export that wrote them again):
    each copy counts in the mass and the Laplacian, and their 6 edges are non-manifold."""
    return V, np.vstack([F, F[[0, 100]][:, [1, 2, 0]]])


def _bowtie(V, F):
    """A second, smaller torus touching the first at its vertex 0, sharing it: a non-manifold
    (bow-tie) vertex, every edge manifold, one connected component."""
    V2, F2 = torus(10, 8)
    V2 = V2 * [-1, 1, 1] + V[0] - V2[0] * [-1, 1, 1]  # mirrored, its vertex 0 on ours
    F2 = np.where(F2 == 0, -len(V), F2 - 1) + len(V)  # its vertex 0 is ours, the others follow ours
    return np.vstack([V, V2[1:]]), np.vstack([F, F2])


def _slivers(V, F):
    """Three near-degenerate triangles (area about 1e-9 of the median; the zero-area check is
    1e-14): vertex c of faces 0, 150, 300 moved to 1e-9 of its height above the edge ab."""
    for a, b, c in F[[0, 150, 300]]:
        mid = (V[a] + V[b]) / 2
        V[c] = mid + 1e-9 * (V[c] - mid)
    return V, F


ODD_MESHES = {
    "selfcontact": _torus_with(_self_contact),
    "fins": _torus_with(_fins),
    "repeated": _torus_with(_repeated),
    "bowtie": _torus_with(_bowtie),
    "slivers": _torus_with(_slivers),
}
WARNINGS = {
    "selfcontact": "2 vertices share a position with another vertex (self-contact, e.g. 10 and 250); "
    "accepted, nothing merged",
    "fins": "3 non-manifold edges (shared by more than two triangles, e.g. 0-20); accepted, nothing removed",
    "repeated": "2 repeated triangles (the same three vertices, e.g. faces 0 and 1000); 6 non-manifold edges "
    "(shared by more than two triangles, e.g. 0-20); accepted, nothing removed",
    "bowtie": None,
    "slivers": None,
}


def write_odd_mesh(folder, case):
    """Write the odd (accepted) mesh of ``case`` into ``folder``; return its path."""
    return ODD_MESHES[case](folder, case)


def write_bad_mesh(folder, case):
    """Write the bad mesh of ``case`` into ``folder``; return its path."""
    return BAD_MESHES[case](folder, case)


def creature(h=0.1, seed=0):
    """The synthetic quadruped (pcgau.synthetic, stored z-up: legs along -z), unit area; coarse at
    the default ``h`` (its legs of uneven length: it would rest tipped 23 degrees forward), standing
    square from ``h=0.08`` (it rests within 5 degrees of z)."""
    from pcgau.synthetic.body import make_body
    from pcgau.synthetic.meshing import implicit_mesh

    V, F = implicit_mesh(make_body(seed), h)
    a = 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1).sum()
    return V / np.sqrt(a), F
