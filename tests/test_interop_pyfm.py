"""pcgau.interop.pyfm: pyFM's FunctionalMapping run in a pcgau basis.

The fast tests use a small torus: the mesh holds exactly the registry's basis, in pyFM's mass,
and pyFM's preprocess can neither replace it with LB nor cut it. The real-data tests run pyFM's
own pipeline in the PC-GAU basis on FAUST tr_reg_000 -> tr_reg_020 (ground truth: identity)
and compare its AGE with pcgau's on the same maps: the ground-truth C at k = 60, and ZoomOut
20 -> 60 from the one C that pyFM's fit gives.
"""

import pickle
import sys

import numpy as np
import pytest

from meshes import torus, write_off
from pcgau import pipeline
from pcgau.errors import InputError
from pcgau.geometry.correspondence import Correspondence
from pcgau.geometry.shape import load_shape
from pcgau.interop.pyfm import lb_descriptors, trimesh

Q, K = 100, 10  # torus: 500 vertices


@pytest.fixture(scope="module")
def torus_path(tmp_path_factory):
    V, F = torus(bend=0.3)
    return write_off(tmp_path_factory.mktemp("pyfm") / "torus.off", V, F)


def test_mesh_holds_the_registry_basis_in_pyfm_mass(torus_path):
    m = trimesh(torus_path, "pcgau", k=K, q=Q, sigma=0.05)
    S = load_shape(torus_path)
    Phi = pipeline.basis(S, "pcgau", k=K, q=Q, sigma=0.05)
    assert type(m).__name__ == "BasisTriMesh" and m.name == "torus"
    assert np.array_equal(m.eigenvectors, Phi)  # the same unit-area vertices, the same basis
    assert np.array_equal(m.vertices, S.V) and np.array_equal(m.faces, S.F)
    assert np.array_equal(m.mass.diagonal(), S.mass.diagonal())  # pyFM's lumped mass is pcgau's
    assert abs(m.area - 1.0) < 1e-12
    assert np.abs(Phi.T @ (m.mass @ Phi) - np.eye(K)).max() < 1e-12
    energies = np.einsum("ij,ij->j", Phi, S.stiffness @ Phi)
    assert np.allclose(m.eigenvalues, energies, rtol=1e-9, atol=0)
    back = pickle.loads(pickle.dumps(m))  # the class is found again by name
    assert type(back) is type(m) and np.array_equal(back.eigenvectors, Phi)


def test_lb_values_are_its_eigenvalues(torus_path):
    S = load_shape(torus_path)
    m = trimesh(S, "lb", k=K)
    evals, Phi = S.lb(K)
    assert np.array_equal(m.eigenvectors, Phi)
    assert np.allclose(m.eigenvalues, evals, rtol=1e-8, atol=1e-10)


def test_preprocess_keeps_the_basis_or_refuses(torus_path):
    from pyFM.functional import FunctionalMapping

    m1 = trimesh(torus_path, "pcgau", k=K, q=Q)
    fm = FunctionalMapping(m1, trimesh(torus_path, "pcgau", k=K, q=Q))
    fm.preprocess(descr_type=None, k_process=K, k_descr=K)
    assert np.array_equal(fm.mesh1.eigenvectors, m1.eigenvectors)
    fm.mesh1.process(4)  # pyFM's own would cut the basis to 4 atoms
    assert fm.mesh1.eigenvectors.shape == (m1.n_vertices, K)
    with pytest.raises(
        InputError,
        match=r"^torus: pyFM asks for 200 eigenvectors but the mesh holds a basis "
        r"of 10 atoms; build it with k=200, or call preprocess\(descr_type=None, "
        r"k_process=10, k_descr=10\)$",
    ):
        fm.preprocess(descr_type=None)  # k_process=200 by default
    assert np.array_equal(fm.mesh1.eigenvectors, m1.eigenvectors)


def test_plain_pyfm_mesh_replaces_an_assigned_basis(torus_path):
    """Why the mesh is a BasisTriMesh: a plain TriMesh with eigenvectors assigned gets LB back."""
    from pyFM.functional import FunctionalMapping
    from pyFM.mesh import TriMesh

    S = load_shape(torus_path)
    Phi = pipeline.basis(S, "pcgau", k=K, q=Q)
    plain = [TriMesh(S.V, S.F) for _ in range(2)]
    for m in plain:
        m.compute_operators()
        m.eigenvectors, m.eigenvalues = Phi, np.arange(K, dtype=float)
    fm = FunctionalMapping(*plain)
    fm.preprocess(descr_type=None, k_process=2 * K, k_descr=2 * K)
    assert fm.mesh1.eigenvectors.shape == (S.n, 2 * K)
    assert np.allclose(fm.mesh1.eigenvalues, S.lb(2 * K)[0], rtol=1e-6, atol=1e-8)


def test_array_basis_is_checked(torus_path):
    S = load_shape(torus_path)
    Phi = pipeline.basis(S, "pcgau", k=K, q=Q)
    assert trimesh(S, Phi, k=4).eigenvectors.shape == (S.n, 4)
    with pytest.raises(InputError, match=r"^basis: not orthonormal in the mesh's mass: max \|Phi\^T A Phi - I\| = "):
        trimesh(S, 2 * Phi)
    with pytest.raises(InputError, match=r"^basis: expected an array \(500, k\)"):
        trimesh(S, Phi[:-1])
    with pytest.raises(InputError, match=r"^basis: parameters \(q\) are for a basis given by name"):
        trimesh(S, Phi, q=Q)
    with pytest.raises(InputError, match=r"^values: expected 10 finite numbers"):
        trimesh(S, Phi, values=np.ones(3))
    with pytest.raises(InputError, match=r"^basis: unknown basis 'nope'"):
        trimesh(S, "nope")


def test_without_pyfm_one_line_error(torus_path, monkeypatch):
    for name in ("pyFM", "pyFM.mesh", "pyFM.functional"):
        monkeypatch.setitem(sys.modules, name, None)  # import pyFM raises ImportError
    with pytest.raises(InputError) as exc:
        trimesh(torus_path)
    assert str(exc.value) == "pyFM: not installed; pcgau.interop.pyfm needs it: pip install pyfmaps"


# ----- FAUST tr_reg_000 -> tr_reg_020, PC-GAU k = 60 (q = 1000, sigma = 0.05) -------------------

SRC, TGT = "faust/tr_reg_000.off", "faust/tr_reg_020.off"


@pytest.fixture(scope="module")
def faust(real):
    """``pyFM``'s FunctionalMapping on the pair with pcgau's PC-GAU bases (the realdata cache's), after
    pyFM's preprocess (keeping the basis) and with pyFM's LB WKS descriptors."""
    from pyFM.functional import FunctionalMapping

    M, N = real.shape(SRC), real.shape(TGT)
    PM, PN = real.pcgau_basis(SRC), real.pcgau_basis(TGT)
    m1, m2 = trimesh(M, PM), trimesh(N, PN)
    fm = FunctionalMapping(m1, m2)
    fm.preprocess(descr_type=None, k_process=real.K, k_descr=real.K)
    # as tests/test_real_matching.py runs pyFM in LB: WKS with the 6 landmarks
    fm.add_descriptors(
        *lb_descriptors(
            m1,
            m2,
            n_descr=100,
            descr_type="WKS",
            landmarks=real.FAUST_LANDMARKS,
            subsample_step=5,
            k_process=100,
            k_descr=100,
        )
    )
    corr = Correspondence.identity(M.n, N.n)
    return fm, M, N, PM, PN, corr


def _same_basis(fm, PM, PN):
    return np.array_equal(fm.mesh1.eigenvectors, PM) and np.array_equal(fm.mesh2.eigenvectors, PN)


def test_faust_gt_map_pyfm_equals_pcgau(faust):
    """The ground-truth C at k = 60: pyFM's p2p_to_FM and pcgau's gt method compute the same
    projection ``Phi_N^T A_N Phi_M[p2p]`` with the same mass (measured: identical C and identical
    maps, AGE 0.006923 on both sides). The two nearest-neighbour searches (sklearn's brute force
    in pyFM, pcgau's exact search) can differ only at near-ties, which move a vertex to a
    neighbour about one edge (0.01 at unit area) away: at most 0.1% of the vertices and 0.1% of
    the AGE are allowed."""
    import pyFM.spectral

    fm, M, N, PM, PN, corr = faust
    # pyFM's lumped mass is pcgau's, so the basis is orthonormal in the inner product pyFM uses
    assert np.array_equal(fm.mesh2.mass.diagonal(), N.mass.diagonal())
    assert np.abs(PN.T @ (fm.mesh2.mass @ PN) - np.eye(60)).max() < 1e-12
    C_pyfm = pyFM.spectral.mesh_p2p_to_FM(corr.corr_M, fm.mesh1, fm.mesh2, dims=60)
    p2p_pyfm = fm.get_p2p(FM=C_pyfm)
    C_ours, p2p_ours = pipeline.match(M, N, PM, PN, "gt", corr, k=60)
    assert C_pyfm.shape == C_ours.shape == (60, 60)
    assert np.abs(C_pyfm - C_ours).max() <= 1e-12
    assert np.mean(p2p_pyfm == p2p_ours) >= 0.999
    _, age_pyfm = pipeline.evaluate(M, p2p_pyfm, corr)
    _, age_ours = pipeline.evaluate(M, p2p_ours, corr)
    print(f"GT k=60 AGE: pyFM {age_pyfm:.6f}, pcgau {age_ours:.6f}; same map on {np.mean(p2p_pyfm == p2p_ours):.2%}")
    assert age_ours < 0.01  # PC-GAU's GT map on FAUST (LB's: about 0.012)
    assert abs(age_pyfm - age_ours) <= 1e-3 * age_ours
    assert _same_basis(fm, PM, PN)


def test_faust_zoomout_pyfm_equals_pcgau(faust):
    """``pyFM``'s fit at 20 atoms (its LB WKS descriptors), then ZoomOut 20 -> 60 from that one C0
    by pyFM (zoomout_refine, 40 steps of 1) and by pcgau (pipeline.zoomout_map, as match runs it
    after NO17). Both iterate the same projection and nearest-neighbour step (measured: identical
    final maps, AGE 0.00978 on both sides); a near-tie settled otherwise in one of the 41 searches
    changes one row of the pulled-back basis and may spread to a few more vertices over the later
    iterations, so 1% of the vertices and 1% of the AGE are allowed."""
    fm, M, N, PM, PN, corr = faust
    fm.fit(K=(20, 20))
    C0 = fm.FM_12
    assert _same_basis(fm, PM, PN)
    C_pyfm = fm.zoomout_refine(C0, nit=40, step=1)
    p2p_pyfm = fm.get_p2p(FM=C_pyfm)
    assert _same_basis(fm, PM, PN)  # ZoomOut ran in our 60 atoms, no LB was computed
    C_ours, p2p_ours = pipeline.zoomout_map(M, N, C0, PM, PN, k=60)
    assert C_pyfm.shape == C_ours.shape == (60, 60)
    assert np.mean(p2p_pyfm == p2p_ours) >= 0.99
    _, age0 = pipeline.evaluate(M, fm.get_p2p(FM=C0), corr)
    _, age_pyfm = pipeline.evaluate(M, p2p_pyfm, corr)
    _, age_ours = pipeline.evaluate(M, p2p_ours, corr)
    print(
        f"fit k=20 AGE {age0:.6f}; ZoomOut 20->60 AGE: pyFM {age_pyfm:.6f}, pcgau {age_ours:.6f}; "
        f"same map on {np.mean(p2p_pyfm == p2p_ours):.2%}, max |C_pyFM - C_pcgau| {np.abs(C_pyfm - C_ours).max():.1g}"
    )
    assert age_ours < 0.5 * age0  # ZoomOut improves the start
    assert abs(age_pyfm - age_ours) <= 1e-2 * age_ours
