"""Sweep figures: the mean AGE against one swept parameter (of a basis, or k), and the
selection of the pairs table's rows that such a figure draws (:func:`sweep_rows`)."""

import math

import numpy as np

from .common import _save, basis_colors, basis_label, plt


def same_value(value, reference):
    """Whether a table cell equals a reference parameter value: floats within a relative
    tolerance of 1e-9, bools as bools (``1`` is ``True``), anything else with ``==``; None
    (an empty cell) equals only None."""
    if value is None or reference is None:
        return value is None and reference is None
    if isinstance(reference, bool) or isinstance(value, bool):
        return isinstance(value, (bool, int)) and isinstance(reference, (bool, int)) and bool(value) == bool(reference)
    if isinstance(reference, (int, float)) and isinstance(value, (int, float)):
        return math.isclose(float(value), float(reference), rel_tol=1e-9, abs_tol=0.0)
    return value == reference


def _at(row, params):
    """Whether ``row`` has every parameter of ``params`` at its value (:func:`same_value`)."""
    return all(same_value(row.get(name), value) for name, value in params.items())


def sweep_rows(rows, sweep):
    """The pair rows a sweep figure draws (in their order).

    ``sweep``: ``{"basis": name or None, "param": name, "reference": {basis: {param: value}},
    "k": k}`` (``reference``: every basis's first setting; ``k``: the first k). For a sweep of
    a basis's parameter: that basis's rows with its other parameters at their reference and k
    at the reference k (any value of the swept one), and every other basis's rows at its
    reference setting and the reference k. For k (``basis`` None): every basis's rows at its
    reference setting, any k. Rows of a basis that ``reference`` does not name are left out.
    """
    swept, param, reference = sweep.get("basis"), sweep["param"], sweep["reference"]
    out = []
    for r in rows:
        b = r.get("basis")
        if b not in reference:
            continue
        fixed = {n: v for n, v in reference[b].items() if not (b == swept and n == param)}
        if swept is not None or param != "k":
            fixed["k"] = sweep["k"]
        if _at(r, fixed) and (b != swept or r.get(param) is not None):
            out.append(r)
    return out


# marker and line style of each (dataset, method) line; dash pattern of each horizontal line
_GROUP_MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*")
_GROUP_LINES = ("-", "--", "-.", ":")
_GROUP_DASHES = ((0, (5, 2)), (0, (2, 2)), (0, (6, 2, 1, 2)), (0, (8, 3)), (0, (3, 1, 1, 1, 1, 1)))


def plot_sweep(rows, sweep, path, dpi=None):
    """AGE against one swept parameter: the mean over the pairs, one line per basis, dataset and
    method; colour: the basis's (:func:`basis_colors`), marker and line style: the dataset and
    method.

    ``rows``: :func:`sweep_rows` of the pairs table (rows without an AGE are left out);
    ``sweep``: as for :func:`sweep_rows`. In a sweep of a basis's parameter, every other basis,
    which does not depend on it, is a dashed horizontal line at its mean (at its reference
    setting and the reference k). Bases are drawn in the order of ``sweep["reference"]``.
    Returns the Figure.
    """
    swept, param = sweep.get("basis"), sweep["param"]
    rows = _with_age(rows)
    names = _basis_order(rows, sweep["reference"])
    col = basis_colors(names)
    groups = sorted({(r["dataset"], r["method"]) for r in rows})
    fig, ax = plt.subplots(figsize=(6.8, 4.2))
    xs_all = []
    for b in names:
        for i, (d, m) in enumerate(groups):
            sel = [r for r in rows if r["dataset"] == d and r["method"] == m and r["basis"] == b]
            if not sel:
                continue
            text = f"{d} {m} {basis_label(b)}"
            if swept is not None and b != swept:
                _draw_flat(ax, sel, col[b], i, f"{text} (does not depend on {param})")
            else:
                xs_all += _draw_line(ax, sel, param, col[b], i, text)
    _finish_axes(ax, xs_all, param if swept is None else f"{basis_label(swept)} {param}", bool(groups))
    fig.tight_layout()
    return _save(fig, path, dpi)


def _with_age(rows):
    """The rows with an AGE (neither None nor NaN), in order."""
    return [r for r in rows if r.get("age") is not None and not (isinstance(r["age"], float) and math.isnan(r["age"]))]


def _basis_order(rows, reference):
    """The bases of ``rows``, in the order of ``reference`` (a sweep's ``reference``), then the
    others in the order of the rows."""
    names = [b for b in reference if any(r["basis"] == b for r in rows)]
    names += [b for b in dict.fromkeys(r["basis"] for r in rows) if b not in names]
    return names


def _draw_flat(ax, sel, color, i, label):
    """A basis that does not depend on the swept parameter: a horizontal line at the mean AGE of
    its rows ``sel``, in ``color``, dashed by the (dataset, method) group ``i``."""
    ax.axhline(
        np.mean([r["age"] for r in sel]),
        color=color,
        lw=1.2,
        ls=_GROUP_DASHES[i % len(_GROUP_DASHES)],
        label=label,
    )


def _draw_line(ax, sel, param, color, i, label):
    """The mean AGE of the rows ``sel`` at each value of ``param``, a line in ``color`` with the
    marker and line style of the (dataset, method) group ``i``. Returns the rows' values of
    ``param`` (list, one per row)."""
    xs = sorted({_num(r[param]) for r in sel})
    ys = [np.mean([r["age"] for r in sel if _num(r[param]) == x]) for x in xs]
    ax.plot(
        xs,
        ys,
        color=color,
        marker=_GROUP_MARKERS[i % len(_GROUP_MARKERS)],
        ls=_GROUP_LINES[i % len(_GROUP_LINES)],
        ms=4,
        label=label,
    )
    return [r[param] for r in sel]


def _finish_axes(ax, xs_all, what, any_group):
    """The x ticks (false/true when every swept value ``xs_all`` is a bool), the axis labels
    (``what``: the swept parameter), the grid, the legend (or, with no line, ``any_group``
    False, a line saying so) and the title."""
    if xs_all and all(isinstance(x, bool) for x in xs_all):
        ax.set_xticks([0, 1], ["false", "true"])
    ax.set_xlabel(what)
    ax.set_ylabel("mean AGE (geodesic error, unit-area mesh)")
    ax.grid(alpha=0.3)
    if any_group:
        ax.legend(fontsize=7)
    else:
        ax.text(0.5, 0.5, "no pair with ground truth", ha="center", transform=ax.transAxes)
    ax.set_title(f"Average geodesic error against {what}", fontsize=10)


def _num(v):
    """A parameter value as a float on an axis (a bool as 0 or 1)."""
    return float(v) if not isinstance(v, bool) else float(int(v))
