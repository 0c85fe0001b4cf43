"""What of a target's atoms the source's atoms cannot carry through the ground truth.

For a pair M -> N with ground truth and a basis on each shape, N's first ``r`` atoms are projected,
in N's mass inner product over the points of N that have a counterpart, onto M's ``k`` atoms
pulled back through the ground truth (``Phi_M[corr_M]`` on ``corr_N``). The projection's
coefficients are a functional map; its residual is what no functional map of that size can
express, whichever method estimates it. ``r`` is ``k`` times the area ratio of N to M, at most
``k``: the rank of a partial functional map's slanted diagonal (Rodola et al. 2017), so a part is
not asked for frequencies that its whole's first ``k`` atoms do not reach.

Where the residual lies on N tells how a cut changes a basis: its share by distance to N's
boundary (:func:`banded`, with :func:`pcgau.geometry.geodesics.boundary_distance`).
"""

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

BANDS = (0.0, 0.02, 0.05, 0.1, 0.2, np.inf)
"""Bands of distance to the boundary (at the shapes' scale: unit area, or the whole's for a part)."""


@dataclass(frozen=True)
class Residuals:
    """One pair's residuals (:func:`atom_residuals`).

    per_atom : (r,) relative residual of each of N's first r atoms, ``||res_j||_A / ||phi_j||_A``
    points : (R,) the vertices of N with a counterpart (each once)
    residual, norm : (R,) at each of those vertices, the squared residual and squared value summed
        over the r atoms
    weight : (R,) their masses
    """

    per_atom: np.ndarray
    points: np.ndarray
    residual: np.ndarray
    norm: np.ndarray
    weight: np.ndarray


def slanted_rank(k, area_M, area_N):
    """``r = round(k * area_N / area_M)``, between 1 and ``k``."""
    return int(min(k, max(1, round(k * area_N / area_M))))


def atom_residuals(Phi_M, Phi_N, corr_M, corr_N, mass_N, r=None):
    """:class:`Residuals` of N's first ``r`` atoms (default: all of ``Phi_N``'s) against the span
    of ``Phi_M`` through the ground-truth pairs (``M[corr_M[i]] ~ N[corr_N[i]]``; where a vertex
    of N has several counterparts, its first is used). ``mass_N``: N's lumped masses, (n_N,) or
    its diagonal mass matrix."""
    corr_M, corr_N = np.asarray(corr_M), np.asarray(corr_N)
    points, first = np.unique(corr_N, return_index=True)
    r = Phi_N.shape[1] if r is None else r
    X, Y = Phi_M[corr_M[first]], Phi_N[points, :r]
    w = np.asarray(mass_N.diagonal() if sp.issparse(mass_N) else mass_N, float)[points]
    sw = np.sqrt(w)[:, None]
    coef, *_ = np.linalg.lstsq(sw * X, sw * Y, rcond=None)
    R = Y - X @ coef
    per_atom = np.sqrt((w[:, None] * R**2).sum(0) / (w[:, None] * Y**2).sum(0))
    return Residuals(per_atom, points, (R**2).sum(1), (Y**2).sum(1), w)


def pair_residuals(M, N, Phi_M, Phi_N, corr_M, corr_N, k):
    """:func:`atom_residuals` of a pair of shapes ``M``, ``N`` (their first ``k`` atoms) at the
    pair's :func:`slanted_rank`: as many of N's atoms as N's share of M's area can carry."""
    r = slanted_rank(k, M.mass.sum(), N.mass.sum())
    return atom_residuals(Phi_M[:, :k], Phi_N[:, :k], corr_M, corr_N, N.mass, r)


def banded(distance, residuals, bands=BANDS):
    """Relative residual per band of distance to the boundary over one or several pairs:
    ``sqrt(sum of A * residual / sum of A * norm)`` over the points in the band, (bands - 1,) with
    NaN where no point falls; ``distance[i]``: (n_N,) distances on pair i's target,
    ``residuals[i]``: its :class:`Residuals`."""
    num, den = np.zeros(len(bands) - 1), np.zeros(len(bands) - 1)
    for d, res in zip(distance, residuals):
        idx = np.digitize(np.asarray(d)[res.points], bands) - 1
        num += np.bincount(idx, res.weight * res.residual, minlength=len(num))[: len(num)]
        den += np.bincount(idx, res.weight * res.norm, minlength=len(den))[: len(den)]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 0, np.sqrt(num / np.where(den > 0, den, 1)), np.nan)
