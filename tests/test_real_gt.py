"""The paper's Table 2, ground-truth column, and Table 1 on the real meshes.

GT C on FAUST (12 ordered pairs) and TOSCA (identity within a class), k=60, q=1000,
sigma=0.05, normalized: PC-GAU's mean AGE must be well below LB's. The paper reports
mean RE -20.3% on FAUST and -39.6% on TOSCA.
"""

import numpy as np
import pytest

from pcgau import fmap_from_p2p, p2p_from_fmap
from pcgau.evaluation import metrics

FAUST = ("tr_reg_000", "tr_reg_007", "tr_reg_020", "tr_reg_023")


def gt_relative_errors(real, names):
    """(AGE PC-GAU, AGE LB, RE) of every ordered pair of ``names`` (sharing connectivity)."""
    out = {}
    for a in names:
        M = real.shape(a)
        idx = np.arange(M.n)
        for b in names:
            if a == b:
                continue
            N = real.shape(b)
            ages = {}
            for kind, basis in (("pcgau", real.pcgau_basis), ("lb", real.lb_basis)):
                PM, PN = basis(a), basis(b)
                C = fmap_from_p2p(idx, PM, PN, N.mass)
                ages[kind] = real.age_identity(a, p2p_from_fmap(C, PM, PN))
            out[a, b] = (ages["pcgau"], ages["lb"], metrics.relative_error(ages["pcgau"], ages["lb"]))
    return out


def test_faust_gt_pcgau_beats_lb(real):
    res = gt_relative_errors(real, [f"faust/{n}.off" for n in FAUST])
    assert len(res) == 12
    mre = np.mean([r[2] for r in res.values()])
    assert mre <= -0.15, f"FAUST GT mean RE {mre:.3f} (paper: -0.203)"
    assert all(r[2] < 0 for r in res.values())


@pytest.mark.parametrize("cls,count", [("wolf", 3), ("centaur", 4)])
def test_tosca_gt_pcgau_beats_lb(real, cls, count):
    """All ordered pairs of wolf0-2 and of centaur0-3 (the 30 pairs of all six centaurs give
    mean RE -0.40; four keep the test within CI's time)."""
    res = gt_relative_errors(real, [f"tosca/{cls}{i}.off" for i in range(count)])
    assert len(res) == count * (count - 1)
    mre = np.mean([r[2] for r in res.values()])
    assert mre <= -0.30, f"TOSCA {cls} GT mean RE {mre:.3f} (paper, TOSCA: -0.396)"


def test_faust_table1_locality(real):
    """EGDC (s=80) and MGD (t=10) averaged over the 4 FAUST meshes, as in Table 1."""
    means = {"pcgau": [], "lb": []}
    for n in FAUST:
        rel = f"faust/{n}.off"
        D = real.geodesic_matrix(rel)
        for kind, basis in (("pcgau", real.pcgau_basis), ("lb", real.lb_basis)):
            m = metrics.embedding_metrics(basis(rel), D, s=80, t=10)
            assert np.isfinite(m["dis"]).all() and (m["dis"] > 0).all()
            means[kind].append((m["egdc"].mean(), m["mgd"].mean()))
    (egdc_pc, mgd_pc), (egdc_lb, mgd_lb) = np.mean(means["pcgau"], axis=0), np.mean(means["lb"], axis=0)
    assert egdc_pc > egdc_lb and mgd_pc < mgd_lb
    assert abs(egdc_pc - 0.797) <= 0.07 and abs(egdc_lb - 0.738) <= 0.07, (egdc_pc, egdc_lb)
    assert abs(mgd_pc - 1.11) <= 0.15 and abs(mgd_lb - 1.34) <= 0.15, (mgd_pc, mgd_lb)
