"""The metrics of a point-wise map between a pair, each a registry entry
(:class:`pcgau.registry.Metric` with ``scope="pair"``).

The workflow's pair job computes every registered pair metric of each map on a dataset with
ground truth (:func:`compute_all`), stores their arrays beside the map and their values as the
artifact's parameters; ``pairs.csv`` has one column per value, in registration order. The
built-in ones: the paper's (section 4), ``age``, the geodesic error of the map at every
corresponded point, on the source at unit area, and its mean, the AGE (Table 2, the relative
errors and the failed maps are made from it); and ``symmetry``, where the dataset has a mirrored
ground truth (the left/right mirror of each corresponded point, as the ``.sym.vts`` files of
FAUST_r and TOSCA_r give it): ``age_sym``, the AGE against the mirrored ground truth,
``age_up_to_sym`` = ``min(age, age_sym)``, the AGE up to the shape's symmetry as the literature
reports it, and ``mirrored``, whether the map is nearer the mirror image (``age_sym < age``);
``coverage``, the share of the target's ground-truth points (its vertices for a map, its ``.vts``
rows on it) that have a counterpart on the source (1 but for partial shapes, whose AGE is the mean
over the points with a counterpart only).
Without a mirrored ground truth it reports nothing, so its cells of ``pairs.csv`` are empty, as
``age``'s are without a ground truth (NaN would print as a number, and a mean over a dataset
would turn NaN). A metric of your own: ``compute(ctx, **params) -> (arrays, values)`` for a
:class:`PairContext`.
"""

from dataclasses import dataclass, field

from ..defaults import DEFAULTS
from ..registry import Metric, register
from . import metrics


@dataclass
class PairContext:
    """What a pair metric reads: the source and target (:class:`~pcgau.geometry.shape.Shape`),
    the map ``p2p`` (one source vertex per target vertex), the ground truth ``corr``
    (:class:`~pcgau.geometry.correspondence.Correspondence`), the evaluation geodesics ``D``
    of the source (n_M, n_M) or None (then the distances needed are searched, with the backend
    ``geodesics``: edges, heat or exact) and the mirrored ground truth ``sym`` (a
    Correspondence, :func:`pcgau.geometry.correspondence.mirrored`) or None."""

    M: object
    N: object
    p2p: object
    corr: object
    D: object = None
    geodesics: str = DEFAULTS["evaluation_geodesics"]
    sym: object = None
    _errors: dict = field(default_factory=dict, repr=False, compare=False)

    def errors(self, mirrored=False):
        """``(errors, age)`` of the map against the ground truth (or the mirrored one), computed
        once for every metric that reads them."""
        corr = self.sym if mirrored else self.corr
        if mirrored not in self._errors:
            self._errors[mirrored] = ground_truth_errors(self.M, self.p2p, corr, self.D, self.geodesics)
        return self._errors[mirrored]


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


def ground_truth_errors(M, p2p, corr, D_M=None, geodesics=DEFAULTS["evaluation_geodesics"]):
    """The geodesic error of ``p2p`` at every corresponded point, on M at unit area, and their
    mean, the AGE: ``(errors, age)`` (:func:`pcgau.pipeline.evaluate`, and the ``age`` metric).
    ``D_M``: M's evaluation geodesics (n, n), or None to compute the distances needed with
    the backend ``geodesics`` (edges, heat, exact)."""
    err = metrics.geodesic_errors(p2p, corr.corr_M, corr.corr_N, D_M, M.V, M.F, geodesics)
    return err, metrics.age(err)


def up_to_symmetry(age, age_sym):
    """The values of the ``symmetry`` metric from a map's AGE against the ground truth and
    against the mirrored one: ``{"age_sym", "age_up_to_sym": min(age, age_sym), "mirrored":
    age_sym < age}`` (:func:`pcgau.pipeline.evaluate` with ``sym``, ``pcgau match --symmetry``)."""
    return {"age_sym": float(age_sym), "age_up_to_sym": float(min(age, age_sym)), "mirrored": bool(age_sym < age)}


def _age(ctx):
    err, age = ctx.errors()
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


def _symmetry(ctx):
    if ctx.sym is None:
        return {}, {}
    err, age_sym = ctx.errors(mirrored=True)
    arrays = {"error_sym": err, "corr_M_sym": ctx.sym.corr_M, "corr_N_sym": ctx.sym.corr_N}
    return arrays, up_to_symmetry(ctx.errors()[1], age_sym)


register(
    Metric(
        "symmetry",
        _symmetry,
        ("age_sym", "age_up_to_sym", "mirrored"),
        "age_sym is the AGE against the mirrored ground truth (the key symmetry), age_up_to_sym = min(age, age_sym) "
        "the AGE up to the shape's left/right symmetry (as the literature reports it), mirrored: age_sym < age "
        "(the map is nearer the mirror image); empty without a mirrored ground truth",
        scope="pair",
    )
)


def _coverage(ctx):
    return {}, {"coverage": ctx.corr.coverage}


register(
    Metric(
        "coverage",
        _coverage,
        ("coverage",),
        "coverage is the share of the target's ground-truth points with a counterpart on the source (1 but for "
        "partial shapes, whose AGE averages over those points only)",
        scope="pair",
    )
)
