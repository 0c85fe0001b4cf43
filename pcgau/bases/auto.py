"""``pcgau_auto``: PC-GAU with the amplitude sigma chosen on each mesh by its own locality.

The paper's future work (ii): "the usage of the proposed locality-preservation metrics to
perform an optimal selection of parameters mesh-by-mesh". sigma is chosen from the mesh alone,
never from a ground truth or from the other shape of a pair:

1. the criterion is the mean MGD (section 3.3, t = 10 neighbours) of the basis's embedding
   ``Emb(x) = Phi[x]``, over the q centres of the Gaussians (an even sample of the surface whose
   geodesic rows are already computed): how far, geodesically, the t nearest embeddings lie
   compared with the t nearest vertices; 1 is perfect locality;
2. it is evaluated at ``steps`` amplitudes spaced geometrically from ``sigma_min`` to
   ``sigma_max`` (unit area), each with the PC-GAU basis of that amplitude and the same k;
3. a least-squares parabola in ``log sigma`` through the best amplitude and the two on each
   side gives the chosen sigma between grid points: near its minimum the MGD curve is flat to
   within its sampling noise, and the fit gives near-isometric shapes near-equal values rather
   than grid points 40 % apart.

Why MGD has an interior minimum: narrow Gaussians barely overlap, so the atoms are nearly the
Gaussians themselves and vertices between centres get near-zero, indistinct embeddings; wide
Gaussians give smooth, global atoms whose embedding no longer separates nearby vertices.
Amplitudes below the squared covering radius of the centres (the largest distance of a vertex
to its nearest centre), where some vertices lie outside every Gaussian's width, are not
tried: that is the degenerate end.

The chosen sigma, the amplitudes tried and their MGD are stored beside the atoms (datasets
``sigma``, ``candidates``, ``mgd``). With ``k`` a list in the workflow, sigma is chosen for
the largest k and the smaller bases are its leading atoms.
"""

import warnings

import numpy as np

from ..defaults import DEFAULTS
from ..errors import InputError, MeshWarning
from ..evaluation.metrics import embedding_metrics
from ..params import Param, positive_finite, positive_int
from ..registry import Basis, Built, register
from .pcgau import centre_geodesics, gaussian_memory, pc_gau_from_geodesics

MB = 8e-6  # one float64 in MB
MGD_T = DEFAULTS["t"]  # the paper's MGD neighbourhood


def candidate_sigmas(sigma_min=DEFAULTS["sigma_min"], sigma_max=DEFAULTS["sigma_max"], steps=DEFAULTS["steps"]):
    """The amplitudes tried: ``steps`` values from ``sigma_min`` to ``sigma_max``, geometric."""
    if not 0 < sigma_min <= sigma_max:
        raise InputError("sigma_min", f"must be > 0 and <= sigma_max, got {sigma_min} and {sigma_max}")
    return np.geomspace(sigma_min, sigma_max, steps) if steps > 1 else np.array([float(sigma_min)])


def centre_metrics(Phi, D, centers, s=MGD_T, t=MGD_T):
    """Dis, EGDC (s) and MGD (t) of the embedding ``Phi`` (n, k) at the centres, from their
    geodesic rows ``D`` (n, q): :func:`pcgau.evaluation.metrics.embedding_metrics` on that sample."""
    D = np.asarray(D)
    at = np.full(D.shape[0], -1, dtype=np.int64)
    at[np.asarray(centers)] = np.arange(D.shape[1])
    return embedding_metrics(Phi, lambda idx: D[:, at[idx]].T, s=s, t=t, vertices=centers)


def centre_mgd(Phi, D, centers, t=MGD_T):
    """Mean MGD of the embedding ``Phi`` (n, k) over the centres (the criterion)."""
    return float(np.mean(centre_metrics(Phi, D, centers, t, t)["mgd"]))


def choose_sigma(D, mass, centers, k, candidates, normalize=DEFAULTS["normalize"]):
    """``(sigma, Phi, tried, mgd)``: the amplitude of least mean centre MGD (see the module),
    its atoms (n, k), and the amplitudes tried with their MGD (the chosen one last)."""
    D = np.asarray(D)
    cover = float(np.max(np.min(D, axis=1))) ** 2
    tried = sorted(float(s) for s in candidates if s >= cover)
    if not tried:
        raise InputError(
            "sigma_max",
            f"every candidate sigma is below {cover:.3g}, the squared covering radius "
            f"of the {D.shape[1]} centres: raise sigma_max (or q)",
        )
    scores = [centre_mgd(pc_gau_from_geodesics(D, mass, s, k, normalize), D, centers) for s in tried]
    i = int(np.argmin(scores))
    if 0 < i < len(tried) - 1:
        sigma = _parabola_min(np.log(tried), np.array(scores), i)
    else:
        sigma = tried[i]
        if len(tried) > 1:
            warnings.warn(
                MeshWarning(
                    f"pcgau_auto: the least MGD is at the end of the sigma range ({sigma:.3g}); "
                    f"widen sigma_min/sigma_max"
                ),
                stacklevel=2,
            )
    Phi = pc_gau_from_geodesics(D, mass, sigma, k, normalize)
    return sigma, Phi, np.array(tried + [sigma]), np.array(scores + [centre_mgd(Phi, D, centers)])


def _parabola_min(u, f, i):
    """``exp`` of the minimum of the least-squares parabola through the points ``(u[j], f[j])``
    within two of ``i`` (an interior grid minimum), clipped to ``[u[i - 1], u[i + 1]]``; ``u[i]``
    when the fit is not convex. Near its minimum MGD varies by less than its sampling noise from
    one grid point to the next, so a fit over five points, not the smallest value, places sigma."""
    j = slice(max(i - 2, 0), i + 3)
    a, b, _ = np.polyfit(u[j], f[j], 2)
    x = -b / (2 * a) if a > 0 else u[i]
    return float(np.exp(np.clip(x, u[i - 1], u[i + 1])))


# ----- the registry entry -----------------------------------------------------------------------


def _auto_from_geodesics(
    shape,
    D,
    centers,
    k,
    q=DEFAULTS["q"],
    sigma_min=DEFAULTS["sigma_min"],
    sigma_max=DEFAULTS["sigma_max"],
    steps=DEFAULTS["steps"],
    normalize=DEFAULTS["normalize"],
    **_,
):
    sigma, Phi, tried, mgd = choose_sigma(
        D, shape.mass, centers, k, candidate_sigmas(sigma_min, sigma_max, steps), normalize
    )
    return Built(Phi, {"sigma": np.float64(sigma), "candidates": tried, "mgd": mgd})


def _auto(
    shape,
    k,
    q=DEFAULTS["q"],
    sigma_min=DEFAULTS["sigma_min"],
    sigma_max=DEFAULTS["sigma_max"],
    steps=DEFAULTS["steps"],
    normalize=DEFAULTS["normalize"],
    workers=None,
):
    D, centers = centre_geodesics(shape.V, shape.F, q, workers=workers)
    return _auto_from_geodesics(shape, D, centers, k, q, sigma_min, sigma_max, steps, normalize)


def _key(name):
    return ("bases", "pcgau_auto", name)


register(
    Basis(
        "pcgau_auto",
        "PC-GAU auto-σ",
        "tab:green",
        _auto,
        params=(
            Param("q", DEFAULTS["q"], "number of Gaussian centres, <= n", _key("q"), check=positive_int, slug="_q"),
            Param(
                "sigma_min",
                DEFAULTS["sigma_min"],
                "smallest amplitude tried (unit area), > 0",
                _key("sigma_min"),
                check=positive_finite,
                slug="_s",
            ),
            Param(
                "sigma_max",
                DEFAULTS["sigma_max"],
                "largest amplitude tried (unit area), >= sigma_min",
                _key("sigma_max"),
                check=positive_finite,
                slug="-",
            ),
            Param(
                "steps",
                DEFAULTS["steps"],
                "amplitudes tried, spaced geometrically",
                _key("steps"),
                check=positive_int,
                slug="x",
            ),
            Param(
                "normalize",
                DEFAULTS["normalize"],
                "normalize the Gaussians in the mesh inner product",
                _key("normalize"),
                slug="_n",
            ),
        ),
        needs_geodesics=True,
        from_geodesics=_auto_from_geodesics,
        summary=("q", "sigma_min", "sigma_max"),
        threads=2,
        k_limit=lambda p: (p["q"], f"q={p['q']}: a PC-GAU basis has at most q atoms"),
        n_limit=lambda k, p: ("q", p["q"]),
        memory=lambda n, k, q=DEFAULTS["q"], **_: gaussian_memory(n, k, q) + 3 * n * k * MB,
    )
)
