"""Values travel as values: a file name only names a setting, and each job computes with the
value the plan holds, never one read back from its file name. A sigma whose digits go past the
slug's six reaches the basis job bit for bit."""

import os
import subprocess
import sys

import numpy as np
import pytest

from harness import check_ok, run_snakemake
from pcgau import registry
from pcgau.io.artifacts import read_basis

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
# pcgau.pc_gau_basis on the stored shape, in a process with the basis job's BLAS threads (Snakemake
# gives a job as many as its rule's threads; another count changes the last bits of a product)
REFERENCE = """
import sys, numpy as np, pcgau
from pcgau.io.artifacts import read_shape
shape = read_shape(sys.argv[1])
np.save(sys.argv[2], pcgau.pc_gau_basis(shape.V, shape.F, shape.mass, q=100, sigma=float(sys.argv[3]), k=10))
"""


def reference(shape_file, sigma, out):
    """The PC-GAU basis of ``shape_file`` at ``sigma`` (q=100, k=10), computed by the library."""
    threads = str(registry.basis("pcgau").threads)
    env = dict(os.environ, OMP_NUM_THREADS=threads, OPENBLAS_NUM_THREADS=threads, MKL_NUM_THREADS=threads)
    subprocess.run([sys.executable, "-c", REFERENCE, shape_file, str(out), repr(sigma)], check=True, env=env)
    return np.load(out)


@pytest.mark.slow
def test_a_sigma_past_the_slugs_digits_reaches_the_basis_bit_for_bit(tmp_path):
    basis = "results/synthetic/bases/pose0/pcgau_q100_s0.0333333_n1_k10.h5"
    check_ok(run_snakemake(tmp_path, CONFIG, basis))
    stored, _, params = read_basis(tmp_path / basis)
    assert params["sigma"] == SIGMA  # recorded as computed with, not as named
    shape = str(tmp_path / "results/synthetic/shapes/pose0.h5")
    assert np.array_equal(stored, reference(shape, SIGMA, tmp_path / "expected.npy"))
    # what a job reading the slug would have computed: another basis, so the check above can fail
    named = reference(shape, float("0.0333333"), tmp_path / "named.npy")
    assert not np.allclose(stored, named, rtol=0, atol=1e-9)
