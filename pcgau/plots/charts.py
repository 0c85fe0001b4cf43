"""Charts of one quantity per basis or per stage: the Dirichlet energy of the atoms (Figure 4),
the atoms at a cut and the time per stage of a workflow run."""

import numpy as np

from .common import _save, label_colors, plt


def plot_dirichlet(energies, path, title="Dirichlet energy (frequency) of the atoms", colors=None, dpi=None):
    """Figure 4: Dirichlet energy per atom (dict label -> (k,) energies), one line per basis in
    the dict's order, coloured by :func:`label_colors` (``colors``: dict label -> colour, e.g.
    from the workflow's figure parameters). Returns the Figure."""
    fig, ax = plt.subplots(figsize=(6, 3.6))
    col = label_colors(energies, colors)
    for label, e in energies.items():
        ax.plot(np.arange(len(e)), e, "o-", ms=2.5, lw=1, label=label, color=col[label])
    ax.set_xlabel("atom index (0 is the first)")
    ax.set_ylabel("Dirichlet energy $\\phi^T S \\phi \\,/\\, \\phi^T A \\phi$\n(unit-area mesh)")
    ax.set_yscale("symlog", linthresh=1.0)
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, path, dpi)


def plot_cut(per_atom, bands, edges, path, title, colors=None, dpi=None):
    """Atoms at a cut (:mod:`pcgau.figures.cut`): left, the relative residual of each target atom
    (dict label -> (r,)); right, the residual per band of distance to the boundary (dict label ->
    (len(edges) - 1,)), or a note when no target has a boundary. Returns the Figure."""
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.6))
    col = label_colors(list(per_atom) + list(bands), colors)
    for label, values in per_atom.items():
        left.plot(np.arange(len(values)), values, "o-", ms=2.5, lw=1, label=label, color=col[label])
    left.set_xlabel("target atom (0 is the first)")
    left.set_ylabel("residual $\\|\\phi - \\Pi\\phi\\|_A / \\|\\phi\\|_A$")
    names = [f"{a:g}-{b:g}" for a, b in zip(edges[:-1], edges[1:])]
    for i, (label, values) in enumerate(bands.items()):
        x = np.arange(len(names)) + (i - (len(bands) - 1) / 2) * 0.8 / max(len(bands), 1)
        right.bar(x, values, width=0.8 / max(len(bands), 1), label=label, color=col[label])
    right.set_xticks(np.arange(len(names)), names)
    right.set_xlim(-0.6, len(names) - 0.4)
    right.set_xlabel("distance to the target's boundary (along the edges)")
    right.set_ylabel("residual of the target's atoms")
    if not bands:
        right.text(
            0.5,
            0.5,
            "no target has a boundary" if per_atom else "no ground truth",
            ha="center",
            transform=right.transAxes,
        )
    for ax in (left, right):
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, path, dpi)


def plot_times(rows, path, dpi=None):
    """Time per stage: total wall-clock seconds of each rule's jobs, with their count and median.

    ``rows``: one dict per rule with ``rule``, ``jobs``, ``total_s`` and ``median_s``, as
    :func:`pcgau.tablefiles.benchmark_rows` makes them from the rules' benchmark files (the
    workflow's ``results/tables/benchmarks.csv``). Returns the Figure.
    """
    rows = sorted(rows, key=lambda r: (float(r["total_s"]), r["rule"]))
    rules = [r["rule"] for r in rows]
    tot = [float(r["total_s"]) for r in rows]
    fig, ax = plt.subplots(figsize=(7, 0.35 * max(len(rules), 3) + 1.2))
    ax.barh(rules, tot, color="tab:gray")
    for i, r in enumerate(rows):
        n = int(r["jobs"])
        ax.text(
            tot[i],
            i,
            f"  {tot[i]:.1f} s, {n} job{'s' if n > 1 else ''}, median {float(r['median_s']):.2f} s",
            va="center",
            fontsize=7,
        )
    ax.set_xlabel("total wall-clock seconds (sum over the rule's jobs)")
    ax.set_xlim(0, 1.6 * max(tot) if tot else 1)
    ax.set_title("Time per stage (this run's jobs, from their benchmark files)", fontsize=10)
    fig.tight_layout()
    return _save(fig, path, dpi)
