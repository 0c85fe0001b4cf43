"""The synthetic default dataset: deterministic, valid meshes, consistent ground truth,
near-isometric poses, and the paper's claim (PC-GAU beats LB for a ground-truth map)."""

import numpy as np
import pytest

from pcgau import synthetic as syn
from pcgau.errors import InputError
from pcgau.geometry.correspondence import Correspondence, read_vts
from pcgau.geometry.geodesics import geodesics_from
from pcgau.geometry.load import load_mesh
from pcgau.geometry.mesh import check_connected
from pcgau.geometry.shape import load_shape
from pcgau.pipeline import basis, evaluate, match

NAMES = ["pose0", "pose1", "pose2", "pose3", "remesh0"]


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    out = tmp_path_factory.mktemp("synthetic")
    names = syn.write_dataset(out, seed=0)
    assert names == NAMES
    return out


@pytest.fixture(scope="module")
def template():
    return syn.make_template(seed=0)


@pytest.fixture(scope="module")
def meshes(folder):
    return {n: load_mesh(folder / f"{n}.off") for n in NAMES}


@pytest.fixture(scope="module")
def shapes(folder):
    return {n: load_shape(folder / f"{n}.off") for n in NAMES}


def unique_edges(F):
    return np.unique(np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1), axis=0)


def test_same_seed_gives_identical_bytes(folder, tmp_path):
    assert syn.write_dataset(tmp_path, seed=0) == NAMES
    for n in NAMES:
        for ext in (".off", ".vts"):
            assert (tmp_path / (n + ext)).read_bytes() == (folder / (n + ext)).read_bytes(), n + ext


def test_seed_changes_the_body():
    a, b = syn.make_body(0), syn.make_body(1)
    assert not np.allclose(a.radii, b.radii)
    assert not np.allclose([limb.length for limb in a.limbs], [limb.length for limb in b.limbs])


def test_every_shape_is_a_valid_connected_well_shaped_mesh(meshes):
    for name, (V, F) in meshes.items():  # load_mesh validates (manifold, no degenerate...)
        check_connected(V, F, name)
        assert 2000 <= V.shape[0] <= 4000, (name, V.shape[0])
        assert len(V) - len(unique_edges(F)) + len(F) == 2, name  # closed, genus 0
        assert syn.min_angles(V, F).min() > 15.0, name
    assert meshes["remesh0"][0].shape[0] != meshes["pose0"][0].shape[0]


def test_poses_share_connectivity(meshes):
    F0 = meshes["pose0"][1]
    for n in ("pose1", "pose2", "pose3"):
        assert np.array_equal(meshes[n][1], F0)


def test_vts_files_are_consistent(folder, meshes):
    rows = {n: read_vts(folder / f"{n}.vts", meshes[n][0].shape[0]) for n in NAMES}
    R = len(rows["pose0"])
    assert all(len(r) == R for r in rows.values())
    for n in ("pose0", "pose1", "pose2", "pose3"):
        assert np.array_equal(rows[n], np.arange(R))  # identity on template ids
    assert rows["remesh0"].max() < meshes["remesh0"][0].shape[0]
    # every pair reads through the library
    corr = Correspondence.from_vts(folder / "pose0.vts", folder / "remesh0.vts", R, meshes["remesh0"][0].shape[0])
    assert corr.kind == "vts" and len(corr.corr_M) == R


def test_remeshed_ground_truth_is_the_nearest_vertex(template, meshes, folder):
    V, F = template
    X, _ = syn.make_pose(V, F, pose=4, seed=0)  # remesh0 is pose 4 remeshed
    V2 = meshes["remesh0"][0]
    vts = read_vts(folder / "remesh0.vts", len(V2))
    gap = np.linalg.norm(X - V2[vts], axis=1)
    edge = syn.edge_length_for(V, F, len(V))
    assert gap.max() < edge  # within one edge everywhere
    assert np.median(gap) < 0.5 * edge


def test_poses_are_near_isometric(template, meshes):
    V, F = template
    E = unique_edges(F)
    L0 = np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1)
    src = np.arange(0, len(V), 300)
    D0 = geodesics_from(V, F, src, workers=1)
    for n in ("pose0", "pose1", "pose2", "pose3"):
        X = meshes[n][0]
        strain = np.abs(np.linalg.norm(X[E[:, 0]] - X[E[:, 1]], axis=1) / L0 - 1.0)
        assert strain.mean() < 0.02 and np.percentile(strain, 95) < 0.05, (n, strain.mean())
        D = geodesics_from(X, F, src, workers=1)
        far = D0 > 0.5
        assert np.median(np.abs(D[far] / D0[far] - 1.0)) < 0.02, n


def test_articulation_alone_keeps_the_torso_and_centre_lines(template):
    V, F = template
    body = syn.make_body(0)
    chain, s = syn.rig(V, body)
    X, _ = syn.make_pose(V, F, pose=1, seed=0, warp=0.0)
    assert np.array_equal(X[chain == 0], V[chain == 0])
    assert not np.allclose(X, V)
    # a bend keeps arc length along the axis
    limb = body.limbs[0]
    t = np.linspace(0.0, limb.length, 200)
    P = limb.root + np.outer(t, limb.axis)
    B = syn.bend(P, t, limb.root, limb.axis, limb.forward, limb.joints[0], limb.bend_len, 0.7)
    assert np.allclose(np.linalg.norm(np.diff(B, axis=0), axis=1), t[1] - t[0])
    assert not np.allclose(B, P)


def test_marching_tetrahedra_gives_a_closed_outward_surface():
    h = 0.1
    g = np.arange(-1.3, 1.3 + h / 2, h)
    P = np.stack(np.meshgrid(g, g, g, indexing="ij"), axis=-1).reshape(-1, 3)
    values = (np.linalg.norm(P, axis=1) - 1.01).reshape(len(g), len(g), len(g))
    V, F = syn.marching_tetrahedra(values, np.full(3, g[0]), h)
    assert len(V) - len(unique_edges(F)) + len(F) == 2
    volume = np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() / 6.0
    assert volume == pytest.approx(4.0 / 3.0 * np.pi * 1.01**3, rel=0.03)  # > 0: outwards


def test_bad_parameters_are_rejected(tmp_path):
    with pytest.raises(InputError, match="resolution"):
        syn.make_template(resolution=200)
    with pytest.raises(InputError, match="n_poses"):
        syn.write_dataset(tmp_path, n_poses=0)
    with pytest.raises(InputError, match="n_remeshed"):
        syn.write_dataset(tmp_path, n_remeshed=-1)


@pytest.fixture(scope="module")
def gt_errors(shapes, folder):
    """GT-map errors on pose0 (k=30, q=500) for pose0 -> pose1 and pose0 -> remesh0."""
    from pcgau.geometry.geodesics import geodesic_matrix

    M = shapes["pose0"]
    D = geodesic_matrix(M.V, M.F)
    bases = {
        (n, kind): basis(shapes[n], kind, k=30, q=500)
        for n in ("pose0", "pose1", "remesh0")
        for kind in ("pcgau", "lb")
    }
    out = {}
    for target in ("pose1", "remesh0"):
        N = shapes[target]
        corr = Correspondence.from_vts(folder / "pose0.vts", folder / f"{target}.vts", M.n, N.n)
        for kind in ("pcgau", "lb"):
            _, p2p = match(M, N, bases["pose0", kind], bases[target, kind], "gt", corr, k=30)
            out[target, kind] = evaluate(M, p2p, corr, D)
    return out


def test_pcgau_beats_lb_with_the_ground_truth_map(gt_errors, template):
    """The paper's claim on this data (GT functional map, k=30, q=500; seed 0 measured
    pose0->pose1 AGE 0.0035 vs 0.0061, pose0->remesh0 0.0114 vs 0.0164), with LB's error
    on the thin limbs."""
    chain, _ = syn.rig(template[0], syn.make_body(0))
    limbs = chain > 0  # rows of the vts = template vertices
    (err_pc, age_pc), (err_lb, age_lb) = gt_errors["pose1", "pcgau"], gt_errors["pose1", "lb"]
    assert age_pc < 0.8 * age_lb, (age_pc, age_lb)
    assert err_lb[limbs].mean() > 3 * err_lb[~limbs].mean()  # LB fails on the extremities
    assert err_pc[limbs].mean() < err_lb[limbs].mean()
    (_, age_pc), (_, age_lb) = gt_errors["remesh0", "pcgau"], gt_errors["remesh0", "lb"]
    assert age_pc < 0.9 * age_lb, (age_pc, age_lb)


@pytest.mark.slow
def test_subdivide_keeps_ids_area_and_shared_connectivity():
    from pcgau.geometry.mesh import face_areas, validate_mesh

    V, F = syn.make_template(resolution=1000)
    V1, F1 = syn.subdivide(V, F, 1)
    n_edges = len(np.unique(np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1), axis=0))
    assert V1.shape[0] == V.shape[0] + n_edges and F1.shape[0] == 4 * F.shape[0]
    assert np.array_equal(V1[: len(V)], V)
    assert np.isclose(face_areas(V1, F1).sum(), face_areas(V, F).sum())
    validate_mesh(V1, F1)
    check_connected(V1, F1)
    P, _ = syn.make_pose(V, F, pose=1)
    P1, G1 = syn.subdivide(P, F, 1)
    assert np.array_equal(G1, F1)
