"""Property-based tests (hypothesis) of the library's boundaries: the loader, the bases, the
point-wise conversion.

Valid meshes (jittered, rescaled, subdivided grid tori, open patches and tori with a hole, of
random sizes) must give bases orthonormal in the lumped mass (``Phi.T A Phi = I`` to 1e-8)
and maps of the right shape and index range; so must valid meshes with non-manifold edges
added, which are accepted with one :class:`pcgau.errors.MeshWarning`. Invalid ones (NaN or
infinite coordinates, faces out of range, wrong shapes, isolated vertices, zero-area triangles,
a vertex copy that cuts the surface; files of random bytes, truncated or corrupted files) must
raise :class:`pcgau.InputError` with a message. Nothing may raise anything else.

Every test is derandomized (the same examples on every run, no example database), so CI is
reproducible; the sizes are small so that the file runs in well under a minute on 2 cores.
"""

import os
import re
import string
import tempfile
from datetime import timedelta

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import pcgau
from meshes import grid, torus, torus_with_hole, write_obj, write_off, write_ply
from pcgau.synthetic import subdivide


def fuzz(max_examples):
    """Derandomized settings: the same examples on every run, no example database."""
    return settings(
        max_examples=max_examples,
        derandomize=True,
        database=None,
        deadline=timedelta(seconds=30),
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    )


TOL = 1e-8


def mass_orthonormality(Phi, V, F):
    a = pcgau.massmatrix(V, F).diagonal()
    return float(np.abs(Phi.T @ (a[:, None] * Phi) - np.eye(Phi.shape[1])).max())


def expect_input_error(fn, *args, **kwargs):
    """``fn`` must raise InputError with a non-empty one-line message; returns the message."""
    with pytest.raises(pcgau.InputError) as info:
        fn(*args, **kwargs)
    msg = str(info.value)
    assert msg.strip() and "\n" not in msg, repr(msg)
    return msg


# ----- random valid meshes ------------------------------------------------------------------------


@st.composite
def valid_meshes(draw, max_n=700):
    """(kind, V, F): a closed torus, an open grid patch or a torus with a hole, of random size,
    optionally subdivided once, then jittered (by at most 20% of the shortest edge, so that no
    triangle degenerates), rotated, scaled, and with its faces in random order."""
    kind = draw(st.sampled_from(["torus", "grid", "holed"]))
    if kind == "grid":
        V, F = grid(draw(st.integers(3, 20)), draw(st.integers(3, 20)))
    else:
        nu, nv = draw(st.integers(6, 24)), draw(st.integers(5, 16))
        if kind == "torus":
            V, F = torus(nu, nv, bend=draw(st.floats(0, 0.5)))
        else:
            V, F = torus_with_hole(nu, nv, length=draw(st.integers(1, 4)))
    if draw(st.booleans()) and 4 * len(V) <= max_n:
        V, F = subdivide(V, F)
    assume(len(V) <= max_n)
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    E = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    h = np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1).min()
    V = V + rng.uniform(-0.2, 0.2, V.shape) * h / np.sqrt(3)
    Q, _ = np.linalg.qr(rng.standard_normal((3, 3)))
    V = V @ Q.T * draw(st.sampled_from([1e-3, 1.0, 37.0]))
    if draw(st.booleans()):
        F = F[rng.permutation(len(F))]
    return kind, V, F


@pytest.mark.slow
@fuzz(40)
@given(valid_meshes())
def test_valid_meshes_pass_validation_and_survive_a_file_round_trip(mesh):
    kind, V, F = mesh
    pcgau.validate_mesh(V, F, kind)
    with tempfile.TemporaryDirectory() as tmp:
        for writer, ext in ((write_off, "off"), (write_ply, "ply"), (write_obj, "obj")):
            V2, F2 = pcgau.load_mesh(writer(os.path.join(tmp, f"m.{ext}"), V, F))
            assert V2.shape == V.shape and V2.dtype == np.float64 and F2.dtype == np.int64
            assert np.array_equal(F2, F), ext  # vertex and face order kept
            assert np.allclose(V2, V, rtol=1e-6, atol=1e-6 * np.abs(V).max()), ext
        Vn, _ = pcgau.load_mesh(os.path.join(tmp, "m.off"), normalize=True)
        assert abs(pcgau.face_areas(Vn, F).sum() - 1) < 1e-9


@fuzz(25)
@given(valid_meshes(), st.data())
def test_pc_gau_basis_is_mass_orthonormal(mesh, data):
    _, V, F = mesh
    V = pcgau.normalize_area(V, F)
    n = len(V)
    q = data.draw(st.integers(1, min(n, 120)), label="q")
    k = data.draw(st.integers(1, q), label="k")
    sigma = data.draw(st.sampled_from([0.005, 0.02, 0.05, 0.2, 1.0]), label="sigma")
    normalize = data.draw(st.booleans(), label="normalize")
    Phi, centers = pcgau.pc_gau_basis(V, F, q=q, sigma=sigma, k=k, normalize=normalize, workers=1, return_centers=True)
    assert Phi.shape == (n, k) and Phi.dtype == np.float64 and np.isfinite(Phi).all()
    assert centers.shape == (q,) and len(set(centers.tolist())) == q and 0 <= centers.min() and centers.max() < n
    assert mass_orthonormality(Phi, V, F) < TOL


@pytest.mark.slow
@fuzz(25)
@given(valid_meshes(max_n=500), st.data())
def test_lb_basis_is_mass_orthonormal(mesh, data):
    _, V, F = mesh
    V = pcgau.normalize_area(V, F)
    n = len(V)
    k = data.draw(st.integers(1, min(n - 1, 60)), label="k")
    evals, Phi = pcgau.lb_basis(V, F, k=k)
    assert Phi.shape == (n, k) and evals.shape == (k,) and np.isfinite(Phi).all()
    assert np.all(np.diff(evals) >= -1e-9) and evals[0] > -1e-8
    assert mass_orthonormality(Phi, V, F) < TOL


@fuzz(3)
@given(st.integers(24, 30), st.integers(16, 20), st.integers(0, 2**32 - 1), st.integers(20, 60))
def test_lb_basis_of_larger_meshes_is_mass_orthonormal(nu, nv, seed, k):
    """Above 1500 vertices lb_basis switches from the dense solver to shift-invert Lanczos."""
    V, F = subdivide(*torus(nu, nv, bend=0.3))
    V = pcgau.normalize_area(V + np.random.default_rng(seed).uniform(-1e-3, 1e-3, V.shape), F)
    assert len(V) > 1500
    evals, Phi = pcgau.lb_basis(V, F, k=k)
    assert Phi.shape == (len(V), k) and np.all(np.diff(evals) >= -1e-9)
    assert mass_orthonormality(Phi, V, F) < TOL


@fuzz(50)
@given(
    st.integers(1, 300),
    st.integers(1, 300),
    st.integers(1, 30),
    st.integers(1, 30),
    st.integers(0, 2**32 - 1),
    st.integers(0, 5),
    st.integers(0, 5),
)
def test_p2p_from_fmap_maps_every_target_vertex_to_a_source_vertex(nM, nN, kM, kN, seed, extra_M, extra_N):
    rng = np.random.default_rng(seed)
    Phi_M = rng.standard_normal((nM, kM + extra_M))  # a basis may hold more atoms than C uses
    Phi_N = rng.standard_normal((nN, kN + extra_N))
    C = rng.standard_normal((kN, kM))
    p2p = pcgau.p2p_from_fmap(C, Phi_M, Phi_N)
    assert p2p.shape == (nN,) and p2p.dtype == np.int64
    assert p2p.min() >= 0 and p2p.max() < nM
    # each target vertex goes to a nearest transferred source embedding
    X, Y = Phi_M[:, :kM] @ C.T, Phi_N[:, :kN]
    d = ((Y[:, None, :] - X[None, :, :]) ** 2).sum(-1)
    chosen = d[np.arange(nN), p2p]
    assert np.all(chosen <= d.min(axis=1) + 1e-9 * (1 + d.max()))


@fuzz(8)
@given(valid_meshes(max_n=300), valid_meshes(max_n=300), st.integers(2, 20))
def test_p2p_between_real_bases(mesh_M, mesh_N, k):
    (_, VM, FM), (_, VN, FN) = mesh_M, mesh_N
    _, PM = pcgau.lb_basis(VM, FM, k=k)
    _, PN = pcgau.lb_basis(VN, FN, k=k)
    p2p = pcgau.p2p_from_fmap(np.eye(k), PM, PN)
    assert p2p.shape == (len(VN),) and p2p.min() >= 0 and p2p.max() < len(VM)
    if VM.shape == VN.shape and np.array_equal(FM, FN) and np.allclose(VM, VN):
        assert np.array_equal(p2p, np.arange(len(VN)))


# ----- random invalid meshes (arrays) -------------------------------------------------------------


def _break_nonfinite(V, F, rng):
    V = V.copy()
    V[rng.integers(len(V)), rng.integers(3)] = rng.choice([np.nan, np.inf, -np.inf])
    return V, F, "NaN or infinite"


def _break_face_index(V, F, rng):
    F = F.copy()
    F[rng.integers(len(F)), rng.integers(3)] = rng.choice([-1 - int(rng.integers(10)), len(V) + int(rng.integers(10))])
    return V, F, "outside 0.."


def _break_isolated(V, F, rng):
    return np.vstack([V, V.max(0) + rng.uniform(1, 2, 3)]), F, "in no triangle (first"


def _break_seam(V, F, rng):
    i = int(rng.integers(len(V)))
    F = F.copy()
    faces = np.argwhere(F == i)
    F[faces[0, 0], faces[0, 1]] = len(V)  # one face of vertex i now uses a copy of it: the surface is cut
    # around the copy (its edges lie on boundary edges of i), or i is left isolated (its only face)
    return np.vstack([V, V[i]]), F, "in no triangle (first" if len(faces) == 1 else "cut along a seam"


def _add_fins(V, F, rng, count):
    """``count`` extra triangles on distinct interior edges (shared by two triangles), each
    closed by a new vertex above the edge: ``count`` non-manifold edges (None if the mesh has
    fewer interior edges)."""
    E = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    edges, counts = np.unique(E, axis=0, return_counts=True)
    interior = edges[counts == 2]
    if len(interior) < count:
        return None
    fins = interior[rng.choice(len(interior), count, replace=False)]
    apex = V[fins].mean(1) + rng.uniform(0.5, 1.0, (count, 3)) * np.ptp(V, axis=0).max()
    return np.vstack([V, apex]), np.vstack([F, np.column_stack([fins, len(V) + np.arange(count)])])


def _break_zero_area(V, F, rng):
    f = F[rng.integers(len(F))]
    V = V.copy()
    V[f[2]] = V[f[0]] + rng.uniform(0.2, 0.8) * (V[f[1]] - V[f[0]])  # collinear corners
    return V, F, "degenerate"


def _break_shape(V, F, rng):
    cases = [
        (V[:, :2], F, "(n, 3)"),
        (V, F[:, :2], "(m, 3)"),
        (V[:0], F, "(n, 3)"),
        (V, F[:0, :2], "(m, 3)"),  # no faces at all (F[:0]) is a point cloud, accepted
        (V.ravel(), F, "(n, 3)"),
        (V, np.hstack([F, F[:, :1]]), "(m, 3)"),
    ]
    return cases[rng.integers(len(cases))]


BREAKERS = [_break_nonfinite, _break_face_index, _break_isolated, _break_seam, _break_zero_area, _break_shape]


@fuzz(60)
@given(valid_meshes(max_n=400), st.sampled_from(BREAKERS), st.integers(0, 2**32 - 1))
def test_validate_mesh_refuses_broken_meshes_with_one_line(mesh, breaker, seed):
    _, V, F = mesh
    V, F, problem = breaker(V, F, np.random.default_rng(seed))
    msg = expect_input_error(pcgau.validate_mesh, V, F, "fuzzed")
    assert msg.startswith("fuzzed: ") and problem in msg


@pytest.mark.slow
@fuzz(25)
@given(valid_meshes(max_n=400), st.integers(1, 5), st.integers(0, 2**32 - 1))
def test_non_manifold_edges_are_accepted_with_one_warning_and_orthonormal_bases(mesh, count, seed):
    import warnings

    from pcgau.errors import MeshWarning

    _, V, F = mesh
    finned = _add_fins(V, F, np.random.default_rng(seed), count)
    assume(finned is not None)
    V, F = finned
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        text = pcgau.validate_mesh(V, F, "fins")
        V = pcgau.normalize_area(V, F)
        Phi = pcgau.pc_gau_basis(V, F, q=min(len(V), 40), sigma=0.05, k=10, workers=1)
        _, L = pcgau.lb_basis(V, F, k=min(10, len(V) - 1))
    assert [(w.category, str(w.message)) for w in caught] == [(MeshWarning, f"fins: {text}")]
    assert text.startswith(f"{count} non-manifold edge") and "(shared by more than two triangles" in text
    assert mass_orthonormality(Phi, V, F) < TOL and mass_orthonormality(L, V, F) < TOL


# Every broken mesh that validate_mesh refuses, the bases refuse too, with the same message
# (they validate their mesh first).
@pytest.mark.parametrize(
    "basis, breaker",
    [pytest.param(basis, b, id=f"{basis}-{b.__name__[7:]}") for basis in ("pcgau", "lb") for b in BREAKERS],
)
@pytest.mark.parametrize("seed", [0, 1])
def test_bases_refuse_broken_meshes(basis, breaker, seed):
    """As validate_mesh does: an InputError naming the problem."""
    V, F = torus(10, 8)
    V, F, problem = breaker(V, F, np.random.default_rng(seed))
    if basis == "pcgau":
        msg = expect_input_error(pcgau.pc_gau_basis, V, F, q=20, k=5, sigma=0.05, workers=1)
    else:
        msg = expect_input_error(pcgau.lb_basis, V, F, k=5)
    assert problem in msg


BAD_NUMBERS = st.one_of(
    st.integers(-5, 0),
    st.floats(allow_nan=True, allow_infinity=True).filter(lambda x: not float(x).is_integer()),
    st.just(10**6),
    st.just(True),
)


@fuzz(40)
@given(valid_meshes(max_n=300), st.sampled_from(["q", "k", "sigma"]), BAD_NUMBERS)
def test_bases_refuse_bad_parameters(mesh, name, value):
    _, V, F = mesh
    V = pcgau.normalize_area(V, F)
    if name == "sigma":
        assume(
            value is None
            or isinstance(value, str)
            or not (isinstance(value, (int, float)) and value > 0 and np.isfinite(value))
        )
    params = dict(q=20, k=5, sigma=0.05)
    params[name] = value
    expect_input_error(pcgau.pc_gau_basis, V, F, workers=1, **params)
    if name == "k":
        expect_input_error(pcgau.lb_basis, V, F, k=value)


@pytest.mark.parametrize("name", ["q", "k"])
def test_bases_refuse_a_missing_parameter(name):
    V, F = torus(10, 8)
    params = dict(q=20, k=5, sigma=0.05)
    params[name] = None
    expect_input_error(pcgau.pc_gau_basis, pcgau.normalize_area(V, F), F, workers=1, **params)


P2P_CASES = ["C too wide", "C too tall", "C not 2-D", "1-D Phi_N", "NaN in C", "NaN in Phi_M"]


@pytest.mark.parametrize("case", P2P_CASES)
@pytest.mark.parametrize("seed", [0, 1])
def test_p2p_from_fmap_refuses_inconsistent_shapes_and_nan(case, seed):
    rng = np.random.default_rng(seed)
    nM, nN, kM, kN = (int(x) for x in rng.integers(3, 40, 4))
    C, Phi_M, Phi_N = rng.standard_normal((kN, kM)), rng.standard_normal((nM, kM)), rng.standard_normal((nN, kN))
    if case == "C too wide":
        C = rng.standard_normal((kN, kM + 1))
    elif case == "C too tall":
        C = rng.standard_normal((kN + 1, kM))
    elif case == "C not 2-D":
        C = C.ravel()
    elif case == "NaN in C":
        C[rng.integers(kN), rng.integers(kM)] = np.nan
    elif case == "NaN in Phi_M":
        Phi_M[rng.integers(nM), rng.integers(kM)] = np.nan
    else:
        Phi_N = Phi_N[:, 0]
    expect_input_error(pcgau.p2p_from_fmap, C, Phi_M, Phi_N)


# ----- random invalid files -----------------------------------------------------------------------

EXTENSIONS = [".off", ".ply", ".obj", ".stl", ".mat"]


def load_or_input_error(path):
    """``load_mesh`` either returns a valid mesh or raises InputError naming the file."""
    try:
        V, F = pcgau.load_mesh(path)
    except pcgau.InputError as exc:
        assert str(exc).startswith(f"{path}: ") and "\n" not in str(exc), str(exc)
        return None
    pcgau.validate_mesh(V, F, path)
    assert V.dtype == np.float64 and F.dtype == np.int64
    return V, F


def test_an_obj_face_beyond_the_vertices_is_an_input_error_not_a_crash(tmp_path):
    """The example hypothesis 6.173 found: an OBJ whose first ``v`` line lost its ``v`` has
    faces that name one vertex too many; pymeshlab's reader corrupts memory on it and the
    process died (SIGSEGV or abort). Also index 0 and a relative index before the first vertex."""
    V, F = torus(12, 8)
    path = write_obj(str(tmp_path / "m.obj"), V, F)
    lines = open(path).read().splitlines()
    first = next(i for i, ln in enumerate(lines) if ln.startswith("v "))
    broken = lines[:first] + ["GC.0JA3" + lines[first]] + lines[first + 1 :]
    open(path, "w").write("\n".join(broken) + "\n")
    with pytest.raises(
        pcgau.InputError,
        match=rf"^{re.escape(path)}: line \d+: a face refers to vertex {len(V)}, "
        rf"but the file has {len(V) - 1} vertices",
    ):
        pcgau.load_mesh(path)
    for face in ("f 0 1 2", "f -1 -2 -3"):
        open(path, "w").write(face + "\n" + "\n".join(lines) + "\n")
        with pytest.raises(pcgau.InputError, match="a face refers to vertex"):
            pcgau.load_mesh(path)


@pytest.mark.parametrize("index", [-1, 96, 500])
def test_an_off_face_beyond_the_vertices_is_an_input_error_not_a_crash(tmp_path, index):
    """``pymeshlab``'s OFF reader corrupts memory on a face index outside the vertices: the test
    suite's 500-vertex file with index 507 killed a pytest worker once on 2026-12-16. Checked
    before pymeshlab reads the file, with comments and blank lines in it too."""
    V, F = torus(12, 8)
    F[5, 1] = index
    path = str(tmp_path / "m.off")
    write_off(path, V, F)
    with pytest.raises(
        pcgau.InputError,
        match=rf"^{re.escape(path)}: line 104: a face refers to vertex {index}, "
        rf"but the file has {len(V)} vertices",
    ):
        pcgau.load_mesh(path)
    lines = open(path).read().splitlines()
    open(path, "w").write("\n".join(lines[:2] + ["# a comment", ""] + lines[2:]) + "\n")
    with pytest.raises(pcgau.InputError, match=rf"line 106: a face refers to vertex {index},"):
        pcgau.load_mesh(path)


@fuzz(80)
@given(st.binary(min_size=0, max_size=3000), st.sampled_from(EXTENSIONS))
def test_garbage_bytes_never_crash_the_loader(data, ext):
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "garbage" + ext)
        with open(path, "wb") as fh:
            fh.write(data)
        load_or_input_error(path)


HEADERS = {
    ".off": b"OFF\n",
    ".ply": b"ply\nformat ascii 1.0\n",
    ".obj": b"v 0 0 0\n",
    ".stl": b"solid x\n facet",
    ".mat": b"MATLAB 5.0 MAT-file",
}


@fuzz(60)
@given(st.sampled_from(EXTENSIONS), st.binary(min_size=0, max_size=2000))
def test_a_right_header_before_garbage_never_crashes_the_loader(ext, data):
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "header" + ext)
        with open(path, "wb") as fh:
            fh.write(HEADERS[ext] + data)
        load_or_input_error(path)


def _write_mesh_file(path, ext, V, F):
    if ext == ".off":
        return write_off(path, V, F)
    if ext == ".ply":
        return write_ply(path, V, F)
    if ext == ".obj":
        return write_obj(path, V, F)
    if ext == ".stl":
        with open(path, "w") as fh:
            fh.write("solid s\n")
            for f in F:
                fh.write(" facet normal 0 0 0\n  outer loop\n")
                fh.writelines(f"   vertex {x!r} {y!r} {z!r}\n" for x, y, z in V[f])
                fh.write("  endloop\n endfacet\n")
            fh.write("endsolid s\n")
        return path
    import scipy.io

    scipy.io.savemat(path, {"surface": {"X": V[:, 0], "Y": V[:, 1], "Z": V[:, 2], "TRIV": F + 1}})
    return path


@fuzz(60)
@given(valid_meshes(max_n=200), st.sampled_from(EXTENSIONS), st.floats(0, 1), st.data())
def test_truncated_or_corrupted_files_load_correctly_or_raise_input_error(mesh, ext, where, data):
    _, V, F = mesh
    with tempfile.TemporaryDirectory() as tmp:
        path = _write_mesh_file(os.path.join(tmp, "m" + ext), ext, V, F)
        raw = open(path, "rb").read()
        how = data.draw(st.sampled_from(["truncate", "overwrite", "insert"]), label="how")
        at = int(where * len(raw))
        if how == "truncate":
            raw = raw[:at]
        elif how == "overwrite":
            junk = data.draw(
                st.binary(min_size=1, max_size=8) | st.sampled_from([b"nan", b"inf", b"-1", b"9999999", b"\x00"]),
                label="junk",
            )
            raw = raw[:at] + junk + raw[at + len(junk) :]
        else:
            raw = (
                raw[:at]
                + data.draw(st.text(string.printable, min_size=1, max_size=12), label="text").encode()
                + raw[at:]
            )
        with open(path, "wb") as fh:
            fh.write(raw)
        load_or_input_error(path)
