"""pcgau_auto (pcgau.bases.auto): sigma chosen on each mesh by the least mean MGD of its own basis,
on a small torus and on the remeshed FAUST."""

import warnings

import numpy as np
import pytest

from meshes import torus, write_off
from pcgau import pipeline, registry
from pcgau.bases import auto
from pcgau.bases import pcgau as bases
from pcgau.errors import InputError, MeshWarning
from pcgau.geometry.correspondence import Correspondence
from pcgau.geometry.shape import load_shape


def test_parabola_minimum_is_exact_and_stays_in_its_bracket():
    u = np.log(auto.candidate_sigmas(0.005, 0.08, 5))
    f = (u - np.log(0.025)) ** 2 + 1.0
    assert auto._parabola_min(u, f, 2) == pytest.approx(0.025, rel=1e-9)
    noisy = f + np.array([1e-3, -1e-3, 1e-3, -1e-3, 1e-3]) * 0.01
    assert auto._parabola_min(u, noisy, 2) == pytest.approx(0.025, rel=1e-2)  # the fit smooths the noise
    assert auto._parabola_min(u, -f, 2) == pytest.approx(0.02)  # concave: the grid point
    assert auto._parabola_min(u, (u - np.log(0.06)) ** 2, 2) == pytest.approx(0.04)  # clipped to the bracket


def test_the_chosen_sigma_has_the_least_mgd_of_all_tried(torus_centres):
    S, D, c = torus_centres
    grid = auto.candidate_sigmas(0.01, 0.32, 6)  # above the squared covering radius (0.006)
    sigma, Phi, tried, mgd = auto.choose_sigma(D, S.mass, c, 20, grid)
    assert np.allclose(tried[:6], grid) and len(tried) == 7 and tried[6] == sigma  # the grid, then the choice
    i = int(np.argmin(mgd[:6]))
    assert 0 < i < 5 and grid[i - 1] <= sigma <= grid[i + 1]  # an interior minimum, and sigma beside it
    assert mgd[6] <= np.sort(mgd[:6])[1]  # as good as the second best grid point at least
    # the atoms are PC-GAU's at the chosen sigma, A-orthonormal
    assert np.array_equal(Phi, bases.pc_gau_from_geodesics(D, S.mass, sigma, 20))
    assert np.abs(Phi.T @ (S.mass @ Phi) - np.eye(20)).max() < 1e-10
    # the criterion is recomputed, not remembered: it equals a direct evaluation
    assert mgd[list(tried).index(sigma)] == auto.centre_mgd(Phi, D, c)


def test_degenerate_amplitudes_are_not_tried_and_an_unbracketed_minimum_warns(torus_centres):
    S, D, c = torus_centres
    cover = float(np.max(np.min(D, axis=1))) ** 2  # squared covering radius of the 100 centres
    with pytest.raises(InputError, match=r"^sigma_max: every candidate sigma is below .* squared covering radius"):
        auto.choose_sigma(D, S.mass, c, 20, [cover / 4, cover / 2])
    _, _, tried, _ = auto.choose_sigma(D, S.mass, c, 20, [cover / 2, 0.02, 0.04, 0.08])
    assert min(tried) >= cover
    with pytest.warns(MeshWarning, match="end of the sigma range"):
        auto.choose_sigma(D, S.mass, c, 20, [0.5, 1.0, 2.0])  # far too wide: the least MGD is at 0.5


def test_registry_entry_slug_and_stored_curve(torus_centres, tmp_path):
    S, _, _ = torus_centres
    b = registry.basis("pcgau_auto")
    assert b.file_slug() == "pcgau_auto_q1000_s0.005-0.16x11_n1" and b.from_slug(b.file_slug()) == b.defaults
    assert b.from_slug(b.file_slug({"sigma_min": 1e-5})) == dict(b.defaults, sigma_min=1e-5)
    built = pipeline.build_basis(S, "pcgau_auto", k=20, q=100, steps=5)
    Phi, extras = built.atoms, built.extras  # the chosen sigma and its curve come with the atoms
    assert np.array_equal(Phi, pipeline.basis(S, "pcgau_auto", k=20, q=100, steps=5))
    assert Phi.shape == (S.n, 20) and set(extras) == {"sigma", "candidates", "mgd"}
    assert len(extras["candidates"]) == 5 and extras["sigma"] == extras["candidates"][-1]  # 0.005 < cover
    with pytest.raises(InputError, match="sigma_min: must be > 0 and <= sigma_max"):
        pipeline.basis(S, "pcgau_auto", k=20, q=100, sigma_min=0.2, sigma_max=0.1)


def test_on_remeshed_faust_the_criterion_lands_near_the_ground_truth_optimum(data_dir):
    """Measured 2026-12-16 (the closing note of issue 10): on the four remeshed FAUST shapes the
    mean GT-map AGE over the 12 pairs is least at sigma = 0.03 (0.0138, against 0.0156 at the
    paper's 0.05) and the least mean MGD is between 0.02 and 0.03. On one pair here: the chosen
    sigma is in [0.015, 0.04] on both shapes, within 25 % of each other, and the GT map of
    pcgau_auto is better than PC-GAU's at sigma = 0.05 and than LB's."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MeshWarning)  # tr_reg_007 has a self-contact: accepted
        M, N = (load_shape(data_dir / f"faust_remeshed/{n}.off") for n in ("tr_reg_000", "tr_reg_020"))
    corr = Correspondence.from_vts(
        data_dir / "faust_remeshed/tr_reg_000.vts", data_dir / "faust_remeshed/tr_reg_020.vts", M.n, N.n
    )
    age, s = {}, []
    for name in ("pcgau_auto", "pcgau", "lb"):
        params = pipeline.BASIS_PRESETS["paper"] if name == "pcgau" else {}  # PC-GAU at the paper's sigma
        BM, BN = pipeline.build_basis(M, name, **params), pipeline.build_basis(N, name, **params)
        age[name] = pipeline.evaluate(M, pipeline.match(M, N, BM.atoms, BN.atoms, "gt", corr)[1], corr)[1]
        s += [BM.extras["sigma"], BN.extras["sigma"]] if name == "pcgau_auto" else []
    R = load_shape(data_dir / "faust/tr_reg_000.off")
    s.append(pipeline.build_basis(R, "pcgau_auto").extras["sigma"])
    assert 0.015 <= min(s) and max(s) <= 0.04 and max(s) / min(s) < 1.25, s
    assert age["pcgau_auto"] < age["pcgau"] < age["lb"], age


def test_the_cli_prints_and_stores_the_chosen_sigma(tmp_path, capsys):
    from pcgau.cli import main
    from pcgau.io.store import read_artifact

    V, F = torus()
    mesh, out = write_off(tmp_path / "t.off", V, F), tmp_path / "auto.h5"
    assert (
        main(["basis", str(mesh), "--basis", "pcgau_auto", "--q", "100", "--k", "20", "--steps", "5", "-o", str(out)])
        == 0
    )
    data, params = read_artifact(out)
    line = capsys.readouterr().out
    assert f"sigma={float(data['sigma']):.4g}," in line and params["steps"] == 5
    assert data["candidates"][-1] == data["sigma"] and data["Phi"].shape == (len(V), 20)
