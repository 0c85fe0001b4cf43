"""PC-GAU and LB bases on the real FAUST meshes: orthonormality, frequency order, and LB
eigenvalues against pyFM's."""

import numpy as np
import pytest
from scipy.stats import spearmanr

from pcgau.evaluation import metrics

FAUST = ("tr_reg_000", "tr_reg_007", "tr_reg_020", "tr_reg_023")


@pytest.mark.parametrize("name", FAUST)
def test_faust_bases_orthonormal_and_frequency_ordered(real, name):
    rel = f"faust/{name}.off"
    M = real.shape(rel)
    pc, lb = real.pcgau_basis(rel), real.lb_basis(rel)
    assert pc.shape == lb.shape == (M.n, 60)
    assert metrics.orthonormality_error(pc, M.mass) <= 1e-8
    assert metrics.orthonormality_error(lb, M.mass) <= 1e-8
    energy = metrics.dirichlet_energy(pc, M.stiffness, M.mass)
    rho = spearmanr(np.arange(60), energy).statistic
    assert rho >= 0.9, f"PC-GAU Dirichlet energies not increasing in trend: Spearman {rho:.3f}"
    # LB atoms are exactly frequency-ordered: their Dirichlet energies are the eigenvalues
    lb_energy = metrics.dirichlet_energy(lb, M.stiffness, M.mass)
    assert np.all(np.diff(lb_energy) >= -1e-8 * lb_energy[-1])


def test_lb_eigenvalues_match_pyfm(real):
    from pyFM.mesh import TriMesh

    M = real.shape("faust/tr_reg_000.off")
    ours = M.lb(200)[0][:60]
    ref = TriMesh(M.V, M.F)  # already unit area
    ref.process(k=60, intrinsic=False, verbose=False)
    theirs = np.asarray(ref.eigenvalues)[:60]
    assert abs(ours[0]) < 1e-8 and abs(theirs[0]) < 1e-6
    rel = np.abs(ours[1:] - theirs[1:]) / theirs[1:]
    assert rel.max() <= 1e-4, f"max relative difference {rel.max():.2e}"


def test_every_real_off_file_reads_the_same_without_pymeshlab(data_dir):
    """The plain-OFF reader (pcgau.geometry.meshfile) gives pymeshlab's arrays, bit for bit, on every
    OFF file of the data folder (the paper's meshes and the remeshed FAUST)."""
    from pcgau.geometry import meshfile
    from pcgau.geometry.load import _load_pymeshlab

    files = sorted(data_dir.rglob("*.off"))
    assert len(files) >= 15
    for f in files:
        plain = meshfile.read_plain_off(f)
        assert plain is not None, f"{f.name} is not read as plain OFF"
        V, F = _load_pymeshlab(str(f), ".off")
        assert np.array_equal(plain[0], V) and np.array_equal(plain[1], F), f.name
