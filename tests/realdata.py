"""Cached computations on the real meshes, shared by the real-data tests of one session.

Everything is computed once per shape with the paper's parameters (unit area, q=1000,
sigma=0.05, normalized Gaussians along the edges, k=60; 200 LB eigenpairs for the NO17 descriptors).
"""

import functools

import numpy as np

from pcgau import pipeline
from pcgau.geometry import geodesics
from pcgau.geometry.shape import load_shape

K, Q, SIGMA = 60, 1000, 0.05
GEODESICS = "edges"  # the paper's (pcgau.defaults.BASIS_PRESETS["paper"]; the library's default is heat)
FAUST = ("tr_reg_000", "tr_reg_007", "tr_reg_020", "tr_reg_023")
FAUST_LANDMARKS = np.array([500, 1500, 2500, 3500, 4500, 5500])
_ROOT = {}


def set_root(path):
    _ROOT["data"] = path


@functools.cache
def shape(rel):
    """A :class:`pcgau.geometry.shape.Shape` from a path relative to the data folder."""
    return load_shape(_ROOT["data"] / rel)


@functools.cache
def pcgau_basis(rel, k=K, q=Q, sigma=SIGMA):
    return pipeline.basis(shape(rel), "pcgau", k=k, q=q, sigma=sigma, geodesics=GEODESICS)


def lb_basis(rel, k=K):
    return shape(rel).lb(k)[1]


@functools.lru_cache(maxsize=2)
def geodesic_matrix(rel):
    """Full float32 (n, n) edge-graph geodesic matrix (at most two kept in memory)."""
    s = shape(rel)
    return geodesics.geodesic_matrix(s.V, s.F)


def age_identity(rel, p2p):
    """AGE of a map N -> M whose ground truth is the identity, on M = ``rel``; exact
    distances computed only where needed (no n x n matrix)."""
    M = shape(rel)
    idx = np.arange(M.n)
    return float(np.mean(geodesics.geodesic_pairs(M.V, M.F, np.asarray(p2p)[idx], idx)))
