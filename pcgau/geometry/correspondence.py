"""Ground-truth correspondences in the three formats users bring.

- ``identity``: same vertex count and order on both shapes;
- ``vts``: one ``NAME.vts`` beside each mesh, R lines of 1-based vertex ids; row r of every
  shape's file is the same template point;
- ``map``: a text file with one 0-based source index per target vertex.

A :class:`Correspondence` holds the R pairs ``(corr_M[r], corr_N[r])`` of a source M and a
target N, and resolves landmarks given as indices into it.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import InputError


def _read_ints(path):
    try:
        with open(path) as fh:
            text = fh.read()
    except OSError as exc:
        raise InputError(path, f"cannot read ({exc.strerror})") from None
    except UnicodeDecodeError:
        raise InputError(path, "not a text file of integers") from None
    try:
        values = np.array(text.split(), dtype=np.float64)
    except ValueError:
        raise InputError(path, "expected integers only") from None
    if values.size == 0:
        raise InputError(path, "empty correspondence file")
    if not np.all(np.isfinite(values) & (values == np.round(values))):
        raise InputError(path, "expected integers only")
    return values.astype(np.int64)


def read_vts(path, n=None):
    """Read a ``.vts`` file: 1-based vertex ids, returned 0-based (R,) int64.

    ``n``: the mesh's vertex count, to check the range.
    """
    ids = _read_ints(path)
    if ids.min() < 1 or (n is not None and ids.max() > n):
        raise InputError(
            path,
            f"vts indices must be 1-based vertex ids in 1..{n if n is not None else 'n'} "
            f"(found {ids.min()}..{ids.max()})",
        )
    return ids - 1


def read_map(path, n_source=None, n_target=None):
    """Read a map file: one 0-based source vertex id per target vertex, (n_target,) int64."""
    ids = _read_ints(path)
    if n_target is not None and len(ids) != n_target:
        raise InputError(path, f"map has {len(ids)} entries but the target mesh has {n_target} vertices")
    if ids.min() < 0 or (n_source is not None and ids.max() >= n_source):
        raise InputError(
            path,
            "map indices must be 0-based source vertex ids in "
            f"0..{(n_source - 1) if n_source is not None else 'n-1'} (found {ids.min()}..{ids.max()})",
        )
    return ids


@dataclass
class Correspondence:
    """R ground-truth pairs between a source M and a target N.

    ``full`` is true when every target vertex has its source vertex (``corr_N`` is
    ``arange(n_N)``): then C can be computed by projection; otherwise by least squares.
    ``kind`` is ``identity``, ``vts`` or ``map``; landmark indices refer to vertex ids for
    ``identity`` and ``map`` (target vertex ids for ``map``), and to rows for ``vts``.
    """

    corr_M: np.ndarray
    corr_N: np.ndarray
    kind: str

    @property
    def full(self):
        return len(self.corr_N) > 0 and np.array_equal(self.corr_N, np.arange(len(self.corr_N)))

    @classmethod
    def identity(cls, n_M, n_N, name="identity"):
        if n_M != n_N:
            raise InputError(name, f"needs equal vertex counts (source {n_M}, target {n_N})")
        return cls(np.arange(n_M), np.arange(n_N), "identity")

    @classmethod
    def from_vts(cls, vts_M, vts_N, n_M, n_N):
        a, b = read_vts(vts_M, n_M), read_vts(vts_N, n_N)
        if len(a) != len(b):
            raise InputError(
                vts_N, f"has {len(b)} rows but {vts_M} has {len(a)}: .vts files must list the same template points"
            )
        return cls(a, b, "vts")

    @classmethod
    def from_map(cls, path, n_M, n_N):
        return cls(read_map(path, n_M, n_N), np.arange(n_N), "map")

    @classmethod
    def from_specs(cls, spec_M, spec_N, n_M, n_N):
        """``identity``/``identity``, two ``.vts`` paths, or ``map`` with a map-file path for
        the target (``spec_N``)."""
        if spec_M == "identity" and spec_N == "identity":
            return cls.identity(n_M, n_N)
        if spec_M == "map":
            return cls.from_map(spec_N, n_M, n_N)
        if str(spec_M).endswith(".vts") and str(spec_N).endswith(".vts"):
            return cls.from_vts(spec_M, spec_N, n_M, n_N)
        raise InputError(
            "correspondence",
            f"unsupported pair of specs ({spec_M!r}, {spec_N!r}); "
            "use 'identity identity', two .vts paths, or 'map MAPFILE'",
        )

    def landmarks(self, indices, name="landmarks"):
        """Landmark pairs (lm_M, lm_N) from indices into the correspondence (see class doc)."""
        idx = np.asarray(indices, dtype=np.int64).ravel()
        if idx.size == 0:
            return idx, idx
        if self.kind == "vts":
            if idx.min() < 0 or idx.max() >= len(self.corr_M):
                raise InputError(name, f"vts rows must be in 0..{len(self.corr_M) - 1}, got {idx.min()}..{idx.max()}")
            return self.corr_M[idx], self.corr_N[idx]
        pos = {int(v): r for r, v in enumerate(self.corr_N)}
        missing = [int(i) for i in idx if int(i) not in pos]
        if missing:
            raise InputError(
                name,
                f"vertex ids out of range or without correspondence: {missing[:5]} "
                f"(target has {len(self.corr_N)} corresponded vertices)",
            )
        rows = np.array([pos[int(i)] for i in idx])
        return self.corr_M[rows], self.corr_N[rows]


def identity_problem(a, b, n_a, n_b, shared):
    """Whether the vertex order of meshes ``a`` and ``b`` (file names) can be their
    correspondence (``identity``): ``(problem, note)``, each a text or None.

    ``identity`` means one connectivity (the FAUST registrations, TOSCA's classes; the order of
    the faces may differ). Other vertex counts, or fewer than :data:`IDENTITY_MIN_SHARED` of the
    triangles in common (unrelated vertex orders: the AGE would be meaningless), are a problem; a
    few triangles added or removed (non-manifold fins, a hole) a note. ``shared``: a callable
    giving the share of common triangles (:func:`pcgau.geometry.mesh.shared_triangles`), called
    only when the vertex counts agree. The command line and the workflow both ask this.
    """
    from .mesh import IDENTITY_MIN_SHARED

    if n_a != n_b:
        return f"identity needs the same vertices on every shape: {a} has {n_a}, {b} has {n_b}", None
    share = shared()
    if share < IDENTITY_MIN_SHARED:
        return (
            f"identity needs one connectivity: {a} and {b} have {n_a} vertices each but share "
            f"{100 * share:.0f}% of their triangles"
        ), None
    if share < 1:
        return None, (
            f"identity: {b} shares {100 * share:.1f}% of its triangles with {a}; "
            "the vertex order is taken as the correspondence"
        )
    return None, None


def of_kind(kind, files, n_M, n_N):
    """The ground truth of a pair as a dataset of the workflow gives it: ``identity``, ``vts``
    (files: the two .vts), ``map`` (the map file) or ``none`` (returns None)."""
    if kind == "none":
        return None
    if kind == "identity":
        return Correspondence.identity(n_M, n_N)
    if kind == "vts":
        return Correspondence.from_vts(files[0], files[1], n_M, n_N)
    if kind == "map":
        return Correspondence.from_map(files[0], n_M, n_N)
    raise InputError("correspondence", f"unknown kind {kind!r}")


def landmark_pairs(spec, corr=None, source=None):
    """Landmark vertex ids (lm_M, lm_N) of a pair, each (p,) int64, from a spec:

    - None: no landmarks;
    - ``{"indices": [...]}``: indices resolved through ``corr`` (vertex ids for identity, rows
      for vts, target vertex ids for map; :meth:`Correspondence.landmarks`);
    - ``{"M": [...], "N": [...]}``: vertex ids on each shape;
    - ``{"fps": N}``: N corresponded points spread by Euclidean farthest point sampling on the
      ``source`` Shape (deterministic).

    The command line's ``--landmarks`` and the workflow's ``landmarks`` both come here.
    """
    from .sampling import fps_euclidean

    if not spec:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    if "M" in spec:
        return np.asarray(spec["M"], np.int64), np.asarray(spec["N"], np.int64)
    if corr is None:
        raise InputError("landmarks", "landmarks given as indices or {fps: N} need a correspondence")
    if "fps" in spec:
        rows = fps_euclidean(source.V[corr.corr_M], spec["fps"])
        return corr.corr_M[rows], corr.corr_N[rows]
    return corr.landmarks(spec["indices"])
