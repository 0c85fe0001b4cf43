"""What loading each user mesh gave, cached between runs of the workflow.

The plan loads every user mesh once when the workflow starts (so that a mesh that fails stops
the run before any job); :class:`MeshCache` keeps the verdict in a JSON file (the Snakefile's
``.snakemake/pcgau/meshes.json``), keyed by the mesh's path, size and modification time, so
that the next start does not load it again.
"""

import json
import os

from ..errors import InputError

MESH_CHECKS = 3  # version of the mesh checks: a cached verdict from other checks is not reused


class MeshCache:
    """What loading each mesh gave (its vertex count and the text of its
    :class:`~pcgau.errors.MeshWarning`, or the one-line message of its error), keyed by
    path, size, modification time and :data:`MESH_CHECKS`. ``warnings`` maps each mesh
    accepted with a warning, from the file or the cache, to that warning's text."""

    def __init__(self, path):
        self.path = os.fspath(path) if path else None
        self.data = {}
        self.dirty = False
        self.warnings = {}
        if path and os.path.isfile(path):
            try:
                with open(path) as fh:
                    self.data = json.load(fh)
            except (OSError, ValueError):
                self.data = {}

    def vertex_count(self, mesh):
        st = os.stat(mesh)
        key = os.path.abspath(mesh)
        rec = self.data.get(key)
        if rec and (rec.get("size"), rec.get("mtime_ns"), rec.get("checks")) == (st.st_size, st.st_mtime_ns, MESH_CHECKS):
            if "error" in rec:
                raise InputError(mesh, rec["error"])
            if rec.get("warning"):
                self.warnings[mesh] = rec["warning"]
            return rec["n"]
        from ..mesh import check_connected, load_mesh, validate_mesh

        rec = {"size": st.st_size, "mtime_ns": st.st_mtime_ns, "checks": MESH_CHECKS}
        try:
            V, F = load_mesh(mesh, check=False)  # InputError names the file and the problem
            warning = validate_mesh(V, F, mesh, warn=False)  # the plan prints it (make_plan)
            check_connected(V, F, mesh)
        except InputError as exc:
            self.data[key] = dict(rec, error=exc.problem)
            self.dirty = True
            raise InputError(mesh, exc.problem) from None
        self.data[key] = dict(rec, n=int(V.shape[0]), **({"warning": warning} if warning else {}))
        self.dirty = True
        if warning:
            self.warnings[mesh] = warning
        return int(V.shape[0])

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
