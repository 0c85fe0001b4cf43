"""ZoomOut's polish (``pipeline.match(..., "zoomout", polish=K)``): the kept map's last
fixed-size iterations on the basis and LB's first K eigenfunctions at once
(``fmaps.refine_joint``), on a generated mesh and on a FAUST_r pair (docs/benchmarks.md,
"ZoomOut's polish")."""

import numpy as np
import pytest

from meshes import stretched_torus_pair
from pcgau import pipeline
from pcgau.cliparser import UsageError
from pcgau.errors import InputError
from pcgau.geometry.correspondence import Correspondence, landmark_pairs
from pcgau.matching import fmaps
from pcgau.matching.descriptors import no17_descriptors
from pcgau.matching.p2p import fmap_from_p2p

KW = dict(k=20, n_lb=40, icp=2, k0=8)


@pytest.fixture(scope="module")
def torus_pair():
    return stretched_torus_pair((1.1, 0.95, 1.0), 20)


def test_refine_joint_on_one_basis_is_refine_fixed(torus_pair):
    M, N, _, PM, PN = torus_pair
    p0 = np.random.default_rng(0).integers(0, M.n, N.n)
    for n_iter in (1, 3):
        assert np.array_equal(fmaps.refine_joint(p0, [(PM, PN)], N.mass, n_iter),
                              fmaps.refine_fixed(p0, PM, PN, N.mass, n_iter)[1])  # fmt: skip


def test_polish_refines_the_kept_map_beside_lb(torus_pair):
    M, N, corr, PM, PN = torus_pair
    lm = corr.landmarks([0, 100, 200, 300, 400, 500])
    _, kept = pipeline.match(M, N, PM, PN, "zoomout", corr, lm, polish=0, **KW)
    C, p2p = pipeline.match(M, N, PM, PN, "zoomout", corr, lm, polish=30, final_iters=4, **KW)
    LM, LN = M.lb(30)[1], N.lb(30)[1]
    by_hand = fmaps.refine_joint(kept, [(PM[:, :20], PN[:, :20]), (LM, LN)], N.mass, 4)
    assert np.array_equal(p2p, by_hand) and not np.array_equal(p2p, kept)
    assert np.allclose(C, fmap_from_p2p(p2p, PM[:, :20], PN[:, :20], N.mass))
    # more than a small shape has: all its LB eigenfunctions (n - 1), no error
    most = pipeline.match(M, N, PM, PN, "zoomout", corr, lm, polish=min(M.n, N.n) - 1, **KW)[1]
    assert np.array_equal(pipeline.match(M, N, PM, PN, "zoomout", corr, lm, polish=10 * M.n, **KW)[1], most)
    with pytest.raises(InputError, match="polish"):
        pipeline.match(M, N, PM, PN, "zoomout", corr, lm, polish=2.5, **KW)


def test_polish_k_takes_as_many_lb_eigenfunctions_as_the_basis_has_atoms(torus_pair):
    """``polish="k"``: K = k at each size of a ZoomOut run, the same maps as the integer K = k."""
    from pcgau.matching.zoomout import run_zoomout_sizes

    M, N, corr, PM, PN = torus_pair
    lm = corr.landmarks([0, 100, 200, 300, 400, 500])
    kw = dict(n_lb=40, icp=2, k0=8)
    assert np.array_equal(pipeline.match(M, N, PM, PN, "zoomout", corr, lm, polish="k", **KW)[1],
                          pipeline.match(M, N, PM, PN, "zoomout", corr, lm, polish=20, **KW)[1])  # fmt: skip
    both = run_zoomout_sizes(M, N, PM, PN, [12, 20], corr, lm, polish="k", **kw)
    for k, (C, p2p) in zip((12, 20), both):
        alone = run_zoomout_sizes(M, N, PM, PN, [12, 20], corr, lm, polish=k, **kw)[k == 20]
        assert C.shape == (k, k) and np.array_equal(p2p, alone[1])
    assert not np.array_equal(both[0][1], run_zoomout_sizes(M, N, PM, PN, [12, 20], corr, lm, polish=0, **kw)[0][1])
    with pytest.raises(InputError, match="polish"):
        pipeline.match(M, N, PM, PN, "zoomout", corr, lm, polish="K", **KW)


def test_polish_k_is_a_value_of_the_config_and_the_command_line():
    """The parameter takes ``k`` beside integers: in its check, its JSON schema and its option."""
    import jsonschema

    from pcgau import cli, registry

    param = next(p for p in registry.method("zoomout").params if p.name == "polish")
    assert param.parse("k") == "k" and param.parse(110.0) == 110
    for bad, problem in (("kk", "must be an integer or k, got 'kk'"), (-1, "must be >= 0 or k")):
        with pytest.raises(InputError, match=problem):
            param.parse(bad)
    schema = param.schema()
    jsonschema.validate("k", schema)
    jsonschema.validate(60, schema)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate("K", schema)
    parse = cli.build_parser().parse_args
    line = ["match", "a.off", "b.off", "--method", "zoomout", "-o", "m.txt", "--polish"]
    for text, value in (("k", "k"), ("60", 60)):
        assert parse([*line, text]).polish == value
    with pytest.raises(UsageError, match="--polish: expected an integer or k, got 'x'"):
        parse([*line, "x"])


@pytest.mark.slow
def test_faust_r_pair_where_the_polish_lowers_the_error(data_dir):
    """FAUST_r 086 -> 089, 6 landmarks ({fps: 6, seed: 1}), the library's defaults but the polish:
    beside 110 LB eigenfunctions it lowers PC-GAU's ZoomOut error by more than 5%, and PC-GAU stays
    ahead of LB's ZoomOut polished the same way (docs/benchmarks.md: PC-GAU 1.28 -> 1.18, LB 1.95 -> 1.86, AGE x 100).
    The polished PC-GAU map is the kept map refined by hand (the test above: the same map)."""
    from pcgau.geometry.shape import load_shape

    root = data_dir / "faust_r"
    M, N = (load_shape(root / f"tr_reg_{i}.off", warn=False) for i in ("086", "089"))
    corr = Correspondence.from_vts(root / "tr_reg_086.vts", root / "tr_reg_089.vts", M.n, N.n)
    lm = landmark_pairs({"fps": 6, "seed": 1}, corr, M)
    PM, PN = pipeline.basis(M), pipeline.basis(N)
    kw = dict(landmarks=lm, descriptors=no17_descriptors(M.lb(200), N.lb(200), M.mass, *lm))
    kept = pipeline.match(M, N, PM, PN, "zoomout", corr, polish=0, **kw)[1]
    polished = fmaps.refine_joint(kept, [(PM, PN), (M.lb(110)[1], N.lb(110)[1])], N.mass, 10)
    lb = pipeline.match(M, N, M.lb(60)[1], N.lb(60)[1], "zoomout", corr, alt=(PM, PN), polish=110, **kw)[1]
    age = {
        name: pipeline.evaluate(M, p2p, corr)[1] for name, p2p in (("kept", kept), ("polished", polished), ("lb", lb))
    }
    print({k: round(100 * v, 3) for k, v in age.items()})
    assert age["polished"] < 0.95 * age["kept"] and age["polished"] < age["lb"]
