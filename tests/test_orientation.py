"""The orientation-preserving term (Ren et al. 2018): normals and per-face gradients, the operators
``Phi.T A O_f Phi`` for any basis, their energy in NO17, and landmark-free matching."""

import numpy as np
import pytest

import pcgau
from meshes import lumpy_torus, torus
from pcgau import pipeline
from pcgau.defaults import DEFAULTS
from pcgau.errors import InputError
from pcgau.geometry import operators
from pcgau.geometry.shape import Shape
from pcgau.matching import fmaps, orientation
from pcgau.matching.descriptors import no17_descriptors


def _shape(V, F, name="m"):
    V = pcgau.normalize_area(V, F)
    return Shape(name, V, F, pcgau.massmatrix(V, F), pcgau.cotmatrix(V, F))


@pytest.fixture(scope="module")
def lumpy():
    V, F = lumpy_torus(30, 18, stretch=(1.0, 0.8, 0.6))
    S = _shape(V, F)
    evals, Phi = S.lb(60)
    desc = no17_descriptors((evals, Phi), (evals, Phi), S.mass, [], [])[0]
    return S, Phi[:, :20], desc


def test_face_gradient_of_a_linear_function_is_its_tangential_part(lumpy):
    S, _, _ = lumpy
    a = np.array([0.3, -1.2, 0.7])
    n = operators.face_normals(S.V, S.F)
    G = operators.face_gradients(S.V, S.F, S.V @ a)
    assert np.allclose(G, a - (n @ a)[:, None] * n, atol=1e-10)
    assert np.allclose(np.einsum("ij,ij->i", G, n), 0, atol=1e-10)  # tangent
    both = operators.face_gradients(S.V, S.F, np.stack([S.V @ a, S.V[:, 0]], axis=1))
    assert both.shape == (len(S.F), 2, 3) and np.allclose(both[:, 0], G)


def test_normals_point_outward_whatever_the_winding(lumpy):
    S, _, _ = lumpy
    assert operators.signed_volume(S.V, S.F) > 0
    assert operators.signed_volume(S.V, S.F[:, ::-1]) == pytest.approx(-operators.signed_volume(S.V, S.F))
    n = operators.face_normals(S.V, S.F)
    assert np.allclose(operators.face_normals(S.V, S.F[:, ::-1]), n)  # the other winding: the same normals
    assert np.allclose(np.linalg.norm(operators.vertex_normals(S.V, S.F), axis=1), 1)
    # on a torus of axis z and core radius 1, the normal points away from the core circle
    V, F = torus(25, 20)
    c = V[F].mean(axis=1)
    core = c * [1, 1, 0] / np.linalg.norm(c[:, :2], axis=1, keepdims=True)
    for FF in (F, F[:, ::-1]):
        assert np.all(np.einsum("ij,ij->i", c - core, operators.face_normals(V, FF)) > 0)
    G = operators.barycentric_gradients(S.V, S.F)
    assert np.allclose(G.sum(axis=1), 0, atol=1e-9)
    assert np.allclose(operators.barycentric_gradients(S.V, S.F[:, ::-1]), G[:, ::-1])


def test_operators_are_skew_and_a_mirror_reverses_them(lumpy):
    """``r = n x grad f`` is divergence-free on a closed mesh (its flux across an edge is f's
    derivative along it), so the projected operators are skew; a reflection negates them."""
    S, Phi, desc = lumpy
    Op = orientation.orientation_operators(S.V, S.F, Phi, desc)
    assert Op.shape == (desc.shape[1], 20, 20) and np.linalg.norm(Op) > 1.0
    assert np.linalg.norm(Op + Op.transpose(0, 2, 1)) < 1e-10 * np.linalg.norm(Op)
    mirror = S.V * [-1, 1, 1]  # the same mass and stiffness, so the same basis and descriptors
    for F in (S.F, S.F[:, ::-1]):
        assert np.allclose(orientation.orientation_operators(mirror, F, Phi, desc), -Op, atol=1e-10 * np.abs(Op).max())
    # the map of a shape onto its own mirror by the identity reverses orientation: a high energy
    assert orientation.commutation_energy(np.eye(20), Op, Op)[0] == 0
    assert orientation.commutation_energy(np.eye(20), Op, -Op)[0] == pytest.approx(2 * np.sum(Op * Op))


def _check_gradient(energy, C, h=1e-6):
    f0, g = energy(C)
    rng = np.random.default_rng(1)
    for _ in range(5):
        D = rng.standard_normal(C.shape)
        numeric = (energy(C + h * D)[0] - energy(C - h * D)[0]) / (2 * h)
        assert numeric == pytest.approx(np.sum(g.reshape(C.shape) * D), rel=1e-5)


def test_commutation_energy_gradient_matches_finite_differences():
    rng = np.random.default_rng(0)
    O_M, O_N = rng.standard_normal((3, 7, 7)), rng.standard_normal((3, 5, 5))
    C = rng.standard_normal((5, 7))
    _check_gradient(lambda X: orientation.commutation_energy(X, O_M, O_N), C)
    R = np.matmul(C, O_M) - np.matmul(O_N, C)
    f, g = orientation.commutation_energy(C, O_M, O_N)
    assert f == pytest.approx(0.5 * np.sum(R * R))
    # the precomputed quadratic form, and its batched form for maps above 80 x 80
    assert np.allclose(orientation.commutation_gradient(O_M, O_N)(C), g, rtol=1e-12, atol=1e-12)
    O_M, O_N = rng.standard_normal((2, 90, 90)), rng.standard_normal((2, 81, 81))
    C = rng.standard_normal((81, 90))
    assert np.allclose(orientation.commutation_gradient(O_M, O_N)(C), orientation.commutation_energy(C, O_M, O_N)[1])


def test_no17_energy_with_the_orientation_term_has_the_right_gradient(lumpy):
    S, Phi, desc = lumpy
    Op = orientation.orientation_operators(S.V, S.F, Phi, desc)
    lap = Phi.T @ (S.stiffness @ Phi)
    args = (Phi, Phi, S.mass, S.mass, desc, desc, lap, lap, (0.1, 1.0, 1e-3))
    plain = fmaps._no17_energy(*args)
    oriented = fmaps._no17_energy(*args, orientation=(2.0, Op, -Op))
    C = np.random.default_rng(2).standard_normal((20, 20)) * 0.1
    _check_gradient(lambda X: oriented(X.ravel()), C)
    # the added energy is w * b * scale * 1/2 sum |C Op - (-Op) C|^2, scale from the random-rotation energies
    from pcgau.matching.descriptors import multiplication_operators

    X = multiplication_operators(Phi, S.mass.diagonal(), desc)
    scale = orientation.orientation_scale(X, X, Op, -Op)
    assert 0 < scale < 1e-1  # the operators are gradients: much larger than the multiplication ones
    added = oriented(C.ravel())[0] - plain(C.ravel())[0]
    assert added == pytest.approx(2.0 * scale * orientation.commutation_energy(C, Op, -Op)[0], rel=1e-9)


def test_orient_in_match_is_a_method_parameter(lumpy):
    S, Phi, desc = lumpy
    N = _shape(S.V * [-1, 1, 1], S.F, "mirror")
    N.set_lb(*S.lb(60))
    d = (desc, desc)
    plain = pipeline.match(S, N, Phi, Phi, "no17", k=20, descriptors=d, orient=0.0)[0]
    oriented = pipeline.match(S, N, Phi, Phi, "no17", k=20, descriptors=d, orient=1.0)[0]
    assert not np.allclose(plain, oriented)
    # with landmarks the term is off: the paper's NO17
    lm = (np.array([0, 50]), np.array([0, 50]))
    with_lm = pipeline.match(S, N, Phi, Phi, "no17", k=20, landmarks=lm, descriptors=d, orient=1.0)[0]
    assert np.array_equal(with_lm, plain)
    with pytest.raises(InputError, match="orient"):
        pipeline.match(S, N, Phi, Phi, "zoomout", k=20, descriptors=d, orient=-1.0)


@pytest.mark.slow
def test_the_default_orientation_term_unflips_a_mirrored_tosca_map(data_dir):
    """TOSCA_r centaur0 -> centaur1 without landmarks: LB's ZoomOut from WKS alone ends
    left/right mirrored (its error against the mirrored ground truth is a tenth of the plain
    one); with the default ``orient`` it is the direct map (benchmarks/results.md)."""
    from pcgau.geometry.correspondence import Correspondence
    from pcgau.geometry.shape import load_shape

    folder = data_dir / "tosca_r"
    M, N = load_shape(folder / "centaur0.off"), load_shape(folder / "centaur1.off")
    PM, PN = pipeline.basis(M, "lb"), pipeline.basis(N, "lb")
    gt = Correspondence.from_vts(folder / "centaur0.vts", folder / "centaur1.vts", M.n, N.n)
    sym = Correspondence.from_vts(folder / "centaur0.sym.vts", folder / "centaur1.vts", M.n, N.n)
    ages = {}
    for orient in (0.0, DEFAULTS["orient"]):
        p2p = pipeline.match(M, N, PM, PN, "zoomout", orient=orient)[1]
        ages[orient] = pipeline.evaluate(M, p2p, gt)[1], pipeline.evaluate(M, p2p, sym)[1]
    (plain, plain_sym), (oriented, oriented_sym) = ages.values()
    assert plain_sym < plain / 5  # mirrored
    assert oriented < 0.05 and oriented < oriented_sym / 5 and oriented < plain / 5
