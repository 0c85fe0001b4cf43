"""The metrics of a point-wise map between a pair, each a registry entry
(:class:`pcgau.registry.Metric` with ``scope="pair"``).

The workflow's pair job computes every registered pair metric of each map on a dataset with
ground truth (:func:`compute_all`), stores their arrays beside the map and their values as the
artifact's parameters; ``pairs.csv`` has one column per value, in registration order. The
built-in one is the paper's (section 4): ``age``, the geodesic error of the map at every
corresponded point, on the source at unit area, and its mean, the AGE (Table 2, the relative
errors and the failed maps are made from it). A metric of your own:
``compute(ctx, **params) -> (arrays, values)`` for a :class:`PairContext`.
"""

from dataclasses import dataclass

from ..defaults import DEFAULTS
from ..registry import Metric, register
from . import metrics


@dataclass
class PairContext:
    """What a pair metric reads: the source and target (:class:`~pcgau.geometry.shape.Shape`),
    the map ``p2p`` (one source vertex per target vertex), the ground truth ``corr``
    (:class:`~pcgau.geometry.correspondence.Correspondence`) and the evaluation geodesics ``D``
    of the source (n_M, n_M) or None (then the distances needed are searched, with the backend
    ``geodesics``: edges, heat or exact)."""

    M: object
    N: object
    p2p: object
    corr: object
    D: object = None
    geodesics: str = DEFAULTS["geodesics"]


def compute_all(ctx, values=None):
    """Every registered pair metric of the map of ``ctx``: ``(arrays, values)``, those of all
    metrics merged. ``values``: ``{metric: {param: value}}`` (default the metrics' defaults)."""
    from .. import registry

    arrays, results = {}, {}
    for m in registry.metrics("pair"):
        a, v = m.compute(ctx, **dict(m.defaults, **(values or {}).get(m.name, {})))
        arrays.update(a)
        results.update(v)
    return arrays, results


def ground_truth_errors(M, p2p, corr, D_M=None, geodesics=DEFAULTS["geodesics"]):
    """The geodesic error of ``p2p`` at every corresponded point, on M at unit area, and their
    mean, the AGE: ``(errors, age)`` (:func:`pcgau.pipeline.evaluate`, and the ``age`` metric).
    ``D_M``: M's evaluation geodesics (n, n), or None to compute the distances needed with
    the backend ``geodesics`` (edges, heat, exact)."""
    err = metrics.geodesic_errors(p2p, corr.corr_M, corr.corr_N, D_M, M.V, M.F, geodesics)
    return err, metrics.age(err)


def _age(ctx):
    err, age = ground_truth_errors(ctx.M, ctx.p2p, ctx.corr, ctx.D, ctx.geodesics)
    arrays = {"error": err, "corr_M": ctx.corr.corr_M, "corr_N": ctx.corr.corr_N}
    if ctx.corr.rows is not None:  # pairs on stray pieces were left out: the file's row of each point
        arrays["rows"] = ctx.corr.rows
    return arrays, {"age": age, "points": len(err)}


register(
    Metric(
        "age",
        _age,
        ("age",),
        "AGE is the mean geodesic error on the source (unit area) at the ground-truth points",
        scope="pair",
    )
)
