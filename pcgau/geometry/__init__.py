"""Meshes and what the method needs of them: files (:mod:`.load`, :mod:`.meshfile`), checks and
components (:mod:`.mesh`), mass, stiffness and LB eigenpairs (:mod:`.laplacian`), edge-graph
geodesics (:mod:`.geodesics`), farthest point sampling (:mod:`.sampling`), the unit-area
:class:`~.shape.Shape` (:mod:`.shape`) and the ground-truth formats (:mod:`.correspondence`).
"""
