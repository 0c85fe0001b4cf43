"""The datasets of a run: their meshes, pairs, correspondence, landmarks and methods.

:func:`parse_dataset` reads one entry of ``config["datasets"]`` into a :class:`Dataset` and
checks what a schema cannot: globs that match nothing, meshes that fail to load (through the
:class:`~pcgau.workflow.meshcache.MeshCache`), missing ``.vts`` or map files and their contents,
unknown shape names in ``pairs``, landmarks out of range. Each problem is one
:class:`~pcgau.workflow.config.ConfigError` naming the key.
"""

import glob
import itertools
import os
from dataclasses import dataclass, field

from .. import registry
from ..errors import InputError
from .config import CORRESPONDENCES, ConfigError, check_dataset_name, check_mesh_names
from .groundtruth import check_correspondence
from .paths import PATHS


@dataclass
class Dataset:
    """One dataset of the plan: its shapes (name -> mesh path), pairs and how they correspond."""

    name: str
    kind: str  # "user" or "synthetic"
    meshes: dict
    correspondence: str
    pairs: list
    methods: list
    landmarks: object = None  # list of ints, dict shape -> list, or None
    maps: dict = field(default_factory=dict)  # (source, target) -> map file (correspondence: map)
    generate: dict = field(default_factory=dict)  # synthetic parameters
    n: dict = field(default_factory=dict)  # shape -> vertex count, when known at parse time
    up: str = "auto"  # vertical axis in the figures
    notes: list = field(default_factory=list)
    bad: dict = field(default_factory=dict)  # shape -> one-line message (make_plan(bad_meshes="collect"))
    pair_spec: object = "all"  # the config's pairs: "all", a list, or {random: N, seed: S}

    @property
    def shapes(self):
        return sorted(self.meshes)

    @property
    def paired_shapes(self):
        """The shapes that are in at least one pair, by name: the ones whose bases and
        per-shape metrics the run needs."""
        return sorted({s for pair in self.pairs for s in pair})

    @property
    def has_gt(self):
        return self.correspondence != "none"

    def vts(self, shape):
        return os.path.splitext(self.meshes[shape])[0] + ".vts"

    def corr_files(self, source, target):
        """The files that define the ground truth of a pair (none for identity)."""
        if self.correspondence == "vts":
            return [self.vts(source), self.vts(target)]
        if self.correspondence == "map":
            return [self.maps[(source, target)]]
        return []

    def template_files(self):
        """The files that relate each shape in a pair to a common template (vts), else []."""
        return [self.vts(s) for s in self.paired_shapes] if self.correspondence == "vts" else []

    def landmark_spec(self, source, target):
        """The landmarks of a pair as the descriptor stage takes them (see
        :func:`pcgau.io.artifacts.landmark_pairs`): None, ``{"fps": N}``, ``{"indices": [...]}``
        (resolved through the correspondence) or ``{"M": [...], "N": [...]}`` (vertex ids)."""
        lm = self.landmarks
        if lm is None:
            return None
        if isinstance(lm, dict) and set(lm) == {"fps"}:
            return {"fps": int(lm["fps"])}
        if isinstance(lm, dict):
            return {"M": list(lm[source]), "N": list(lm[target])}
        if self.correspondence == "none":
            return {"M": list(lm), "N": list(lm)}
        return {"indices": list(lm)}


def synthetic_names(n_poses=4, n_remeshed=1):
    """Shape names of the synthetic dataset (as :func:`pcgau.synthetic.write_dataset` names them)."""
    return [f"pose{i}" for i in range(n_poses)] + [f"remesh{i}" for i in range(n_remeshed)]


def parse_dataset(name, entry, methods, cache, collect=False):
    """The :class:`Dataset` of ``config["datasets"][name]`` (``entry``), matched with ``methods``
    unless it names its own. ``cache`` (a :class:`~pcgau.workflow.meshcache.MeshCache`, or None
    to skip loading the meshes) gives the vertex counts; with ``collect`` an unusable mesh is
    recorded in ``Dataset.bad`` instead of raising."""
    key = f"datasets.{name}"
    check_dataset_name(key, name)
    gen, pattern = entry.get("generate"), entry.get("meshes")
    if (gen is None) == (pattern is None):
        raise ConfigError(key, "give exactly one of 'meshes' (a glob of your files) or 'generate' (synthetic shapes)")
    if gen is not None:
        gen, meshes, corr = _synthetic(key, name, entry, dict(gen))
        kind, n, bad = "synthetic", {}, {}  # shape -> vertex count; shape -> message of an unusable mesh
    else:
        meshes, corr = _user_meshes(key, entry, pattern)
        kind, (n, bad) = "user", _vertex_counts(cache, meshes, collect)
    if corr not in CORRESPONDENCES:
        raise ConfigError(f"{key}.correspondence", f"unknown {corr!r}; choose one of {', '.join(CORRESPONDENCES)}")
    shapes = sorted(meshes)
    if len(shapes) < 2:
        raise ConfigError(key, f"needs at least two shapes to match, found {len(shapes)}")
    pairs = _pairs(f"{key}.pairs", entry.get("pairs", "all"), shapes)
    ds = Dataset(
        name,
        kind,
        meshes,
        corr,
        pairs,
        [],
        entry.get("landmarks"),
        generate=gen or {},
        n=n,
        up=entry.get("up", "auto"),
        bad=bad,
        pair_spec=entry.get("pairs", "all"),
    )
    check_correspondence(key, ds, entry, cache)
    ds.methods = _methods(key, ds, list(entry.get("methods", methods)))
    return ds


def _synthetic(key, name, entry, gen):
    """A generated dataset: its parameters (defaults filled in), meshes and correspondence."""
    gen.setdefault("seed", 0)
    gen.setdefault("n_poses", 4)
    gen.setdefault("n_remeshed", 1)
    from .. import synthetic

    low = getattr(synthetic, "MIN_RESOLUTION", 0)
    if gen.get("resolution", low) < low:
        raise ConfigError(f"{key}.generate.resolution", f"must be at least {low} vertices, got {gen['resolution']}")
    names = synthetic_names(gen["n_poses"], gen["n_remeshed"])
    meshes = {s: PATHS["mesh"].format(dataset=name, shape=s) for s in names}
    corr = entry.get("correspondence", "vts")
    if corr not in ("vts", "none"):
        raise ConfigError(f"{key}.correspondence", "a synthetic dataset corresponds by its .vts files: use vts or none")
    return gen, meshes, corr


def _user_meshes(key, entry, pattern):
    """A dataset of the user's files: its meshes (name -> path, from the glob ``pattern``) and
    correspondence."""
    files = sorted(glob.glob(os.path.expanduser(str(pattern))))
    files = [f for f in files if os.path.isfile(f)]
    if not files:
        raise ConfigError(f"{key}.meshes", f"glob {pattern!r} matches no file")
    meshes = {}
    for f in files:
        stem = os.path.splitext(os.path.basename(f))[0]
        if stem in meshes:
            raise ConfigError(f"{key}.meshes", f"two meshes named {stem!r}: {meshes[stem]} and {f}")
        meshes[stem] = f
    check_mesh_names(f"{key}.meshes", meshes)
    if "correspondence" not in entry:
        raise ConfigError(f"{key}.correspondence", f"missing; choose one of {', '.join(CORRESPONDENCES)}")
    return meshes, entry["correspondence"]


def _vertex_counts(cache, meshes, collect):
    """({shape: vertex count}, {shape: one-line message}) of the meshes, loaded through ``cache``
    (both empty without one). A mesh that fails raises, unless ``collect``."""
    n, bad = {}, {}
    if cache is None:
        return n, bad
    for s, f in meshes.items():
        try:
            n[s] = cache.vertex_count(f)
        except InputError as exc:  # names the file and the problem
            if not collect:
                raise
            bad[s] = str(exc)
    return n, bad


def _methods(key, ds, methods):
    """The registered ``methods`` that can run on ``ds``; a note for each one left out (no
    ground truth, no landmarks)."""
    for m in methods:
        if m not in registry.method_names():
            raise ConfigError(
                f"{key}.methods", f"unknown method {m!r}; choose from {', '.join(registry.method_names())}"
            )
    skipped = [m for m in methods if registry.method(m).needs_gt] if ds.correspondence == "none" else []
    if skipped:
        methods = [m for m in methods if m not in skipped]
        ds.notes.append(
            f"{_labels(skipped)} skipped: no ground-truth correspondence (correspondence: none); no errors are computed"
        )
    skipped = [m for m in methods if registry.method(m).needs_descriptors] if ds.landmarks is None else []
    if skipped:  # the workflow's NO17 descriptors need landmarks
        methods = [m for m in methods if m not in skipped]
        ds.notes.append(f"{_labels(skipped)} skipped: no landmarks given")
    if not methods:
        ds.notes.append("no matching method left: only bases and their metrics are computed")
    return methods


def _labels(methods):
    return " and ".join(registry.method(m).label for m in methods)


def usable_pairs(ds):
    """The pairs of ``ds`` among its usable shapes (those not in ``ds.bad``): a random selection
    is drawn again among them (as many as there are, if fewer than asked), others are filtered."""
    shapes = [s for s in ds.shapes if s not in ds.bad]
    spec = ds.pair_spec
    if isinstance(spec, dict) and len(shapes) >= 2:
        count = min(int(spec["random"]), len(shapes) * (len(shapes) - 1))
        return _pairs(f"datasets.{ds.name}.pairs", dict(spec, random=count), shapes)
    return [(a, b) for a, b in ds.pairs if a not in ds.bad and b not in ds.bad]


def _pairs(key, spec, shapes):
    ordered = [(a, b) for a, b in itertools.permutations(shapes, 2)]
    if spec == "all":
        return ordered
    if isinstance(spec, dict):
        if set(spec) - {"random", "seed"} or "random" not in spec:
            raise ConfigError(key, "a random selection is {random: N, seed: S}")
        import numpy as np

        count = int(spec["random"])
        if not 1 <= count <= len(ordered):
            raise ConfigError(key, f"random: {count} must be between 1 and the {len(ordered)} ordered pairs")
        idx = np.random.default_rng(int(spec.get("seed", 0))).choice(len(ordered), size=count, replace=False)
        return [ordered[i] for i in sorted(idx)]
    if isinstance(spec, (list, tuple)):
        out = []
        for p in spec:
            if not isinstance(p, (list, tuple)) or len(p) != 2:
                raise ConfigError(key, f"each pair is [source, target], got {p!r}")
            a, b = str(p[0]), str(p[1])
            for s in (a, b):
                if s not in shapes:
                    raise ConfigError(
                        key,
                        f"unknown shape {s!r}; shapes are {', '.join(shapes[:8])}{'...' if len(shapes) > 8 else ''}",
                    )
            if a == b:
                raise ConfigError(key, f"a pair needs two different shapes, got [{a}, {b}]")
            if (a, b) not in out:
                out.append((a, b))
        if not out:
            raise ConfigError(key, "empty list of pairs")
        return out
    raise ConfigError(key, f"use all, a list of [source, target], or {{random: N, seed: S}}; got {spec!r}")
