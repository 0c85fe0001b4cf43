"""The remeshed FAUST shapes (the paper's FAUST setting) as a user brings them, and why a seam
is refused while a self-contact is not.

``faust_remeshed/tr_reg_007`` (and 020, 023) have distinct vertices at exactly one position,
where the surface touches itself: every edge has two triangles, there is no hole, the mesh is
connected. They are accepted with one warning, by the library, the CLI and the workflow;
nothing is merged, so the ``.vts`` ground truth keeps indexing the file's vertices. A seam
(the same position on two boundary edges, as a UV-seam export makes) is refused: on a FAUST
shape it lengthens distances across it and moves the LB spectrum and the GT error.
"""

import warnings

import numpy as np
import pytest
import scipy.sparse.linalg as sla
from scipy.sparse.csgraph import dijkstra

from harness import TABLES, check_ok, run_pcgau, run_snakemake, warning_lines
from meshes import cut_along
from pcgau.io import tablefiles

REMESHED = ("tr_reg_000", "tr_reg_007", "tr_reg_020", "tr_reg_023")
# what each file's warning says after "<file>: " (None: no warning)
SELF_CONTACT = {
    "tr_reg_000": None,
    "tr_reg_007": "2 vertices share a position with another vertex (self-contact, e.g. 1937 and 4998)",
    "tr_reg_020": "6 vertices share a position with another vertex (self-contact, e.g. 889 and 4996)",
    "tr_reg_023": "2 vertices share a position with another vertex (self-contact, e.g. 4397 and 4997)",
}


def expected_warning(path, name):
    return None if SELF_CONTACT[name] is None else f"{path}: {SELF_CONTACT[name]}; accepted, nothing merged"


@pytest.mark.parametrize("ext", [".off", ".mat"])  # the .mat: no other warning (scipy's MatReadWarning)
@pytest.mark.parametrize("name", REMESHED)
def test_remeshed_faust_meshes_are_accepted_self_contacts_warned_once(data_dir, name, ext):
    from pcgau import connected_components, load_mesh
    from pcgau.errors import MeshWarning
    from pcgau.geometry.mesh import boundary_edges

    path = data_dir / "faust_remeshed" / f"{name}{ext}"
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        V, F = load_mesh(path)
    text = expected_warning(path, name)
    assert [(w.category, str(w.message)) for w in caught] == ([(MeshWarning, text)] if text else [])
    # a self-contact, not a cut: closed (every edge in exactly two triangles), one component
    E = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    assert set(np.unique(E, axis=0, return_counts=True)[1]) == {2} and len(boundary_edges(F)) == 0
    assert connected_components(F, len(V))[0] == 1
    if name == "tr_reg_007":
        assert len(V) == 5001 and np.array_equal(V[1937], V[4998])  # nothing merged: the .vts ids stay valid


def test_cli_basis_of_tr_reg_007_warns_once(data_dir, tmp_path):
    import h5py

    mesh = data_dir / "faust_remeshed" / "tr_reg_007.off"
    out = tmp_path / "007.h5"
    proc = run_pcgau("basis", mesh, "--basis", "pcgau", "--q", "300", "--k", "30", "-o", out)
    assert proc.returncode == 0, proc.stderr
    assert warning_lines(proc.stderr) == [f"pcgau: warning: {expected_warning(mesh, 'tr_reg_007')}"], proc.stderr
    assert "MeshWarning" not in proc.stderr and "Traceback" not in proc.stderr
    assert "n=5001, k=30" in proc.stdout
    with h5py.File(out) as f:
        phi, mass = f["Phi"][()], f["mass"][()]
    assert np.abs(phi.T @ (mass[:, None] * phi) - np.eye(30)).max() < 1e-10


def _lb(V, F, k=60):
    """LB eigenpairs without validate_mesh (which refuses a seam), as lb_basis computes them."""
    from pcgau import cotmatrix, massmatrix

    A = massmatrix(V, F)
    v0 = np.random.default_rng(0).standard_normal(len(V))
    evals, Phi = sla.eigsh(cotmatrix(V, F), k=k, M=A, sigma=-0.01, which="LM", v0=v0)
    order = np.argsort(evals)
    return evals[order], Phi[:, order], A


@pytest.mark.slow
def test_a_seam_on_a_real_mesh_breaks_the_numbers_so_it_is_refused(data_dir):
    """tr_reg_000 (FAUST) cut along a 53-edge path down its back and leg (length 1.09 at unit
    area), as a UV-seam export would: refused, and without the check the numbers are wrong.
    Measured: the first 60 LB eigenvalues move by 9.8% on average (21% at most); a vertex in
    the middle of the seam is 0.43 away from its copy (0 on the real surface); the GT AGE of LB
    to tr_reg_007 grows from 0.0107 to 0.0121 (+13%), evaluated on the uncut surface."""
    from pcgau import (
        InputError,
        fmap_from_p2p,
        geodesic_pairs,
        geodesics_from,
        load_mesh,
        p2p_from_fmap,
        validate_mesh,
    )
    from pcgau.geometry.geodesics import edge_graph

    V, F = load_mesh(data_dir / "faust" / "tr_reg_000.off", normalize=True)
    n = len(V)
    _, pred = dijkstra(edge_graph(V, F), indices=4221, return_predecessors=True)
    path = [3327]
    while path[-1] != 4221:
        path.append(int(pred[path[-1]]))
    Vc, Fc = cut_along(V, F, path[::-1])
    assert len(path) - 1 == 53 and len(Vc) == n + 52
    with pytest.raises(
        InputError, match="the surface is cut along a seam: 106 boundary edges lie on other boundary edges"
    ):
        validate_mesh(Vc, Fc, "seamed")

    mid = len(path) // 2  # path[mid] is cut; its copy is vertex n + mid - 1 (copies follow the path from 4221)
    original, copy = path[::-1][mid], n + mid - 1
    assert np.array_equal(Vc[original], Vc[copy])
    assert geodesics_from(Vc, Fc, np.array([copy]))[original, 0] > 0.3

    e0, P0, _ = _lb(V, F)
    e1, P1, _ = _lb(Vc, Fc)
    change = np.abs(e1[1:] / e0[1:] - 1)
    assert change.mean() > 0.05, change.mean()

    Vn, Fn = load_mesh(data_dir / "faust" / "tr_reg_007.off", normalize=True)
    _, PN, AN = _lb(Vn, Fn)
    idx = np.arange(n)
    orig = np.r_[idx, np.array(path[::-1][1:-1])]  # a copy counts as its original
    ages = []
    for PM in (P0, P1):
        C = fmap_from_p2p(idx, PM[:n], PN, AN)
        ages.append(float(np.mean(geodesic_pairs(V, F, orig[p2p_from_fmap(C, PM, PN)], idx))))
    assert ages[1] > 1.05 * ages[0], ages


@pytest.mark.slow
def test_workflow_on_remeshed_faust_as_a_user_dataset(data_dir, tmp_path):
    """The four remeshed shapes with their .vts ground truth, three of them self-contacts: the
    plan warns once per such mesh (its jobs say nothing), and GT, NO17 and ZoomOut run to the
    tables for both bases. With the ground-truth C PC-GAU beats LB on both pairs (Table 2's GT
    MRE is negative; measured -0.118 at these settings, -0.139 at the paper's q=1000, k=60).
    Smaller settings than the paper's (q=300, k=30, 40 LB eigenpairs for the descriptors) keep
    the run near a minute and a half on two idle cores."""
    folder = data_dir / "faust_remeshed"
    cfg = {
        "datasets": {
            "synthetic": {"enabled": False},
            "remeshed": {
                "meshes": str(folder / "*.off"),
                "correspondence": "vts",
                "landmarks": [400, 1200, 2000, 2800, 3600, 4400],
                "pairs": [["tr_reg_007", "tr_reg_020"], ["tr_reg_000", "tr_reg_023"]],
            },
        },
        "bases": {"pcgau": {"q": 300}},
        "k": 30,
        "no17": {"n_lb": 40, "icp": 2},
        "zoomout": {"k0": 10},
    }
    proc = check_ok(run_snakemake(tmp_path, cfg, *TABLES))
    expected = [f"pcgau warning: {expected_warning(folder / f'{s}.off', s)}" for s in REMESHED if SELF_CONTACT[s]]
    assert [ln for ln in proc.stderr.splitlines() if "pcgau warning" in ln] == expected
    assert "MeshWarning" not in proc.stderr and "share a position" not in proc.stdout

    pairs = tablefiles.read_csv(tmp_path / "results/tables/pairs.csv")
    assert len(pairs) == 12  # 2 pairs x 2 bases x 3 methods
    assert all(np.isfinite(r["age"]) and 0 < r["age"] < 0.2 for r in pairs)
    t2 = {r["method"]: r for r in tablefiles.read_csv(tmp_path / "results/tables/table2.csv")}
    assert sorted(t2) == ["gt", "no17", "zoomout"]
    for row in t2.values():
        assert row["pairs"] == 2 and np.isfinite(row["age_pcgau"]) and np.isfinite(row["age_lb"])
    print("remeshed FAUST table2:", t2)
    assert t2["gt"]["mre"] < 0
    gt = {(r["source"], r["target"], r["basis"]): r["age"] for r in pairs if r["method"] == "gt"}
    for source, target in cfg["datasets"]["remeshed"]["pairs"]:  # PC-GAU better than LB on both pairs
        assert gt[source, target, "pcgau"] < gt[source, target, "lb"], gt
