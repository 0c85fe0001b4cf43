"""Point clouds made from meshes, with their ground truth: data to develop and measure on.

A cloud is a random subset of a mesh's vertices (a share ``keep`` of them, drawn with a seed
among the vertices at distinct positions: a cloud has no two points at one position),
optionally moved by Gaussian noise of standard deviation ``noise`` times the mesh's mean edge
length. Its ground truth follows the vertices: a ``.vts`` row on a kept vertex names that point,
a row on a dropped vertex the kept point nearest to it along the mesh's edges (so a cloud of a
mesh with ``.vts`` files keeps one row per template point, as the mesh's). Written as a ``.off``
file without faces, a ``.ply`` without faces or a ``.xyz`` file (:func:`write_cloud`)::

    python -m pcgau.synthetic.clouds ../shared/data/faust_r ~/clouds/faust_r --keep 0.8

writes ``NAME.xyz``, ``NAME.vts`` (and ``NAME.sym.vts`` where the mesh has one) for every mesh of
the folder with a ``.vts``, and the folder's ``test_pairs.txt``; never write into the repository.
"""

import argparse
import glob
import os
import zlib

import numpy as np
from scipy.sparse.csgraph import dijkstra

from ..errors import InputError, run_tool
from ..geometry.correspondence import read_vts
from ..geometry.geodesics import edge_graph
from ..geometry.load import load_mesh

FORMATS = ("xyz", "off", "ply")


def mesh_to_cloud(V, F, keep=0.8, noise=0.0, seed=0):
    """A point cloud of the mesh ``(V, F)``: ``(P, kept, nearest)``.

    Parameters
    ----------
    V : (n, 3) float, F : (m, 3) int
    keep : share of the vertices kept (0 < keep <= 1)
    noise : standard deviation of the Gaussian noise added to each point, in units of the
        mesh's mean edge length (0: the vertices' own positions)
    seed : the random generator's seed (which vertices, which noise)

    Returns
    -------
    P : (m, 3) float64, the points; kept : (m,) int64, the mesh's vertex of each point, ascending;
    nearest : (n,) int64, the point of each vertex of the mesh (its own when kept, else the kept
    point nearest along the mesh's edges).
    """
    if not 0 < keep <= 1:
        raise ValueError(f"keep must be in (0, 1], got {keep}")
    rng = np.random.default_rng(seed)
    n = V.shape[0]
    distinct = np.sort(np.unique(V, axis=0, return_index=True)[1])  # one vertex of each position
    size = min(len(distinct), max(4, int(round(keep * n))))
    kept = np.sort(rng.choice(distinct, size=size, replace=False)).astype(np.int64)
    G = edge_graph(V, F)
    P = np.asarray(V, dtype=np.float64)[kept]
    if noise:
        P = P + rng.normal(scale=noise * float(G.data.mean()), size=P.shape)
    _, _, source = dijkstra(G, directed=True, indices=kept, min_only=True, return_predecessors=True)
    point_of = np.full(n, -1, np.int64)
    point_of[kept] = np.arange(len(kept))
    apart = source < 0  # a vertex of a piece with no kept vertex: the Euclidean nearest point
    if apart.any():
        from scipy.spatial import cKDTree

        source[apart] = kept[cKDTree(V[kept]).query(V[apart])[1]]
    return P, kept, point_of[source]


def cloud_vts(rows, nearest):
    """A mesh's ``.vts`` rows (R,) 0-based vertex ids as the cloud's (R,) 0-based point ids."""
    return nearest[np.asarray(rows, np.int64)]


def write_cloud(path, P):
    """Write the points ``P`` (n, 3) as a cloud, by the extension of ``path``: ``.xyz`` (``x y z``
    lines), ``.off`` or ``.ply`` (ASCII, no faces); all three are read back by
    :func:`pcgau.geometry.load.load_mesh` exactly (17 significant digits)."""
    ext = os.path.splitext(path)[1].lower()
    lines = "\n".join(" ".join(f"{x:.17g}" for x in p) for p in P) + "\n"
    head = {
        ".xyz": "",
        ".off": f"OFF\n{len(P)} 0 0\n",
        ".ply": f"ply\nformat ascii 1.0\nelement vertex {len(P)}\n"
        "property double x\nproperty double y\nproperty double z\nend_header\n",
    }
    if ext not in head:
        raise ValueError(f"{path}: a cloud is written as {', '.join(head)}")
    with open(path, "w") as fh:
        fh.write(head[ext] + lines)


def write_vts(path, ids):
    """Write 0-based ids (R,) as a ``.vts`` file (1-based, one a line)."""
    np.savetxt(path, np.asarray(ids, np.int64) + 1, fmt="%d")


def write_clouds(src, out, keep=0.8, noise=0.0, seed=0, fmt="xyz"):
    """A cloud of every mesh ``src/*.off`` that has a ``.vts`` beside it, written into the folder
    ``out`` as ``NAME.<fmt>`` with its ``NAME.vts`` (and ``NAME.sym.vts`` from the mesh's), and
    ``src/test_pairs.txt`` copied when there is one. Each mesh's draw is seeded by ``seed`` and its
    name. Returns the names written."""
    stems = [os.path.splitext(m)[0] for m in sorted(glob.glob(os.path.join(src, "*.off")))]
    stems = [stem for stem in stems if os.path.isfile(stem + ".vts")]
    if not stems:
        raise InputError(src, "no mesh NAME.off with its NAME.vts beside it")
    os.makedirs(out, exist_ok=True)
    names = []
    for stem in stems:
        name = os.path.basename(stem)
        V, F = load_mesh(stem + ".off", warn=False)
        P, _, nearest = mesh_to_cloud(V, F, keep, noise, [seed, zlib.crc32(name.encode())])
        write_cloud(os.path.join(out, f"{name}.{fmt}"), P)
        for suffix in (".vts", ".sym.vts"):
            if os.path.isfile(stem + suffix):
                write_vts(os.path.join(out, name + suffix), cloud_vts(read_vts(stem + suffix, len(V)), nearest))
        names.append(name)
    pairs = os.path.join(src, "test_pairs.txt")
    if os.path.isfile(pairs):
        with open(pairs) as fh, open(os.path.join(out, "test_pairs.txt"), "w") as dst:
            dst.write(fh.read())
    return names


def main(argv=None):
    """``python -m pcgau.synthetic.clouds SRC OUT [--keep 0.8] [--noise 0] [--seed 0] [--format xyz]``."""
    ap = argparse.ArgumentParser(prog="python -m pcgau.synthetic.clouds", description=write_clouds.__doc__)
    ap.add_argument("src", help="a folder of NAME.off meshes with NAME.vts ground truth")
    ap.add_argument("out", help="the folder to write the clouds into (created)")
    ap.add_argument("--keep", type=float, default=0.8, help="share of the vertices kept (default 0.8)")
    ap.add_argument("--noise", type=float, default=0.0, help="noise, in mean edge lengths (default 0)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--format", choices=FORMATS, default="xyz")
    a = ap.parse_args(argv)

    def body():
        names = write_clouds(a.src, a.out, a.keep, a.noise, a.seed, a.format)
        print(f"{len(names)} clouds written to {a.out}")

    return run_tool(ap.prog, body)


if __name__ == "__main__":
    raise SystemExit(main())
