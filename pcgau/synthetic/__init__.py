"""The default dataset: a synthetic quadruped in several poses, with exact ground truth.

The shape is the kind of mesh where the Laplace-Beltrami basis is weak (the paper's point):
a massive core (an ellipsoidal torso) with long thin extremities (four legs, a tail, and a
neck carrying a small head). It is the zero level set of a smooth union of an ellipsoid and
round cones, meshed once by marching tetrahedra and made isotropic by pymeshlab's explicit
remeshing. That mesh is the *template*.

Poses bend the limbs at their joints (hip and knee, two tail joints, one neck joint) with a
bend that keeps every limb's centre line at its length, after a slight smooth warp of the
whole body (soft-tissue variation, about 1% of edge length), so geodesics are nearly
preserved; the poses share the template's connectivity, so the ground truth is the identity
on vertex ids. Remeshed shapes are further poses of the same body, posed on the fine
marching-tetrahedra surface and remeshed to another vertex count: their own connectivity,
with the nearest vertex to each posed template vertex as ground truth.

Every shape is written as ``NAME.off`` with ``NAME.vts`` beside it (the data README's
``vts`` format): row r of every ``.vts`` is template vertex r (1-based vertex id of that
shape), so every pair of shapes has ground truth. Everything is deterministic in ``seed``::

    from pcgau.synthetic import write_dataset
    names = write_dataset("data/synthetic", seed=0)   # pose0..pose3, remesh0

The package, one module per step:

- :mod:`.body`: the proportions (:func:`make_body`) and the implicit surface;
- :mod:`.meshing`: marching tetrahedra, remeshing to a vertex count, subdivision;
- :mod:`.poses`: skinning, bends, the soft warp and the draw of a pose;
- :mod:`.dataset`: the template, the dataset in memory and its files.

Their public names are all importable from ``pcgau.synthetic``.
"""

from .body import (
    BLEND,
    Body,
    Limb,
    body_box,
    body_field,
    ellipsoid_field,
    make_body,
    primitive_fields,
    round_cone_field,
    smooth_min,
)
from .dataset import (
    DEFAULT_RESOLUTION,
    MIN_RESOLUTION,
    REMESH_RATIOS,
    make_dataset,
    make_template,
    nearest_vertices,
    off_text,
    write_dataset,
    write_off,
    write_vts,
)
from .meshing import (
    MIN_ANGLE,
    SURFACE_TOLERANCE,
    decimate,
    edge_length_for,
    grid_spacing,
    implicit_mesh,
    marching_tetrahedra,
    min_angles,
    remesh,
    remesh_to_count,
    subdivide,
)
from .poses import (
    CLEARANCE,
    WARP_AMPLITUDE,
    WARP_SCALE,
    apply_pose,
    bend,
    clearance,
    deform,
    draw_pose,
    make_pose,
    pose_angles,
    rig,
    soft_warp,
)

__all__ = [
    "BLEND",
    "Body",
    "Limb",
    "body_box",
    "body_field",
    "ellipsoid_field",
    "make_body",
    "primitive_fields",
    "round_cone_field",
    "smooth_min",
    "DEFAULT_RESOLUTION",
    "MIN_RESOLUTION",
    "REMESH_RATIOS",
    "make_dataset",
    "make_template",
    "nearest_vertices",
    "off_text",
    "write_dataset",
    "write_off",
    "write_vts",
    "MIN_ANGLE",
    "SURFACE_TOLERANCE",
    "decimate",
    "edge_length_for",
    "grid_spacing",
    "implicit_mesh",
    "marching_tetrahedra",
    "min_angles",
    "remesh",
    "remesh_to_count",
    "subdivide",
    "CLEARANCE",
    "WARP_AMPLITUDE",
    "WARP_SCALE",
    "apply_pose",
    "bend",
    "clearance",
    "deform",
    "draw_pose",
    "make_pose",
    "pose_angles",
    "rig",
    "soft_warp",
]
