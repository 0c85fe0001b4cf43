"""Small generated meshes and file writers for the tests (no data files are committed)."""

import numpy as np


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
        fh.write(f"ply\nformat ascii 1.0\nelement vertex {len(V)}\nproperty float x\nproperty float y\n"
                 f"property float z\nelement face {len(F)}\nproperty list uchar int vertex_indices\nend_header\n")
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


def _duplicate_vertex_0(V, F):
    """A copy of vertex 0 used by the faces of one side of it: the surface is cut there."""
    F = F.copy()
    for r, c in np.argwhere(F == 0)[:3]:
        F[r, c] = len(V)
    return np.vstack([V, V[0]]), F


def _fin(V, F):
    """A third triangle on the first edge of face 0."""
    return np.vstack([V, V[F[0, :2]].mean(0) + [0, 0, 1.0]]), np.vstack([F, [F[0, 0], F[0, 1], len(V)]])


BAD_MESHES = {
    "empty": _raw(b""),
    "garbage": _raw(np.random.default_rng(0).bytes(4096)),
    "objnamedoff": _torus_with(lambda V, F: (V, F), write_obj, "off"),
    "notamesh": _torus_with(lambda V, F: (V, F), write_off, "txt"),
    "nan": _torus_with(lambda V, F: (_set(V, (7, 1), np.nan), F)),
    "inf": _torus_with(lambda V, F: (_set(V, (7, 1), np.inf), F), write_ply, "ply"),
    "missingvertex": _torus_with(lambda V, F: (V, _set(F, (3, 2), 507))),
    "zeroarea": _torus_with(lambda V, F: (_set(V, 1, V[0]), F)),
    "duplicated": _torus_with(_duplicate_vertex_0),
    "nonmanifold": _torus_with(_fin),
    "disconnected": _torus_with(_two_tori),
    "isolated": _torus_with(lambda V, F: (np.vstack([V, [5.0, 5.0, 5.0]]), F)),
}
PROBLEMS = {
    "empty": "empty file",
    "garbage": "cannot read mesh: not a valid OFF file",
    "objnamedoff": "named .off but its content is OBJ: rename it to .obj",
    "notamesh": "unsupported extension '.txt' (pcgau reads .off .ply .obj .stl .mat); its content looks like OFF",
    "nan": "1 of 500 vertices have NaN or infinite coordinates",
    "inf": "1 of 500 vertices have NaN or infinite coordinates",
    "missingvertex": "faces index vertices outside 0..499",
    "zeroarea": "2 degenerate (zero-area) triangles (first: ",
    "duplicated": "1 duplicated vertices (first: 500, at the position of 0): the surface is cut there",
    "nonmanifold": "1 non-manifold edges (shared by more than two triangles)",
    "disconnected": "mesh is disconnected (2 components of 500, 80 vertices)",
    "isolated": "1 vertices belong to no triangle (first: 500)",
}


def write_bad_mesh(folder, case):
    """Write the bad mesh of ``case`` into ``folder``; return its path."""
    return BAD_MESHES[case](folder, case)
