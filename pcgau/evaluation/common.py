"""What the tables and the relative errors share: picking columns, sorting rows, the bases'
order (the reference last) and their registry entries."""

import math

from .. import registry


def pick(record, columns):
    return {c: record.get(c) for c in columns}


def mean(values):
    values = [v for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))]
    return sum(values) / len(values) if values else None


def sort_key(row, columns):
    return tuple((v is None, str(type(v)), v if v is not None else 0) for v in (row.get(c) for c in columns))


def basis_spec(name):
    return registry.basis(name) if name in registry.basis_names() else None


def bases_of(rows, reference=None):
    """The basis names of ``rows`` in registry order (unknown names after them), the
    reference (default :data:`~pcgau.registry.DEFAULTS` ``reference``) last when present."""
    reference = reference or registry.DEFAULTS["reference"]
    found = {r["basis"] for r in rows}
    order = [b for b in registry.basis_names() if b in found] + sorted(found - set(registry.basis_names()))
    return [b for b in order if b != reference] + ([reference] if reference in found else [])


def param_names(bases):
    """The parameter names of ``bases`` (the workflow's grid parameters), each once, in order."""
    out = []
    for b in bases:
        spec = basis_spec(b)
        out += [p.name for p in (spec.grid_params if spec else ()) if p.name not in out]
    return out


def aged(rows):
    return [r for r in rows if r.get("age") is not None and not math.isnan(r["age"])]
