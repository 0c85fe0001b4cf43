"""Ground-truth correspondences in the three formats users bring.

- ``identity``: same vertex count and order on both shapes;
- ``vts``: one ``NAME.vts`` beside each mesh, R lines of 1-based vertex ids; row r of every
  shape's file is the same template point; ``0`` for a template point that is not on the shape
  (a partial shape: its file still has the R lines);
- ``map``: a text file with one 0-based source index per target vertex, ``-1`` for a target
  vertex with no counterpart on the source.

Partial ground truth (:data:`MISSING`): the pairs are the points with a counterpart on both
shapes; the evaluation averages over them and reports the coverage (``coverage`` pair metric).

A :class:`Correspondence` holds the R pairs ``(corr_M[r], corr_N[r])`` of a source M and a
target N, and resolves landmarks given as indices into it. Every format indexes the files'
vertices; when a mesh lost stray pieces (:func:`pcgau.geometry.shape.load_shape`,
``Shape.kept``), :meth:`Correspondence.on` restricts the pairs to the kept vertices and renumbers
them, and landmarks given in the files' terms (vertex ids, ``.vts`` rows) are resolved through it.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import InputError, counted, warn_mesh

#: a point without counterpart, as :func:`read_vts` and :func:`read_map` return it
MISSING = -1


def _read_ints(path):
    """The file's integers, one per line or all on one line (blank lines skipped; a UTF-8
    byte-order mark, as Windows editors write it, too): (R,) int64. Refused with the first line
    that is not one whole number."""
    try:
        with open(path, encoding="utf-8-sig") as fh:
            lines = fh.read().splitlines()
    except OSError as exc:
        raise InputError(path, f"cannot read ({exc.strerror})") from None
    except UnicodeDecodeError:
        raise InputError(path, "not a text file of integers") from None
    tokens = [(i + 1, line.split()) for i, line in enumerate(lines) if line.strip()]
    if not tokens:
        raise InputError(path, "empty correspondence file")
    if len(tokens) == 1:  # one row of ids (a vector saved as a row) reads as one per line
        tokens = [(tokens[0][0], [v]) for v in tokens[0][1]]
    for number, values in tokens:
        if len(values) > 1:  # e.g. "source target" pairs: no reading of them is sure
            raise InputError(path, f"line {number} holds {len(values)} values; one vertex id per line expected")
    ids = [_whole(v) for _, (v,) in tokens]
    if None in ids:
        raise InputError(path, f"line {tokens[ids.index(None)][0]}: expected integers only")
    return np.array(ids, dtype=np.int64)


def _whole(text):
    """The integer ``text`` spells (``7``, ``7.0``, ``7e0``), or None."""
    try:
        value = float(text)
    except ValueError:
        return None
    return int(value) if np.isfinite(value) and value == round(value) else None


def read_vts(path, n=None):
    """Read a ``.vts`` file: 1-based vertex ids, returned 0-based (R,) int64, :data:`MISSING`
    (-1) where the file has 0 (a template point not on this partial shape).

    ``n``: the mesh's vertex count, to check the range.
    """
    ids = _read_ints(path)
    if ids.min() < 0 or (n is not None and ids.max() > n):
        raise InputError(
            path,
            f"vts indices must be 1-based vertex ids in 1..{n if n is not None else 'n'}, or 0 for a "
            f"template point not on the shape (found {ids.min()}..{ids.max()})",
        )
    if ids.max() == 0:
        raise InputError(path, "no template point on the shape (every line is 0)")
    return ids - 1


def read_map(path, n_source=None, n_target=None):
    """Read a map file: one 0-based source vertex id per target vertex, (n_target,) int64,
    :data:`MISSING` (-1) for a target vertex with no counterpart."""
    ids = _read_ints(path)
    if n_target is not None and len(ids) != n_target:
        raise InputError(path, f"map has {len(ids)} entries but the target mesh has {n_target} vertices")
    if ids.min() < MISSING or (n_source is not None and ids.max() >= n_source):
        raise InputError(
            path,
            "map indices must be 0-based source vertex ids in "
            f"0..{(n_source - 1) if n_source is not None else 'n-1'}, or -1 for no counterpart "
            f"(found {ids.min()}..{ids.max()})",
        )
    if ids.max() == MISSING:
        raise InputError(path, "no target vertex has a counterpart (every entry is -1)")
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
    rows: np.ndarray = None  # after :meth:`on` dropped pairs: the file's row of each pair (else None)
    n_rows: int = None  # after :meth:`on`: the file's number of pairs
    target_ids: np.ndarray = None  # after :meth:`on`: the target's id of each vertex of its file, -1 if dropped
    target_points: int = None  # partial ground truth: the target's points in the files (with or without counterpart)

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
        """The rows of two ``.vts`` files on both shapes; rows with 0 on either (partial shapes)
        are left out (``rows``: the file's row of each pair kept)."""
        a, b = read_vts(vts_M, n_M), read_vts(vts_N, n_N)
        if len(a) != len(b):
            raise InputError(
                vts_N, f"has {len(b)} rows but {vts_M} has {len(a)}: .vts files must list the same template points"
            )
        keep = np.flatnonzero((a != MISSING) & (b != MISSING))
        if len(keep) == len(a):
            return cls(a, b, "vts")
        if len(keep) == 0:
            raise InputError(
                vts_N, f"no template point in common with {vts_M} (partial ground truth with no matched point)"
            )
        return cls(a[keep], b[keep], "vts", keep, len(a), target_points=int(np.sum(b != MISSING)))

    @classmethod
    def from_map(cls, path, n_M, n_N):
        """A map file's pairs: each target vertex with its source vertex, but those of -1."""
        ids = read_map(path, n_M, n_N)
        has = np.flatnonzero(ids != MISSING)
        return cls(ids[has], has, "map", target_points=None if len(has) == len(ids) else len(ids))

    @property
    def partial(self):
        """Whether the ground truth has points without counterpart (a map's -1, a ``.vts``'s 0)."""
        return self.target_points is not None

    @property
    def coverage(self):
        """The share of the target's ground-truth points that have a counterpart on the source: 1
        but for partial ground truth (a map's entries but the -1 ones; the ``.vts`` rows on the
        target that are on the source too)."""
        return 1.0 if self.target_points is None else len(self.corr_N) / self.target_points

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

    def on(self, M, N):
        """The correspondence, read in the files' vertex ids, on the shapes M and N
        (:class:`~pcgau.geometry.shape.Shape`), which may have lost stray pieces (``kept``): the
        pairs whose vertices were both kept, renumbered to the shapes' ids (itself when neither
        lost any). Landmarks are then still given in the files' terms (:meth:`landmarks`)."""
        if M.kept is None and N.kept is None:
            return self
        fM, fN = M.from_file(), N.from_file()
        a, b = fM[self.corr_M], fN[self.corr_N]
        keep = np.flatnonzero((a >= 0) & (b >= 0))
        rows = keep if self.rows is None else self.rows[keep]
        n_rows = len(self.corr_M) if self.n_rows is None else self.n_rows
        total = None if self.target_points is None else self.target_points - (len(a) - len(keep))
        return Correspondence(a[keep], b[keep], self.kind, rows, n_rows, fN, total)

    def landmarks(self, indices, name="landmarks"):
        """Landmark pairs (lm_M, lm_N) from indices into the correspondence (see class doc), in the
        files' terms: a landmark on a vertex dropped with a stray piece is an :class:`InputError`."""
        idx = np.asarray(indices, dtype=np.int64).ravel()
        if idx.size == 0:
            return idx, idx
        if self.kind == "vts":
            total = len(self.corr_M) if self.n_rows is None else self.n_rows
            if idx.min() < 0 or idx.max() >= total:
                raise InputError(name, f"vts rows must be in 0..{total - 1}, got {idx.min()}..{idx.max()}")
            return self._pairs_at(self._rows_of(idx, name))
        if self.target_ids is not None:
            bad = [int(i) for i in idx if not 0 <= i < len(self.target_ids)]
            if bad:
                raise InputError(name, f"vertex id {bad[0]} out of range (the target file has {len(self.target_ids)})")
            dropped = [int(i) for i in idx if self.target_ids[i] < 0]
            if dropped:
                raise InputError(name, f"target vertex {dropped[0]} lies on a stray piece dropped from its mesh")
            idx = self.target_ids[idx]
        pos = {int(v): r for r, v in enumerate(self.corr_N)}
        missing = [int(i) for i in idx if int(i) not in pos]
        if missing:
            if self.target_ids is not None:  # its source vertex was dropped
                raise InputError(name, f"the source vertex of landmark {missing[0]} lies on a dropped stray piece")
            raise InputError(
                name,
                f"vertex ids out of range or without correspondence: {missing[:5]} "
                f"(target has {len(self.corr_N)} corresponded vertices)",
            )
        return self._pairs_at(np.array([pos[int(i)] for i in idx]))

    def _rows_of(self, file_rows, name):
        """Our row of each of the file's ``file_rows``; a row dropped with a stray piece raises."""
        if self.rows is None:
            return file_rows
        pos = -np.ones(self.n_rows, np.int64)
        pos[self.rows] = np.arange(len(self.rows))
        dropped = [int(r) for r in file_rows if pos[r] < 0]
        if dropped:
            raise InputError(
                name,
                f"vts row {dropped[0]} has no counterpart: it is not on the source or target (a partial shape, "
                "or a stray piece dropped from its mesh)",
            )
        return pos[file_rows]

    def _pairs_at(self, rows):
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


def of_shapes(kind, files, M, N):
    """:func:`of_kind` for the :class:`~pcgau.geometry.shape.Shape` s M and N, read in the files'
    vertex ids and restricted to the shapes' vertices (:meth:`Correspondence.on`), or None."""
    corr = of_kind(kind, files, M.n_file, N.n_file)
    return None if corr is None else corr.on(M, N)


def mirrored(kind, files, M, N):
    """The mirrored ground truth of a pair (each point against the left/right mirror of its
    counterpart), read in the files' vertex ids and restricted to the
    :class:`~pcgau.geometry.shape.Shape` s M and N (:meth:`Correspondence.on`); None without files.

    - ``vts``: ``files`` = (SOURCE.sym.vts, TARGET.vts): row r of the target's ``.vts`` against
      row r of the source's ``.sym.vts`` (the mirror of that template point, 1-based ids, as in
      FAUST_r and TOSCA_r);
    - ``identity``: ``files`` = (MIRROR,): a map of the template onto itself, one 0-based vertex id
      per line, line i the mirror of vertex i: target vertex i against source vertex MIRROR[i].

    The command line's ``--symmetry`` and the workflow's ``symmetry:`` both come here."""
    files = list(files or ())
    if not files:
        return None
    if kind == "vts" and len(files) == 2:
        sym = Correspondence.from_vts(files[0], files[1], M.n_file, N.n_file)
    elif kind == "identity" and len(files) == 1:
        sym = Correspondence.from_map(files[0], M.n_file, N.n_file)
    else:
        raise InputError(
            "symmetry",
            f"a mirrored ground truth goes with a vts correspondence (the source's .sym.vts) or identity "
            f"(the template's mirror file), not with {kind}",
        )
    return sym.on(M, N)


def landmark_pairs(spec, corr=None, source=None, target=None):
    """Landmark vertex ids (lm_M, lm_N) of a pair, each (p,) int64, from a spec:

    - None: no landmarks;
    - ``{"indices": [...]}``: indices resolved through ``corr`` (vertex ids for identity, rows
      for vts, target vertex ids for map; :meth:`Correspondence.landmarks`);
    - ``{"M": [...], "N": [...]}``: vertex ids of each file (renumbered to the ``source`` and
      ``target`` Shapes' ids when they lost stray pieces);
    - ``{"fps": N}``: N corresponded points spread by Euclidean farthest point sampling on the
      ``source`` Shape, from its first corresponded point (deterministic); ``{"fps": N, "seed": S}``
      starts from the corresponded point ``numpy.random.default_rng(S)`` draws instead (seed 0 is
      the first point), to repeat an experiment with other landmarks.

    The command line's ``--landmarks`` and the workflow's ``landmarks`` both come here.
    """
    from .sampling import fps_euclidean

    if not spec:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    if "M" in spec:
        return _warn_repeats(_on_shape(spec["M"], source, "source"), _on_shape(spec["N"], target, "target"))
    if corr is None:
        raise InputError("landmarks", "landmarks given as indices or {fps: N} need a correspondence")
    if "fps" in spec:
        seed = int(spec.get("seed", 0))
        start = int(np.random.default_rng(seed).integers(len(corr.corr_M))) if seed else 0
        rows = fps_euclidean(source.V[corr.corr_M], spec["fps"], start)
        return corr.corr_M[rows], corr.corr_N[rows]
    return _warn_repeats(*corr.landmarks(spec["indices"]))


def _warn_repeats(lm_M, lm_N):
    """``(lm_M, lm_N)``, with one warning if a landmark pair is given more than once (a typo, most
    likely: the method runs, each copy weighing its heat-kernel descriptor once more in NO17)."""
    if len(lm_M) == len(lm_N) and len(lm_M):
        pairs, counts = np.unique(np.column_stack([lm_M, lm_N]), axis=0, return_counts=True)
        if (counts > 1).any():
            (a, b), c = pairs[np.argmax(counts > 1)], counts[np.argmax(counts > 1)]
            warn_mesh(
                "landmarks",
                f"{counted(len(lm_M) - len(pairs), 'landmark')} repeat another (e.g. source vertex {a} with "
                f"target vertex {b}, {c} times); each copy weighs its heat-kernel descriptor once more in NO17",
            )
    return lm_M, lm_N


def _on_shape(ids, shape, which):
    """Vertex ids of a file as the ids of its ``shape`` (which may have lost stray pieces)."""
    ids = np.asarray(ids, np.int64)
    if shape is None or shape.kept is None:
        return ids
    own = shape.from_file()
    if ids.size and (ids.min() < 0 or ids.max() >= len(own)):
        raise InputError("landmarks", f"{which} vertex ids must be in 0..{len(own) - 1}")
    out = own[ids]
    if (out < 0).any():
        first = int(ids[out < 0][0])
        raise InputError("landmarks", f"{which} vertex {first} lies on a stray piece dropped from its mesh")
    return out
