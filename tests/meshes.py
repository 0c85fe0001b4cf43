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
