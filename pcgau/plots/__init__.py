"""The paper's figures with matplotlib (Agg backend: no display needed).

Meshes are drawn as shaded triangle collections coloured per vertex value (or per vertex
RGB), upright (:mod:`.upright`, for ``up="auto"``). Every function takes arrays, writes the
figure to a path or a list of paths (PNG, PDF, SVG by the extension; ``dpi``, default
:data:`DPI`) and returns the (closed) matplotlib Figure;
the data preparation that averages per-vertex values over shapes sharing a template is in
:func:`template_mean` and :func:`template_to_vertices`.

Every figure draws every basis it is given, in the given order. A basis's label and colour are
looked up in :mod:`pcgau.registry` when the figure is drawn (:func:`basis_label`,
:func:`basis_colors`); a name that is not registered is shown as itself, in the next colour of
matplotlib's cycle. The mesh figures take dicts keyed by label::

    plot_atoms(V, F, {"PC-GAU": Phi_pcgau, "LB": Phi_lb}, [1, 2, 3, 5], "atoms.png")

The modules: :mod:`.common` (the backend, the bases' labels and colours, saving),
:mod:`.meshes` (mesh rendering, Figures 1 and 2, metric maps, template averaging),
:mod:`.layout` (the mesh figures' grid, to the inch), :mod:`.upright` (which way is up, from the
evidence of :mod:`.stance`),
:mod:`.charts` (Figure 4, time per stage), :mod:`.sweep` (parameter sweeps),
:mod:`.relative_error` (RE per pair), :mod:`.transfer` (Figure 1 of every method, failed maps
tagged) and :mod:`.view3d` (the interactive 3D view of every pair's
maps, one self-contained HTML page drawn with plotly's WebGL, in the frame of :func:`resolve_view`);
every public name is importable from ``pcgau.plots``.
"""

from .charts import plot_cut, plot_dirichlet, plot_times
from .common import DPI, FORMATS, basis_colors, basis_label, label_colors  # first: it selects the Agg backend
from .layout import grid_geometry
from .meshes import (
    AXES,
    METRIC_LABELS,
    coordinate_colors,
    draw_mesh,
    mesh_figure,
    on_vertices,
    plot_atoms,
    plot_metric_maps,
    plot_transfer,
    project,
    resolve_view,
    robust_range,
    template_mean,
    template_to_vertices,
    view_frame,
)
from .relative_error import plot_relative_errors
from .sweep import plot_sweep, same_value, sweep_rows
from .transfer import plot_transfers
from .upright import upright_axis, view_depth
from .view3d import view3d_data, view3d_html, write_view3d

__all__ = [
    "DPI",
    "FORMATS",
    "basis_colors",
    "basis_label",
    "label_colors",
    "plot_cut",
    "plot_dirichlet",
    "plot_times",
    "grid_geometry",
    "AXES",
    "METRIC_LABELS",
    "coordinate_colors",
    "draw_mesh",
    "mesh_figure",
    "on_vertices",
    "plot_atoms",
    "plot_metric_maps",
    "plot_transfer",
    "project",
    "resolve_view",
    "robust_range",
    "template_mean",
    "template_to_vertices",
    "view_frame",
    "plot_relative_errors",
    "plot_sweep",
    "same_value",
    "sweep_rows",
    "plot_transfers",
    "upright_axis",
    "view_depth",
    "view3d_data",
    "view3d_html",
    "write_view3d",
]
