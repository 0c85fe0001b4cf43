"""The bases of a run: each a grid of :class:`Setting`, read from ``config["bases"]``.

A basis is any name of :mod:`pcgau.registry` (plug-ins too); each of its parameters may be a
value or a list of values, and the grid is their product. A setting's slug names its files
(see :data:`pcgau.workflow.paths.PATHS`).
"""

import itertools
from dataclasses import dataclass

from .. import registry
from ..errors import InputError
from ..params import fmt_number
from .config import ConfigError, as_list, unique


@dataclass(frozen=True)
class Setting:
    """One point of a basis's parameter grid: the basis's name and its ``(param, value)`` pairs."""

    basis: str
    values: tuple = ()

    @property
    def params(self):
        return dict(self.values)

    @property
    def spec(self):
        return registry.basis(self.basis)

    @property
    def slug(self):
        return self.spec.file_slug(self.params)

    def as_dict(self):
        """The parameters as the figures and tables show them (floats at 6 significant digits)."""
        return {k: float(fmt_number(v)) if isinstance(v, float) else v for k, v in self.values}

    def as_job(self):
        """What a job is told of this setting: ``{"basis": name, "params": {param: value}}``, the
        values exactly as the plan holds them."""
        return {"basis": self.basis, "params": self.params}

    def describe(self):
        """The basis's name, label, colour, file slug and parameters (the figures' ``fig["bases"]``)."""
        spec = self.spec
        return {
            "name": self.basis,
            "label": spec.label,
            "color": spec.color,
            "slug": self.slug,
            "params": self.as_dict(),
        }


def basis_grids(config):
    """``config["bases"]`` -> {basis name: [Setting, ...]}: each basis of the run (a name of
    :mod:`pcgau.registry`; ``false`` leaves a basis of the default config out) with the grid of
    its parameters (each a value or a list), the first value of each first."""
    grids = {}
    for name, spec in config.items():
        if spec is False:
            continue
        if name not in registry.basis_names():
            raise ConfigError(
                "bases",
                f"unknown basis {name!r}; the registered bases are {', '.join(registry.basis_names())}"
                f" (a basis of your own: see {registry.PLUGINS_ENV} in README.md)",
            )
        if spec is not None and not isinstance(spec, dict):
            raise ConfigError(
                f"bases.{name}", f"must be a mapping of parameters (or false to leave it out), got {spec!r}"
            )
        grids[name] = _grid(name, spec or {})
    if not grids:
        raise ConfigError("bases", "no basis left to run")
    return grids


def _grid(name, spec):
    """The settings of basis ``name`` from its config mapping ``spec``."""
    b = registry.basis(name)
    params = b.grid_params
    unknown = sorted(set(spec) - {p.name for p in params})
    if unknown:
        takes = ", ".join(p.name for p in params) or "no parameter"
        raise ConfigError(f"bases.{name}", f"unknown parameter {unknown[0]!r}; {b.label} takes {takes}")
    values = [_values(name, p, spec.get(p.name, p.default)) for p in params]
    grid = [Setting(name, tuple(zip([p.name for p in params], combo))) for combo in itertools.product(*values)]
    if len({st.slug for st in grid}) < len(grid):
        raise ConfigError(
            f"bases.{name}", "two settings have the same file name (values equal to 6 significant digits)"
        )
    return grid


def _values(name, param, raw):
    """The values of one parameter of basis ``name``, each checked by its :class:`~pcgau.registry.Param`.

    A list-valued parameter (``sigmas: [0.02, 0.05]``) is one value; a list of lists, a grid."""
    listed = isinstance(param.default, tuple)
    raw = (
        [raw]
        if listed and not (isinstance(raw, (list, tuple)) and raw and isinstance(raw[0], (list, tuple)))
        else as_list(raw)
    )
    if not raw:
        raise ConfigError(f"bases.{name}.{param.name}", "empty list")
    try:
        return unique([param.parse(v, f"config bases.{name}.{param.name}") for v in raw])
    except InputError as exc:
        raise ConfigError(f"bases.{name}.{param.name}", exc.problem) from None
