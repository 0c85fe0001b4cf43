"""The metrics of a basis on one shape, each a registry entry (:class:`pcgau.registry.Metric`).

The workflow's ``shape_metrics`` job computes every registered shape metric for one shape and
basis at every k of the run (:func:`compute_all`), stores their arrays in one artifact per k and
their values as its parameters; ``shapes.csv`` has one column per value, in registration order,
and Table 1 averages the ``table1`` columns per dataset. The built-in metrics are the paper's:

- ``locality``: Dis, EGDC (s nearest embeddings) and MGD (t nearest) per vertex (section 3.3);
- ``orthonormality``: ``max |Phi^T A Phi - I|`` (section 3.2);
- ``approximation``: the relative error of projecting test functions (coordinates, geodesic
  distance functions, geodesic-ball indicators) on the basis;
- ``dirichlet``: the Dirichlet energy of each atom, its frequency (Figure 4).

A metric of your own is one function and one :func:`pcgau.registry.register` call (see
CONTRIBUTING.md): ``compute(ctx, ks, **params) -> [(arrays, values) per k]``.
"""

from dataclasses import dataclass, field

import numpy as np

from ..defaults import DEFAULTS
from ..params import Param, positive_int
from ..registry import Metric, register
from . import metrics


@dataclass
class ShapeContext:
    """What a shape metric reads: the shape (:class:`~pcgau.geometry.shape.Shape`), the basis's
    atoms ``(n, >= max k)``, and the evaluation geodesics ``D`` (n, n) or None (then bounded
    searches find the distances needed); ``cache`` holds work shared by metrics."""

    shape: object
    atoms: np.ndarray
    D: object = None
    cache: dict = field(default_factory=dict)

    def test_functions(self):
        if "funcs" not in self.cache:
            self.cache["funcs"] = metrics.test_functions(self.shape.V, self.shape.F)
        return self.cache["funcs"]


def compute_all(ctx, ks, values=None):
    """Every registered shape metric at each k of ``ks``: ``[(arrays, values) per k]``, the
    arrays and values of all metrics merged. ``values``: ``{metric: {param: value}}`` (default
    the metrics' defaults)."""
    from .. import registry

    out = [({}, {}) for _ in ks]
    for m in registry.metrics("shape"):
        params = dict(m.defaults, **(values or {}).get(m.name, {}))
        for (arrays, vals), (a, v) in zip(out, m.compute(ctx, ks, **params)):
            arrays.update(a)
            vals.update(v)
    return out


def _locality(ctx, ks, s=DEFAULTS["s"], t=DEFAULTS["t"]):
    # without the stored matrix, bounded searches find the distances the metrics need, exactly
    shape = ctx.shape
    per_k = metrics.embedding_metrics_sizes(ctx.atoms, ks, ctx.D, s=s, t=t, mesh=(shape.V, shape.F))
    return [(emb, {m: float(np.mean(v)) for m, v in emb.items()}) for emb in per_k]


def _orthonormality(ctx, ks):
    return [({}, {"orthonormality": metrics.orthonormality_error(ctx.atoms[:, :k], ctx.shape.mass)}) for k in ks]


def _approximation(ctx, ks):
    out = []
    for k in ks:
        approx = metrics.approximation_error(ctx.atoms[:, :k], ctx.shape.mass, ctx.test_functions())
        out.append(({"approximation": approx}, {"approximation_error": float(np.mean(approx))}))
    return out


def _dirichlet(ctx, ks):
    out = []
    for k in ks:
        energy = metrics.dirichlet_energy(ctx.atoms[:, :k], ctx.shape.stiffness, ctx.shape.mass)
        out.append(({"dirichlet": energy}, {"dirichlet_mean": float(np.mean(energy))}))
    return out


register(
    Metric(
        "locality",
        _locality,
        ("egdc", "mgd", "dis"),
        "Means over vertices of EGDC, MGD and Dis",
        params=(
            Param(
                "s",
                DEFAULTS["s"],
                "EGDC: the nearest embeddings correlated, >= 2",
                ("metrics", "s"),
                check=lambda v: None if v >= 2 else f"must be at least 2, got {v}",
            ),
            Param("t", DEFAULTS["t"], "MGD: the nearest embeddings averaged", ("metrics", "t"), check=positive_int),
        ),
        table1=("egdc", "mgd", "dis"),
    )
)
register(Metric("orthonormality", _orthonormality, ("orthonormality",), "max |Phi^T A Phi - I|"))
register(
    Metric(
        "approximation",
        _approximation,
        ("approximation_error",),
        "mean relative approximation error of the test functions",
    )
)
register(Metric("dirichlet", _dirichlet, ("dirichlet_mean",), "mean Dirichlet energy of the atoms"))
