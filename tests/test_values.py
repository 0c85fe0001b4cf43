"""Values travel as values: a file name only names a setting, and each job computes with the
value the plan holds, never one read back from its file name. A sigma whose digits go past the
slug's six reaches the basis job bit for bit."""

import numpy as np
import pytest

import pcgau
from harness import check_ok, run_snakemake
from pcgau.io.artifacts import read_basis, read_shape

SIGMA = 0.0333333333333333  # the slug shows 0.0333333
CONFIG = {
    "datasets": {
        "synthetic": {
            "generate": {"seed": 0, "n_poses": 2, "n_remeshed": 0, "resolution": 1000},
            "pairs": [["pose0", "pose1"]],
        }
    },
    "bases": {"pcgau": {"q": 100, "sigma": SIGMA}},
    "k": 10,
    "methods": ["gt"],
}


@pytest.mark.slow
def test_a_sigma_past_the_slugs_digits_reaches_the_basis_bit_for_bit(tmp_path):
    basis = "results/synthetic/bases/pose0/pcgau_q100_s0.0333333_n1_k10.h5"
    check_ok(run_snakemake(tmp_path, CONFIG, basis))
    stored, _, params = read_basis(tmp_path / basis)
    assert params["sigma"] == SIGMA  # recorded as computed with, not as named
    shape = read_shape(tmp_path / "results/synthetic/shapes/pose0.h5")
    expected = pcgau.pc_gau_basis(shape.V, shape.F, shape.mass, q=100, sigma=SIGMA, k=10)
    assert np.array_equal(stored, expected)
    # what a job reading the slug would have computed: another basis, so the check above can fail
    named = pcgau.pc_gau_basis(shape.V, shape.F, shape.mass, q=100, sigma=float("0.0333333"), k=10)
    assert not np.array_equal(stored, named)
