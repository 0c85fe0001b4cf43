"""Bridges to other functional-map libraries; each module imports its library only when used.

- :mod:`pcgau.interop.pyfm`: a pyFM ``TriMesh`` that carries a pcgau basis (PC-GAU by default),
  for pyFM's ``FunctionalMapping`` (fit, ZoomOut, ICP, point-wise maps).
"""
