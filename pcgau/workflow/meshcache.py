"""What loading each user mesh gave, cached between runs of the workflow.

The plan loads every user mesh once when the workflow starts (so that a mesh that fails stops
the run before any job); :class:`MeshCache` keeps the verdict in a JSON file (the Snakefile's
``.snakemake/pcgau/meshes.json``), keyed by the mesh's path, size and modification time, so
that the next start does not load it again. A mesh whose other components are stray pieces
(:func:`pcgau.geometry.mesh.keep_body`) is accepted: its verdict holds the warning saying what was
dropped, the vertices used and the file's ids of the dropped ones (checked against the landmarks).
"""

import json
import os

from ..errors import InputError

MESH_CHECKS = 7  # version of the mesh checks: a cached verdict from other checks is not reused


class MeshCache:
    """What loading each mesh gave (its vertex count, a digest of its faces, the text of its
    :class:`~pcgau.errors.MeshWarning`, the vertices dropped with stray pieces, or the one-line
    message of its error), keyed by
    path, size, modification time and :data:`MESH_CHECKS`. ``warnings`` maps each mesh
    accepted with a warning, from the file or the cache, to that warning's text; ``notes`` each
    mesh file read as a point cloud to its note (:func:`pcgau.geometry.load.faceless_note`)."""

    def __init__(self, path):
        self.path = os.fspath(path) if path else None
        self.data = {}
        self.dirty = False
        self.warnings = {}
        self.notes = {}
        if path and os.path.isfile(path):
            try:
                with open(path) as fh:
                    self.data = json.load(fh)
            except (OSError, ValueError):
                self.data = {}

    def vertex_count(self, mesh):
        """The vertex count of the mesh's file (loaded once, then from the cache)."""
        return self._record(mesh)["n"]

    def used_count(self, mesh):
        """The vertices the method uses: the file's, but those dropped with stray pieces."""
        rec = self._record(mesh)
        return rec["n"] - len(rec.get("dropped", ()))

    def dropped(self, mesh):
        """The file's ids of the vertices dropped with stray pieces (a list, empty for most meshes)."""
        return self._record(mesh).get("dropped", [])

    def _record(self, mesh):
        st = os.stat(mesh)
        key = os.path.abspath(mesh)
        rec = self.data.get(key)
        if not rec or (rec.get("size"), rec.get("mtime_ns"), rec.get("checks")) != (
            st.st_size,
            st.st_mtime_ns,
            MESH_CHECKS,
        ):
            rec = self.data[key] = self._load(mesh, {"size": st.st_size, "mtime_ns": st.st_mtime_ns})
            self.dirty = True
        if "error" in rec:
            raise InputError(mesh, rec["error"])
        if rec.get("warning"):
            self.warnings[mesh] = rec["warning"]
        if rec.get("note"):
            self.notes[mesh] = rec["note"]
        return rec

    @staticmethod
    def _load(mesh, rec):
        """The verdict of loading ``mesh`` as the shape job will (:func:`~pcgau.geometry.shape.load_shape`)."""
        import numpy as np

        from ..geometry.load import faceless_note, load_mesh
        from ..geometry.mesh import connectivity_digest, keep_body, validate_mesh

        rec = dict(rec, checks=MESH_CHECKS)
        try:
            V, F = load_mesh(mesh, check=False)  # InputError names the file and the problem
            warning = validate_mesh(V, F, mesh, warn=False)  # the plan prints it (make_plan)
            _, _, kept, note = keep_body(V, F, mesh)
        except InputError as exc:
            return dict(rec, error=exc.problem)
        rec.update(n=int(V.shape[0]), faces=connectivity_digest(F))
        warning = "; ".join(w for w in (warning, note) if w)
        if warning:
            rec["warning"] = warning
        if faceless_note(mesh, F):
            rec["note"] = faceless_note(mesh, F)
        if kept is not None:
            rec["dropped"] = np.setdiff1d(np.arange(V.shape[0]), kept).tolist()
        return rec

    def faces(self, mesh):
        """The mesh's :func:`connectivity_digest`, after :meth:`vertex_count` has loaded it
        (or found it in the cache)."""
        self.vertex_count(mesh)
        return self.data[os.path.abspath(mesh)]["faces"]

    def shared_triangles(self, a, b):
        """:func:`pcgau.geometry.mesh.shared_triangles` of two meshes' faces (loaded once, then cached
        with both files' size and modification time)."""
        stamp = [(os.stat(m).st_size, os.stat(m).st_mtime_ns) for m in (a, b)]
        key = f"{os.path.abspath(a)}\n{os.path.abspath(b)}"
        rec = self.data.get(key)
        if rec and rec.get("stamp") == [list(x) for x in stamp] and rec.get("checks") == MESH_CHECKS:
            return rec["shared"]
        from ..geometry.load import load_mesh
        from ..geometry.mesh import shared_triangles

        shared = shared_triangles(load_mesh(a, check=False)[1], load_mesh(b, check=False)[1])
        self.data[key] = {"stamp": [list(x) for x in stamp], "checks": MESH_CHECKS, "shared": shared}
        self.dirty = True
        return shared

    def save(self):
        if not (self.path and self.dirty):
            return
        try:
            os.makedirs(os.path.dirname(os.path.abspath(self.path)), exist_ok=True)
            tmp = self.path + ".tmp"
            with open(tmp, "w") as fh:
                json.dump(self.data, fh)
            os.replace(tmp, self.path)
        except OSError:
            pass
