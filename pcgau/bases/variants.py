"""Two bases built on PC-GAU, registered in :mod:`pcgau.registry` like any plug-in.

``pcgau_multi``: the paper's future work (i), "a different composition of the dictionary": the
dictionary holds, at the same q centres, Gaussians of several amplitudes (``sigmas``), then the
same area-weighted PCA as PC-GAU. Wide Gaussians carry the coarse shape, narrow ones the
detail; with one amplitude it is PC-GAU exactly.

``hybrid``: the first ``k_lb`` LB eigenfunctions, then the ``k - k_lb`` leading principal
components of the PC-GAU Gaussians once the span of those eigenfunctions is projected out,
all orthonormal in the mass inner product (after the LB + elastic hybrid bases of Bastian et
al., CVPR 2024). The low frequencies are LB's own, isometry-invariant ones; the rest are local
PC-GAU atoms that LB would need many more eigenfunctions to express.

Both read the workflow's stored (n, q) geodesics, as PC-GAU does.
"""

import numpy as np

from ..defaults import DEFAULTS
from ..errors import InputError, check_positive_int
from ..geometry.laplacian import mass_vector, reorthonormalize, sign_convention
from ..params import Param, positive_finite, positive_int
from ..registry import Basis, register
from .pcgau import centre_geodesics, gaussian_memory, principal_atoms, weighted_gaussians

SIGMAS = DEFAULTS["sigmas"]
K_LB = DEFAULTS["k_lb"]
MB = 8e-6  # one float64 in MB


def pc_gau_multi_from_geodesics(D, mass, sigmas=SIGMAS, k=DEFAULTS["k"], normalize=DEFAULTS["normalize"]):
    """Atoms (n, k), A-orthonormal: PCA of the Gaussians of every amplitude in ``sigmas`` at the
    q centres of ``D`` (n, q); ``1 <= k <= q * len(sigmas)``."""
    D = np.asarray(D)
    sigmas = _sigmas(sigmas)
    k = check_positive_int("k", k, D.shape[1] * len(sigmas), "q times the number of sigmas")
    a = mass_vector(mass)
    X = np.hstack([weighted_gaussians(D, a, s, normalize) for s in sigmas])
    return principal_atoms(X, a, k)


def hybrid_from_geodesics(D, mass, lb_atoms, k=DEFAULTS["k"], sigma=DEFAULTS["sigma"], normalize=DEFAULTS["normalize"]):
    """Atoms (n, k), A-orthonormal: the columns of ``lb_atoms`` (n, k_lb; the first LB
    eigenfunctions, A-orthonormal), then the ``k - k_lb`` leading principal components of the
    PC-GAU Gaussians (distances ``D`` (n, q), amplitude ``sigma``) with the span of ``lb_atoms``
    removed. With ``k <= k_lb``: the first k LB eigenfunctions."""
    D, lb_atoms = np.asarray(D), np.asarray(lb_atoms)
    k_lb = lb_atoms.shape[1]
    if k <= k_lb:
        return lb_atoms[:, :k].copy()
    check_positive_int("k", k - k_lb, D.shape[1], "q, the number of Gaussians (k - k_lb PC-GAU atoms)")
    a = mass_vector(mass)
    X = weighted_gaussians(D, a, sigma, normalize)
    L = np.sqrt(a)[:, None] * lb_atoms  # orthonormal columns in the plain inner product
    X -= L @ (L.T @ X)
    X -= L @ (L.T @ X)  # twice is enough (Kahan): the residual is orthogonal to working precision
    rest = principal_atoms(X, a, k - k_lb)
    Phi = reorthonormalize(np.hstack([lb_atoms, rest]), a)  # Cholesky-QR: the LB columns stay first
    return np.hstack([lb_atoms, sign_convention(Phi[:, k_lb:], a)])


def _sigmas(value):
    s = tuple(float(v) for v in np.atleast_1d(value))
    if not s or not all(np.isfinite(v) and v > 0 for v in s):
        raise InputError("sigmas", f"must be positive and finite values, got {value!r}")
    return s


def _sigmas_check(value):
    try:
        _sigmas(value)
    except (InputError, TypeError, ValueError):
        return f"must be a list of amplitudes > 0, got {value!r}"
    return None


def _centre_geodesics(shape, q, workers):
    return centre_geodesics(shape.V, shape.F, q, workers=workers)


# ----- the registry entries ---------------------------------------------------------------------


def _multi(shape, k, q=DEFAULTS["q"], sigmas=SIGMAS, normalize=DEFAULTS["normalize"], workers=None):
    D, _ = _centre_geodesics(shape, q, workers)
    return pc_gau_multi_from_geodesics(D, shape.mass, sigmas, k, normalize)


def _hybrid(
    shape, k, k_lb=K_LB, q=DEFAULTS["q"], sigma=DEFAULTS["sigma"], normalize=DEFAULTS["normalize"], workers=None
):
    D, _ = _centre_geodesics(shape, q, workers)
    return hybrid_from_geodesics(D, shape.mass, shape.lb(min(k_lb, k))[1], k, sigma, normalize)


def _hybrid_from_geodesics(
    shape, D, centers, k, k_lb=K_LB, sigma=DEFAULTS["sigma"], normalize=DEFAULTS["normalize"], **_
):
    return hybrid_from_geodesics(D, shape.mass, shape.lb(min(k_lb, k))[1], k, sigma, normalize)


def _q(name):
    return Param(
        "q", DEFAULTS["q"], "number of Gaussian centres, <= n", ("bases", name, "q"), check=positive_int, slug="_q"
    )


def _normalize(name):
    return Param(
        "normalize",
        DEFAULTS["normalize"],
        "normalize the Gaussians in the mesh inner product",
        ("bases", name, "normalize"),
        slug="_n",
    )


register(
    Basis(
        "pcgau_multi",
        "PC-GAU multi",
        "tab:purple",
        _multi,
        params=(
            _q("pcgau_multi"),
            Param(
                "sigmas",
                SIGMAS,
                "Gaussian amplitudes of the dictionary (unit area), each > 0",
                ("bases", "pcgau_multi", "sigmas"),
                check=_sigmas_check,
                slug="_s",
            ),
            _normalize("pcgau_multi"),
        ),
        needs_geodesics=True,
        summary=("q", "sigmas"),
        threads=2,
        from_geodesics=lambda shape, D, centers, k, q=DEFAULTS["q"], sigmas=SIGMAS, normalize=True, **_: (
            pc_gau_multi_from_geodesics(D, shape.mass, sigmas, k, normalize)
        ),
        k_limit=lambda p: (
            p["q"] * len(p["sigmas"]),
            f"q x {len(p['sigmas'])} sigmas = {p['q'] * len(p['sigmas'])} Gaussians",
        ),
        n_limit=lambda k, p: ("q", p["q"]),
        memory=lambda n, k, q=DEFAULTS["q"], sigmas=SIGMAS, **_: (
            2 * n * q * len(sigmas) * MB + 3 * (q * len(sigmas)) ** 2 * MB
        ),
    )
)

register(
    Basis(
        "hybrid",
        "LB+PC-GAU",
        "tab:orange",
        _hybrid,
        params=(
            Param(
                "k_lb",
                K_LB,
                "LB eigenfunctions first; the other k - k_lb atoms are PC-GAU's",
                ("bases", "hybrid", "k_lb"),
                check=lambda v: None if v >= 0 else f"must be >= 0, got {v}",
                slug="_l",
            ),
            _q("hybrid"),
            Param(
                "sigma",
                DEFAULTS["sigma"],
                "Gaussian amplitude of the PC-GAU atoms, > 0, for unit area",
                ("bases", "hybrid", "sigma"),
                check=positive_finite,
                slug="_s",
            ),
            _normalize("hybrid"),
        ),
        needs_geodesics=True,
        needs_lb=True,
        from_geodesics=_hybrid_from_geodesics,
        summary=("k_lb", "q", "sigma"),
        threads=2,
        k_limit=lambda p: (
            p["q"] + p["k_lb"],
            f"k_lb + q = {p['k_lb'] + p['q']}: a hybrid basis has at most k_lb + q atoms",
        ),
        n_limit=lambda k, p: ("q", max(p["q"], p["k_lb"])),
        memory=lambda n, k, q=DEFAULTS["q"], **_: gaussian_memory(n, k, q) + 30 * n * k * MB,
    )
)
