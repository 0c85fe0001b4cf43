"""A pyFM ``TriMesh`` that carries a pcgau basis, for pyFM's ``FunctionalMapping``.

    from pyFM.functional import FunctionalMapping
    from pcgau.interop.pyfm import lb_descriptors, trimesh

    m1, m2 = trimesh("tr_reg_000.off", k=60), trimesh("tr_reg_020.off", k=60)  # PC-GAU, 60 atoms
    fm = FunctionalMapping(m1, m2)
    fm.add_descriptors(*lb_descriptors(m1, m2, landmarks=[500, 1500, 2500, 3500, 4500, 5500]))
    fm.fit(K=(20, 20))                      # C (20, 20) in the PC-GAU atoms
    C = fm.zoomout_refine(nit=40)           # 20 -> 60 atoms: the 60 held are enough
    p2p = fm.get_p2p(FM=C)                  # target -> source, as pcgau's maps

pyfmaps (``pip install pyfmaps``) is needed only here; it is imported when a function of this
module is called.

What the mesh holds
-------------------
- ``vertices``: pcgau's unit-area vertices (:func:`pcgau.geometry.shape.load_shape` scales about the
  origin; pyFM's ``area_normalize`` also keeps the centre of mass in place, a translation that
  changes nothing intrinsic), the file's faces and vertex order.
- ``mass`` and ``stiffness``: pyFM's own (``compute_operators()``: lumped one-third-area mass and
  cotangent weights), built from these vertices. pyFM's lumped mass is pcgau's: on the FAUST
  registrations the two diagonals are bit-identical, so the basis is orthonormal in the mass
  pyFM uses (``max |Phi^T A_pyFM Phi - I|`` = 7e-16 for PC-GAU, k = 60, on tr_reg_000). The
  stiffness matrices agree to 2e-12 (relative; the cotangents are computed by other formulas).
- ``eigenvectors``: the basis (n, k), k the largest size pyFM will be asked for.
- ``eigenvalues``: the Dirichlet energies ``diag(Phi^T W Phi)`` of the atoms (unless ``values``
  is given). For LB they are its eigenvalues; for any other basis they are only what pyFM reads
  in their place (see the limits).

Limits: what of pyFM is valid with a basis that is not LB
---------------------------------------------------------
Valid for any basis orthonormal in the mass: point-wise maps from C (``get_p2p``, nearest
neighbours of the embeddings), C from a point-wise map (``pyFM.spectral.mesh_p2p_to_FM``),
``zoomout_refine`` and ``icp_refine`` (projections and orthogonal alignments), ``transfer``,
``project`` and ``unproject``. ZoomOut grows the basis in column order; pcgau's bases are nested
(the first k atoms of a larger basis are the smaller one), ordered as the paper's ZoomOut uses
them (PC-GAU by decreasing explained energy).

Not valid, because pyFM takes ``eigenvalues``/``eigenvectors`` to be LB eigenpairs:

- the descriptors of ``preprocess(descr_type="WKS" | "HKS")`` would be built from the atoms and
  the energies above, and mean nothing. Call ``preprocess(descr_type=None, k_process=k,
  k_descr=k)`` or skip it (``fit`` does not need it when the mesh has a basis) and give LB
  descriptors with ``fm.add_descriptors(...)``: :func:`lb_descriptors` computes pyFM's own
  WKS/HKS on LB copies of the two meshes; :func:`pcgau.matching.descriptors.no17_descriptors` gives
  pcgau's NO17 ones.
- ``fit``'s Laplacian commutativity term (``w_lap``) compares ``eigenvalues`` entry by entry,
  that is, it treats the Laplacian as diagonal in the basis. For PC-GAU it is not
  (``Phi^T W Phi`` has 28% of its Frobenius norm off the diagonal on FAUST, and the energies
  are not increasing), so the term only pulls C towards atoms of similar smoothness; pcgau's
  NO17 uses the whole matrix. ``w_lap=0`` removes it. ``fit`` also starts from ``C[0, 0] = ±1``
  (pyFM assumes a constant first eigenfunction; PC-GAU's first atom is positive, not constant):
  a start only.
- the conformal shape difference (``compute_SD``), pyFM's consistent maps (``pyFM.FMN``) and
  anything else built on LB eigenvalues.
- rescaling the mesh (``mesh.scale``) rescales the atoms as it would LB's, but PC-GAU is defined
  at unit area (sigma): build a new mesh instead. Moving the vertices drops the basis.

Sizes: the mesh holds k atoms, so ``fit(K=(k1, k2))`` needs ``k1, k2 <= k`` and ZoomOut from k0
needs ``k0 + nit * step <= k``: build the mesh with k the largest size needed (60 for ZoomOut
20 -> 60). pyFM's ``TriMesh.process(k)`` (which ``preprocess`` calls with ``max(k_process,
k_descr)``, 200 by default) recomputes LB when the mesh holds fewer than k eigenvectors and
truncates them to k when it holds more. The mesh is therefore a :class:`BasisTriMesh`, a
``TriMesh`` whose ``process`` is the one method changed: it keeps the basis whole, and asked for
more atoms than it holds it raises :class:`~pcgau.errors.InputError` instead of replacing the
basis with LB silently. Nothing of pyFM is patched.
"""

import functools
import os

import numpy as np

from ..defaults import DEFAULTS
from ..errors import InputError

#: the largest ``|Phi^T A Phi - I|`` accepted for a basis given as an array (pcgau's: ~1e-15)
ORTHONORMAL_TOL = 1e-6


def _pyfm():
    """The ``pyFM`` package, or a one-line :class:`InputError` saying how to install it."""
    try:
        import pyFM.functional
        import pyFM.mesh
    except ImportError:
        raise InputError("pyFM", "not installed; pcgau.interop.pyfm needs it: pip install pyfmaps") from None
    return pyFM


@functools.cache
def _basis_trimesh_class():
    TriMesh = _pyfm().mesh.TriMesh

    class BasisTriMesh(TriMesh):
        """A pyFM ``TriMesh`` whose ``eigenvectors`` are a fixed basis (see the module's notes).

        Only :meth:`process` differs from pyFM's: it never recomputes nor truncates the basis.
        """

        def process(self, k=200, skip_normals=True, intrinsic=False, robust=False, verbose=False):
            """Keep the basis (all its atoms); refuse a k above the atoms held.

            pyFM's ``process`` would compute k LB eigenpairs in place of a basis of fewer atoms,
            and cut a larger one to k (a later ZoomOut beyond k would then fail).
            """
            if self.eigenvectors is None:
                raise InputError(
                    self.name or "mesh",
                    "the basis was dropped when the vertices changed; build a new mesh with pcgau.interop.pyfm.trimesh",
                )
            held = self.eigenvectors.shape[1]
            if k > held:
                raise InputError(
                    self.name or "mesh",
                    f"pyFM asks for {k} eigenvectors but the mesh holds a basis of "
                    f"{held} atoms; build it with k={k}, or call preprocess("
                    f"descr_type=None, k_process={held}, k_descr={held})",
                )
            if not skip_normals:
                _ = self.face_normals
            return self

    BasisTriMesh.__module__ = __name__
    BasisTriMesh.__qualname__ = "BasisTriMesh"
    return BasisTriMesh


def __getattr__(name):
    """``BasisTriMesh``, made when first asked for (it subclasses pyFM's ``TriMesh``)."""
    if name == "BasisTriMesh":
        return _basis_trimesh_class()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def trimesh(shape, basis=DEFAULTS["basis"], k=None, values=None, workers=None, **params):
    """A pyFM mesh of ``shape`` at unit area whose ``eigenvectors`` are a pcgau basis.

    Parameters
    ----------
    shape : a :class:`pcgau.geometry.shape.Shape`, or the path of a mesh file (read, checked and scaled to
        unit area by :func:`pcgau.geometry.shape.load_shape`)
    basis : the name of a registered basis (``pcgau``, the default, ``lb``, ``hybrid``, ...; see
        :mod:`pcgau.registry`), computed by :func:`pcgau.pipeline.basis` with ``k``, ``workers``
        and ``params``; or an (n, k) array, orthonormal in the mass of ``shape``
    k : the atoms the mesh holds: the largest size pyFM will use (``fit``'s K; ZoomOut's
        ``k0 + nit * step``). Default 60 for a named basis, every column of an array
    values : (k,) what pyFM reads as ``eigenvalues``; default the Dirichlet energies of the atoms,
        ``diag(Phi^T W Phi)`` (the eigenvalues, for LB)
    params : the basis's parameters (PC-GAU: ``q``, ``sigma``, ``normalize``, ``sampling``)

    Returns
    -------
    :class:`BasisTriMesh` (a ``pyFM.mesh.TriMesh``) with ``eigenvectors`` (n, k) float64,
    ``eigenvalues`` (k,), and pyFM's ``mass`` and ``stiffness``.
    """
    _pyfm()
    from ..geometry.shape import Shape, load_shape

    if not isinstance(shape, Shape):
        if not isinstance(shape, (str, os.PathLike)):
            raise InputError("shape", f"expected a pcgau Shape or a mesh file's path, got {type(shape).__name__}")
        shape = load_shape(shape)
    Phi = _atoms(shape, basis, k, workers, params)
    mesh = _basis_trimesh_class()(shape.V, shape.F, name=shape.name or None)
    mesh.compute_operators()  # pyFM's lumped mass and cotangent weights
    _check_orthonormal(Phi, mesh.mass, basis if isinstance(basis, str) else "basis")
    mesh.eigenvectors = Phi
    mesh.eigenvalues = _values(Phi, mesh.stiffness, values)
    return mesh


def _atoms(shape, basis, k, workers, params):
    """The (n, k) float64 atoms: computed for a basis name, checked for an array."""
    from ..errors import check_positive_int

    if isinstance(basis, str):
        from ..pipeline import basis as compute

        k = DEFAULTS["k"] if k is None else k
        return np.ascontiguousarray(compute(shape, basis, k=k, workers=workers, **params), dtype=np.float64)
    if params:
        raise InputError(
            "basis",
            f"parameters ({', '.join(sorted(params))}) are for a basis given by name, not for an array of atoms",
        )
    Phi = np.asarray(basis, dtype=np.float64)
    if Phi.ndim != 2 or Phi.shape[0] != shape.n:
        raise InputError(
            "basis", f"expected an array ({shape.n}, k) for a mesh of {shape.n} vertices, got shape {Phi.shape}"
        )
    if not np.isfinite(Phi).all():
        raise InputError("basis", "holds NaN or infinite values")
    k = Phi.shape[1] if k is None else check_positive_int("k", k, Phi.shape[1], "the basis's columns")
    return np.ascontiguousarray(Phi[:, :k])


def _check_orthonormal(Phi, mass, what):
    err = np.abs(Phi.T @ (mass @ Phi) - np.eye(Phi.shape[1])).max()
    if not err <= ORTHONORMAL_TOL:
        raise InputError(
            what, f"not orthonormal in the mesh's mass: max |Phi^T A Phi - I| = {err:.2g} (at most {ORTHONORMAL_TOL:g})"
        )


def _values(Phi, stiffness, values):
    """What pyFM reads as eigenvalues: ``values`` checked, or the Dirichlet energies."""
    if values is None:
        return np.einsum("ij,ij->j", Phi, stiffness @ Phi)
    values = np.asarray(values, dtype=np.float64)
    if values.shape != (Phi.shape[1],) or not np.isfinite(values).all():
        raise InputError("values", f"expected {Phi.shape[1]} finite numbers, one per atom, got shape {values.shape}")
    return values.copy()


def lb_descriptors(mesh1, mesh2, **preprocess):
    """PyFM's own descriptors (WKS or HKS, with landmarks if given) from LB eigenpairs of the two
    meshes' geometry, whatever basis the meshes carry.

    ``preprocess`` are the keywords of pyFM's ``FunctionalMapping.preprocess`` (``n_descr``,
    ``descr_type``, ``landmarks``, ``subsample_step``, ``k_process``, ``k_descr``, ...), run on
    plain LB copies of ``mesh1`` and ``mesh2`` (same vertices and faces). Returns ``(descr1
    (n1, p), descr2 (n2, p))``, normalized in the mass as pyFM does, for
    ``FunctionalMapping.add_descriptors``.
    """
    pyFM = _pyfm()
    TriMesh, FunctionalMapping = pyFM.mesh.TriMesh, pyFM.functional.FunctionalMapping
    if preprocess.get("descr_type", "WKS") is None:
        raise InputError("descr_type", "lb_descriptors computes WKS or HKS descriptors, not None")
    plain = [TriMesh(m.vertices, m.faces, name=m.name) for m in (mesh1, mesh2)]
    fm = FunctionalMapping(*plain)
    fm.preprocess(**preprocess)
    return fm.descr1, fm.descr2
