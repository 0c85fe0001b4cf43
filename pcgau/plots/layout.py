"""The layout of a mesh figure, to the inch: a grid of panels of one size, each with room for its
title, a panel that may take two rows (Figure 1's source), a column of colour bars at the right,
and the figure's title on top. Nothing is left to matplotlib's layout engines, so there is no
gap but the fixed paddings below, and the figure is as large as its panels."""

import textwrap

import matplotlib.ticker
import numpy as np

from .common import plt

PAD = 0.06  # inches around the figure
GAP = 0.06  # inches between rows
TITLE_LINE = 0.15  # inches per line of a panel's title (8 pt)
SUPTITLE_LINE = 0.2  # inches per line of the figure's title (10 pt)
CHAR = 8 * 0.52 / 72  # inches per character at 8 pt (a mean width)
BAR, BAR_GAP, BAR_TICKS = 0.12, 0.1, 0.42  # a colour bar's width, its gap to the panels, its tick labels


def _wrap(text, inches, points=8):
    """``text`` wrapped to lines of ``inches`` at ``points`` pt (a mean character width)."""
    return textwrap.wrap(text, max(8, int(inches / (CHAR * points / 8))), break_on_hyphens=False) if text else []


class MeshGrid:
    """The cells of a figure's panels: ``panels`` placed in rows of ``ncols``, left to right; a
    panel with ``"rows": 2`` also takes the cell below it, which the next panels skip; None
    leaves its cell empty."""

    def __init__(self, panels, ncols):
        self.ncols = ncols
        self.cells = []  # (panel, row, column, rows spanned)
        occupied, i = set(), 0
        for p in panels:
            while divmod(i, ncols) in occupied:
                i += 1
            r, c = divmod(i, ncols)
            span = int(p.get("rows", 1)) if p is not None else 1
            occupied.update((r + k, c) for k in range(span))
            if p is not None:
                self.cells.append((p, r, c, span))
            i += 1
        self.nrows = max((r for r, _ in occupied), default=0) + 1

    def title(self, panel):
        """A panel's title wrapped to its width."""
        return "\n".join(_wrap(panel.get("title"), self.w))

    def figure(self, panel_w, panel_h, title, colorbar):
        """The figure (inches from the panels), with its title; remembers the rows' heights."""
        self.w, self.h = panel_w, panel_h
        lines = [0] * self.nrows
        for p, r, _, _ in self.cells:
            lines[r] = max(lines[r], len(_wrap(p.get("title"), panel_w)))
        self.title_h = [n * TITLE_LINE + (0.04 if n else 0.02) for n in lines]
        self.labels = self._bar_labels(colorbar)
        length = 0.8 * (panel_h if colorbar == "row" else self._top(self.nrows) - self._top(0) - self.title_h[0])
        wrapped = {key: _wrap(label, length) for key, label in self.labels.items()}
        self.bar_w = BAR_GAP + BAR + BAR_TICKS + TITLE_LINE * max(map(len, wrapped.values())) if self.labels else 0.0
        self.bar_text = {key: "\n".join(w) for key, w in wrapped.items()}
        width = 2 * PAD + self.ncols * panel_w + self.bar_w
        head = _wrap(title, width - 2 * PAD, 10)
        self.sup_h = len(head) * SUPTITLE_LINE + (0.06 if head else 0.0)
        self.width, self.height = width, 2 * PAD + self.sup_h + self._top(self.nrows) - GAP
        fig = plt.figure(figsize=(self.width, self.height))
        if head:
            fig.suptitle("\n".join(head), fontsize=10, y=1 - PAD / self.height, va="top")
        return fig

    def _bar_labels(self, colorbar):
        """The label of each colour bar: per row (its first panel with values) or one (key 0)."""
        labels = {}
        for p, r, _, _ in self.cells:
            if colorbar and "values" in p and p.get("colorbar", True):
                labels.setdefault(r if colorbar == "row" else 0, p.get("label", ""))
        return labels

    def _top(self, row):
        """Inches from the top of the panels (below the figure's title) to row ``row``'s title."""
        return sum(self.title_h[i] + self.h + GAP for i in range(row))

    def _box(self, row, span=1):
        """(top, height) in inches from the figure's top of the meshes' area of ``row`` (and the
        ``span - 1`` rows below it)."""
        top = PAD + self.sup_h + self._top(row) + self.title_h[row]
        return top, self.h + sum(GAP + self.title_h[row + k] + self.h for k in range(1, span))

    def _axes_at(self, fig, left, top, width, height):
        W, H = self.width, self.height
        return fig.add_axes([left / W, 1 - (top + height) / H, width / W, height / H])

    def axes(self, fig):
        """``(panel, axes, row)`` of every panel, in order."""
        for p, r, c, span in self.cells:
            top, height = self._box(r, span)
            yield p, self._axes_at(fig, PAD + c * self.w, top, self.w, height), r

    def colorbars(self, fig, mappables, colorbar):
        """One colour bar per key of ``mappables`` (row, or 0 for the figure's): the
        (ScalarMappable, label) of that row, at the right of its meshes, labelled."""
        for key, (sm, _) in mappables.items():
            if colorbar == "row":
                top, height = self._box(key)
            else:
                top, _ = self._box(0)
                height = self._box(self.nrows - 1)[0] + self.h - top
            cax = self._axes_at(fig, PAD + self.ncols * self.w + BAR_GAP, top + 0.1 * height, BAR, 0.8 * height)
            cb = fig.colorbar(sm, cax=cax)
            cb.set_label(self.bar_text.get(key, ""), fontsize=8)
            cb.ax.tick_params(labelsize=7)
            cb.ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(5))
            cb.ax.set_label("colorbar")  # tells the colour bars from the panels (tests)


def grid_geometry(fig):
    """The (rows, columns) of a mesh figure's panels, from their axes' positions (the colour
    bars left out)."""
    boxes = [ax.get_position() for ax in fig.axes if ax.get_label() != "colorbar"]
    return len(np.unique(np.round([b.y1 for b in boxes], 6))), len(np.unique(np.round([b.x0 for b in boxes], 6)))
