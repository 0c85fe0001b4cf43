"""What every figure shares: the Agg backend (no display needed), the bases' labels and colours
looked up in :mod:`pcgau.registry` when a figure is drawn, and the writing of a figure to one
or several files (PNG, PDF, SVG: :func:`_save`)."""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import colors as mcolors  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

from .. import registry  # noqa: E402
from ..defaults import DEFAULTS  # noqa: E402

DPI = DEFAULTS["dpi"]
"""Resolution of the PNG files (and of the meshes, rasterized, in the PDF and SVG files)."""
FORMATS = ("png", "pdf", "svg")
"""The file formats a figure can be written in, by the file's extension."""
# the same figure gives the same bytes: no date in a PDF or SVG, no random ids in an SVG
_METADATA = {"pdf": {"CreationDate": None}, "svg": {"Date": None}, "png": {}}
_DESCRIPTION = {"pdf": "Subject", "svg": "Description", "png": "Description"}  # each format's key for what is drawn
plt.rcParams["svg.hashsalt"] = "pcgau"


def basis_label(name):
    """The registered label of basis ``name``, or the name itself when it is not registered."""
    return registry.basis(name).label if name in registry.basis_names() else name


def _cycle_fill(keys, known):
    """``known`` (key -> colour or None) completed: a key without a colour gets the next colour
    of matplotlib's cycle that no other key has."""
    taken = {mcolors.to_hex(c) for c in known.values() if c is not None}
    cycle = [c for c in plt.rcParams["axes.prop_cycle"].by_key().get("color", []) if mcolors.to_hex(c) not in taken]
    cycle = cycle or ["0.4"]
    out, i = {}, 0
    for key in dict.fromkeys(keys):
        if known.get(key) is not None:
            out[key] = known[key]
        else:
            out[key] = cycle[i % len(cycle)]
            i += 1
    return out


def basis_colors(names):
    """Colour of each basis name (dict, in the given order): the registry's colour, or, for a
    name that is not registered, the next colour of matplotlib's cycle not already used."""
    registered = registry.basis_names()
    return _cycle_fill(names, {n: registry.basis(n).color if n in registered else None for n in names})


def label_colors(labels, colors=None):
    """Colour of each basis label (dict, in the given order): ``colors[label]`` when given, else
    the colour of the registered basis with that label, else matplotlib's cycle."""
    by_label = {b.label: b.color for b in registry.bases()}
    return _cycle_fill(labels, {lb: (colors or {}).get(lb) or by_label.get(lb) for lb in labels})


def _and(labels):
    """``A``, ``A and B``, ``A, B and C``."""
    labels = list(labels)
    return " and ".join(labels) if len(labels) < 3 else ", ".join(labels[:-1]) + " and " + labels[-1]


def figure_format(path):
    """The format of a figure file by its extension (one of :data:`FORMATS`)."""
    ext = os.path.splitext(os.fspath(path))[1].lstrip(".").lower()
    if ext not in FORMATS:
        raise ValueError(
            f"{os.fspath(path)}: a figure is written as {', '.join(FORMATS)} (by the extension), not {ext!r}"
        )
    return ext


def _save(fig, path, dpi=None, tight=True, description=None):
    """Write ``fig`` to ``path``, a file name or a list of them (the same figure in each file's
    format, by its extension: :data:`FORMATS`), at ``dpi`` (default :data:`DPI`), close it and
    return it (its artists stay readable). ``tight``: crop the page to what is drawn (charts);
    False keeps the figure's own layout (the mesh figures, laid out to the inch).
    ``description``: a text stored in each file (PNG ``Description``, PDF ``Subject``, SVG
    ``Description``), what the figure shows."""
    paths = [path] if isinstance(path, (str, os.PathLike)) else list(path)
    formats = [figure_format(p) for p in paths]
    extra = {"bbox_inches": "tight", "pad_inches": 0.04} if tight else {}
    for p, fmt in zip(paths, formats):
        os.makedirs(os.path.dirname(os.path.abspath(p)), exist_ok=True)
        metadata = dict(_METADATA[fmt], **({_DESCRIPTION[fmt]: description} if description else {}))
        fig.savefig(p, format=fmt, dpi=dpi or DPI, metadata=metadata, **extra)
    plt.close(fig)
    return fig


def draw_points(ax, xy, colours):
    """A point cloud as sprites (``scatter``), far points first, each as wide as the spacing of
    ``xy`` (m, 2) spread evenly over its bounding box (a figure fills about a third of its box:
    neighbouring sprites overlap and cover the surface)."""
    box = ax.get_position()
    inches = float(np.min(ax.figure.get_size_inches() * (box.width, box.height)))
    span = float(np.ptp(xy, axis=0).max()) or 1.0
    side = 72.0 * inches * np.sqrt(np.prod(np.ptp(xy, axis=0) + 1e-12) / len(xy)) / span  # points
    ax.scatter(xy[:, 0], xy[:, 1], s=max(side, 0.5) ** 2, c=colours, marker="o", linewidths=0, rasterized=True)


def _shade(P, F):
    n = np.cross(P[F[:, 1]] - P[F[:, 0]], P[F[:, 2]] - P[F[:, 0]])
    n /= np.linalg.norm(n, axis=1, keepdims=True) + 1e-300
    light = np.array([0.3, -0.8, 0.5])
    light /= np.linalg.norm(light)
    return 0.55 + 0.45 * np.abs(n @ light)


def draw_faces(ax, xy, P, F, colours, order):
    """The triangles ``F`` of the projected mesh ``xy`` (n, 2) in the ``order`` given (far ones
    first), each of its RGBA ``colours`` (m, 4) shaded by its normal in the view frame ``P``."""
    colours[:, :3] *= _shade(P, F)[:, None]
    # edges in the face colour hide the hairline seams between antialiased triangles
    fc = colours[order]
    ax.add_collection(PolyCollection(xy[F[order]], facecolors=fc, edgecolors=fc, linewidths=0.15, rasterized=True))
