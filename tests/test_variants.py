"""The bases built on PC-GAU (pcgau.bases.variants): the multi-amplitude dictionary and the LB + PC-GAU
hybrid, on a small torus and on the real meshes (FAUST and TOSCA centaur)."""

import numpy as np
import pytest

from pcgau import pipeline, registry
from pcgau import workflow as wfc
from pcgau.bases import pcgau as bases
from pcgau.bases import variants
from pcgau.geometry.correspondence import Correspondence
from pcgau.geometry.shape import load_shape


def a_orthonormality(Phi, S):
    return np.abs(Phi.T @ (S.mass @ Phi) - np.eye(Phi.shape[1])).max()


def test_multi_with_one_amplitude_is_pcgau(torus_centres):
    S, D, c = torus_centres
    one = variants.pc_gau_multi_from_geodesics(D, S.mass, [0.05], 20)
    assert np.array_equal(one, bases.pc_gau_from_geodesics(D, S.mass, 0.05, 20, True, c))


def test_multi_atoms_are_orthonormal_and_span_every_amplitude_better_than_one(torus_centres):
    S, D, _ = torus_centres
    Phi = variants.pc_gau_multi_from_geodesics(D, S.mass, (0.02, 0.05, 0.1), 40)
    assert Phi.shape == (S.n, 40) and a_orthonormality(Phi, S) < 1e-10
    # PCA of the whole dictionary captures more of its energy with 40 atoms than the 40 atoms of
    # any one amplitude (Eckart-Young: the leading principal subspace is the best of its rank)
    a = S.mass.diagonal()
    X = {s: bases.weighted_gaussians(D, a, s) for s in (0.02, 0.05, 0.1)}

    def captured(P):
        Q = np.sqrt(a)[:, None] * P  # orthonormal columns
        return sum(np.linalg.norm(Q.T @ x) ** 2 for x in X.values()) / sum(np.linalg.norm(x) ** 2 for x in X.values())

    singles = [captured(bases.pc_gau_from_geodesics(D, S.mass, s, 40)) for s in X]
    assert captured(Phi) >= max(singles) and captured(Phi) > 0.9
    with pytest.raises(pipeline.InputError, match="q times the number of sigmas"):
        variants.pc_gau_multi_from_geodesics(D, S.mass, (0.02, 0.05), 201)
    with pytest.raises(pipeline.InputError, match="sigmas: must be positive"):
        variants.pc_gau_multi_from_geodesics(D, S.mass, (0.02, -1), 20)


def test_hybrid_keeps_lb_first_and_adds_orthogonal_pcgau_atoms(torus_centres):
    S, D, _ = torus_centres
    evals, lb = S.lb(15)
    Phi = variants.hybrid_from_geodesics(D, S.mass, lb, 40, 0.05)
    assert Phi.shape == (S.n, 40) and a_orthonormality(Phi, S) < 1e-10
    assert np.array_equal(Phi[:, :15], lb)  # the LB eigenfunctions themselves, in their order
    rest = Phi[:, 15:]
    assert np.abs(lb.T @ (S.mass @ rest)).max() < 1e-12
    # the added atoms are PC-GAU's content: the PC-GAU atoms lie in the hybrid span far better
    # than in the span of 40 LB eigenfunctions
    pc = bases.pc_gau_from_geodesics(D, S.mass, 0.05, 40)
    lb40 = S.lb(40)[1]

    def residual(P, B):
        return np.linalg.norm(P - B @ (B.T @ (S.mass @ P))) / np.linalg.norm(P)

    assert residual(pc, Phi) < 0.5 * residual(pc, lb40)
    assert np.array_equal(variants.hybrid_from_geodesics(D, S.mass, lb, 10), lb[:, :10])


def test_registry_entries_and_their_config(torus_centres):
    S, _, _ = torus_centres
    for name in ("pcgau_multi", "hybrid"):
        b = registry.basis(name)
        assert b.from_slug(b.file_slug()) == b.defaults and b.needs_geodesics
        Phi = pipeline.basis(S, name, k=20, q=100)
        assert Phi.shape == (S.n, 20) and a_orthonormality(Phi, S) < 1e-10
    assert registry.basis("hybrid").needs_lb and not registry.basis("pcgau_multi").needs_lb
    assert registry.basis("pcgau_multi").file_slug() == "pcgau_multi_q1000_s0.02-0.05-0.1_n1"
    assert registry.basis("hybrid").file_slug({"k_lb": 20}) == "hybrid_l20_q1000_s0.03_n1"
    cfg = {
        "datasets": {"synthetic": {"generate": {"seed": 0}, "landmarks": {"fps": 6}}},
        "bases": {
            "pcgau_multi": {"q": 200, "sigmas": [[0.02, 0.05], [0.05, 0.1]]},
            "hybrid": {"k_lb": [10, 20], "q": 200},
        },
        "k": 40,
    }
    plan = wfc.make_plan(cfg, check_meshes=False)
    assert plan.basis_slugs() == [
        "pcgau_multi_q200_s0.02-0.05_n1",
        "pcgau_multi_q200_s0.05-0.1_n1",
        "hybrid_l10_q200_s0.03_n1",
        "hybrid_l20_q200_s0.03_n1",
        "lb",
    ]
    assert set(plan.swept()) == {"sigmas", "k_lb"}
    # the memory model counts the amplitudes of each setting: a dictionary of two needs more than one of one
    mem = {s: plan.basis_mem_mb("synthetic", "pose0", s) for s in plan.basis_slugs()}
    one = wfc.make_plan(dict(cfg, bases={"pcgau_multi": {"q": 200, "sigmas": [0.05]}}), check_meshes=False)
    assert mem["pcgau_multi_q200_s0.02-0.05_n1"] > one.basis_mem_mb("synthetic", "pose0", "pcgau_multi_q200_s0.05_n1")
    assert plan.basis_inputs("synthetic", "pose0", "hybrid_l10_q200_s0.03_n1")["eigen"] == plan.lb_file(
        "synthetic", "pose0"
    )
    with pytest.raises(wfc.ConfigError, match=r"^config bases.pcgau_multi.sigmas: must be a list of amplitudes > 0"):
        wfc.make_plan(dict(cfg, bases={"pcgau_multi": {"sigmas": [0.05, 0]}}), check_meshes=False)
    with pytest.raises(wfc.ConfigError, match=r"^config k: k=40 exceeds k_lb \+ q = 30"):
        wfc.make_plan(dict(cfg, bases={"hybrid": {"k_lb": 10, "q": 20}}), check_meshes=False)


def test_on_faust(data_dir):
    """Orthonormal to 1e-10 on a real mesh, LB first in the hybrid; on this FAUST pair the
    ground-truth map (k=60) of both variants is better than LB's (measured 2026-12-16: LB
    0.0107, PC-GAU 0.0076, multi 0.0091, hybrid 0.0075; benchmarks/paper_numbers.py has all pairs)."""
    M, N = load_shape(data_dir / "faust/tr_reg_000.off"), load_shape(data_dir / "faust/tr_reg_007.off")
    corr = Correspondence.identity(M.n, N.n)
    age = {}
    for name in ("lb", "pcgau", "pcgau_multi", "hybrid"):
        PM, PN = pipeline.basis(M, name, k=60), pipeline.basis(N, name, k=60)
        assert max(a_orthonormality(PM, M), a_orthonormality(PN, N)) < 1e-10, name
        if name == "hybrid":
            assert np.array_equal(PM[:, :30], M.lb(30)[1]) and np.array_equal(PN[:, :30], N.lb(30)[1])
        age[name] = pipeline.evaluate(M, pipeline.match(M, N, PM, PN, "gt", corr, k=60)[1], corr)[1]
    assert age["pcgau_multi"] < age["lb"] and age["hybrid"] < age["lb"], age
