"""What the ground truth cannot carry of a target's atoms (pcgau.evaluation.span), the distance to
a mesh's boundary, and the "Atoms at a cut" figure, on the synthetic quadruped and its parts."""

import numpy as np
import pytest

import pcgau
from pcgau.evaluation.span import BANDS, atom_residuals, banded, slanted_rank
from pcgau.geometry.geodesics import boundary_distance, geodesics_from
from pcgau.geometry.laplacian import massmatrix
from pcgau.geometry.mesh import boundary_edges
from pcgau.synthetic.partial import make_partial_dataset


@pytest.fixture(scope="module")
def parts():
    shapes, _ = make_partial_dataset(seed=0, n_poses=2, resolution=1000)
    return shapes


def _pairs(rows_M, rows_N):
    """Ground-truth vertex pairs through the template rows (-1: no counterpart)."""
    ok = (rows_M >= 0) & (rows_N >= 0)
    return rows_M[ok], rows_N[ok]


def test_boundary_distance_is_zero_on_the_rim_and_the_edge_distance_elsewhere(parts):
    name = next(n for n in parts if n.endswith("-cut"))
    V, F, _ = parts[name]
    d = boundary_distance(V, F)
    rim = np.unique(boundary_edges(F))
    assert len(rim) and np.all(d[rim] == 0)
    np.testing.assert_allclose(d, geodesics_from(V, F, rim).min(axis=1), rtol=1e-12)
    assert d.max() > 0.1  # a part of a unit-area body: points well away from the cut
    V, F, _ = parts[next(n for n in parts if "-" not in n)]
    assert np.isinf(boundary_distance(V, F)).all()  # a closed body has no boundary


def test_a_basis_carried_through_the_identity_leaves_no_residual(parts):
    V, F, rows = parts[next(n for n in parts if "-" not in n)]
    A = massmatrix(V, F).diagonal()
    _, Phi = pcgau.lb_basis(V, F, 30)
    res = atom_residuals(Phi, Phi, np.arange(len(V)), np.arange(len(V)), A)
    assert res.per_atom.max() < 1e-8
    # a random orthonormal basis of the same size is not in LB's span: most of it is left over
    Q = np.linalg.qr(np.random.default_rng(0).standard_normal((len(V), 30)))[0] / np.sqrt(A)[:, None]
    assert atom_residuals(Phi, Q, np.arange(len(V)), np.arange(len(V)), A).per_atom.mean() > 0.9


def test_a_part_s_first_atoms_are_carried_by_its_whole_s_and_the_rest_near_the_cut(parts):
    """A part of a pose against the same pose whole: r = k x the area ratio, the low atoms are
    nearly in the whole's span, and what is left lies mostly near the cut (LB's Neumann rim)."""
    whole = next(n for n in parts if "-" not in n)
    (VM, FM, rM), (VN, FN, rN) = parts[whole], parts[f"{whole}-cut"]
    AM, AN = massmatrix(VM, FM).diagonal(), massmatrix(VN, FN).diagonal()
    r = slanted_rank(40, AM.sum(), AN.sum())
    assert 10 < r < 40
    _, PM = pcgau.lb_basis(VM, FM, 40)
    _, PN = pcgau.lb_basis(VN, FN, 40)
    cM, cN = _pairs(rM, rN)
    res = atom_residuals(PM, PN, cM, cN, AN, r)
    assert res.per_atom.shape == (r,)
    assert res.per_atom[:5].max() < 0.1 < res.per_atom[r - 5 :].max()
    bands = banded([boundary_distance(VN, FN)], [res])
    assert bands.shape == (len(BANDS) - 1,) and np.isfinite(bands[0])
    assert bands[0] > np.nanmin(bands[1:])


def test_banded_weights_points_by_mass_and_leaves_closed_targets_out():
    from pcgau.evaluation.span import Residuals

    res = Residuals(np.zeros(1), np.array([0, 1, 2]), np.array([1.0, 4.0, 9.0]), np.ones(3), np.array([1.0, 3.0, 5.0]))
    d = np.array([0.01, 0.03, np.inf])  # the third point is on no band
    out = banded([d], [res])
    np.testing.assert_allclose(out[:2], [1.0, 2.0])
    assert np.isnan(out[2:]).all()
    np.testing.assert_allclose(banded([d, d], [res, res])[:2], [1.0, 2.0])  # two equal pairs: the same


def test_slanted_rank_is_k_for_a_whole_and_at_least_one():
    assert slanted_rank(60, 1.0, 1.0) == 60
    assert slanted_rank(60, 1.0, 2.0) == 60
    assert slanted_rank(60, 1.0, 0.5) == 30
    assert slanted_rank(60, 1.0, 1e-6) == 1
