r"""The ``pcgau`` command line: a basis of one mesh, a match between two, an artifact's contents.

    pcgau basis shape.off --basis pcgau -o shape_pcgau.h5
    pcgau match source.off target.off --basis pcgau --method zoomout \
        --correspondence identity identity --landmarks 500,1500,2500 -o map.txt
    pcgau inspect shape_pcgau.h5

A thin layer over :mod:`pcgau.pipeline`, :mod:`pcgau.io.store` and
:mod:`pcgau.geometry.correspondence` (its parser, derived from the registry:
:mod:`pcgau.cliparser`): progress goes to stderr, results to stdout. Bad input ends with
exit code 2 and one line ``pcgau: error: <file or parameter>: <problem>`` on stderr, and
leaves no output file behind. A mesh accepted although it is unusual (a self-contact,
non-manifold edges) gives one line ``pcgau: warning: <file>: <what>`` on stderr.
"""

import contextlib
import json
import os
import sys
import time
import warnings

import numpy as np

from . import cliparser, pipeline, registry
from . import progress as progress_module
from .cliparser import UsageError, check_output, output_paths, values_of
from .defaults import BASIS_PRESETS, DEFAULTS, LB, PRESETS, SECOND_PATHS, acting, second_paths
from .errors import InputError, MeshWarning, check_positive_int, one_line_warnings
from .evaluation import metrics
from .geometry.correspondence import Correspondence, identity_problem, landmark_pairs, mirrored
from .geometry.shape import load_shape, map_to_file
from .io import store
from .matching.methods import descriptors_for

EXIT_BAD_INPUT = 2


def progress(message):
    """Write a progress message to stderr."""
    print(message, file=sys.stderr, flush=True)


@contextlib.contextmanager
def writing(path):
    """Turn an OS error while writing ``path`` into an :class:`InputError` naming it."""
    try:
        yield
    except OSError as exc:
        raise InputError(path, f"cannot write ({exc.strerror or exc})") from None


def write_map(path, p2p):
    """Write a point-wise map, one 0-based source index per line, atomically."""
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    tmp = os.path.join(folder, f".{os.path.basename(path)}.{os.getpid()}.tmp")
    with writing(path):
        os.makedirs(folder, exist_ok=True)
        try:
            with open(tmp, "w") as fh:
                np.savetxt(fh, np.asarray(p2p), fmt="%d")
            os.replace(tmp, path)
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)


def load(path, largest=False, scale="unit_area", laplacian_neighbours=DEFAULTS["laplacian_neighbours"]):
    """A :class:`~pcgau.geometry.shape.Shape` scaled to unit area (or as in its file: ``scale``),
    with a progress message: stray pieces dropped with a warning (comparable components refused),
    or with ``largest`` every component but the largest; a point cloud's operators from
    ``laplacian_neighbours`` neighbours."""
    progress(f"loading {path}...")
    return load_shape(path, largest=True if largest else None, scale=scale, laplacian_neighbours=laplacian_neighbours)


def check_basis_params(kind, k, params, shapes, paths):
    """Validate k and the basis's ``params`` against every mesh before any long computation.

    The checks are the basis's own (:attr:`pcgau.registry.Basis.check`), with the offending
    file named in the limit.
    """
    spec = registry.basis(kind)
    for shape, path in zip(shapes, paths):
        spec.validate(shape, k, path, **params)


def compute_basis(shape, path, kind, k, params):
    """The :class:`~pcgau.registry.Built` basis ``kind`` with ``params`` on ``shape``, with a
    progress message."""
    spec = registry.basis(kind)
    detail = ", ".join([f"{name}={params[name]}" for name in spec.summary] + [f"k={k}"])
    progress(f"computing {spec.label} basis of {path} ({detail})...")
    return pipeline.build_basis(shape, kind, k=k, **params)


def _alt_basis(name):
    """The basis of the second path of ``--upsample auto`` (and of ``--start auto``) for the
    basis ``name``, or None.

    That second path runs NO17 and the upsampling in LB (:data:`LB`), so a basis other than LB
    needs nothing more (None: LB's eigenvectors). For LB itself the LB path is its own path, so
    its second path runs in the default basis instead (``DEFAULTS["basis"]``): every basis
    gets two different starts.
    """
    return DEFAULTS["basis"] if name == LB else None


def cmd_basis(args):
    """``pcgau basis``: compute a basis and store it as an HDF5 artifact."""
    check_output(args.output)
    shape = load(args.mesh, args.largest_component, args.mesh_scale, args.laplacian_neighbours)
    spec = registry.basis(args.basis)
    basis_params = values_of(spec, args)
    check_basis_params(args.basis, args.k, basis_params, [shape], [args.mesh])
    t0 = time.perf_counter()
    built = compute_basis(shape, args.mesh, args.basis, args.k, basis_params)
    seconds = time.perf_counter() - t0
    Phi = built.atoms
    datasets = {"Phi": Phi, "mass": shape.mass.diagonal(), **built.extras}
    params = {"basis": args.basis, "k": args.k, "largest_component": args.largest_component, **basis_params}
    if shape.kept is not None:
        datasets["kept"] = shape.kept
    with writing(args.output):
        store.write_artifact(args.output, datasets, params, inputs=[args.mesh])
    err = metrics.orthonormality_error(Phi, shape.mass)
    chosen = "".join(f", {name}={float(v):.4g}" for name, v in built.extras.items() if np.ndim(v) == 0)  # auto's sigma
    print(
        f"{args.output}: {spec.label} basis of {args.mesh}, n={shape.n}, k={Phi.shape[1]}{chosen}, "
        f"orthonormality error {err:.1e}, {seconds:.1f} s"
    )
    return 0


def correspondence(specs, M, N, paths):
    """The :class:`Correspondence` of two ``--correspondence`` specs, or None without them, on the
    shapes' vertices (pairs on a dropped stray piece left out: :meth:`Correspondence.on`).
    ``identity`` needs one connectivity: other vertex counts, or fewer than half of the triangles
    in common, are refused naming both mesh files; a few triangles that differ give a warning."""
    if specs is None:
        return None
    if tuple(specs) == ("identity", "identity"):
        from .geometry.mesh import shared_triangles

        shared = lambda: shared_triangles(M.file_ids(M.F), N.file_ids(N.F))  # noqa: E731 (the files' faces)
        problem, note = identity_problem(*paths, M.n_file, N.n_file, shared)
        if problem:
            raise InputError("correspondence", f"{problem}; give two .vts files or a map instead")
        if note:
            warnings.warn(MeshWarning("correspondence", note), stacklevel=2)
    return Correspondence.from_specs(specs[0], specs[1], M.n_file, N.n_file).on(M, N)


def landmarks_of(indices, corr):
    """Landmark vertex pairs (lm_M, lm_N) from ``--landmarks``, indices into the correspondence
    (:func:`pcgau.geometry.correspondence.landmark_pairs`, as the workflow's), or ()."""
    if not indices:
        return ()
    if corr is None:
        raise InputError("landmarks", "landmarks index the correspondence: give --correspondence too")
    return landmark_pairs({"indices": indices}, corr)


def check_match(args, method, params, M, N, landmarks):
    """The method's limits against the two meshes, before any long computation."""
    if "k0" in params:
        check_positive_int("k0", params["k0"], args.k, "k")
    for shape, path in ((M, args.source), (N, args.target)) if "n_lb" in params else ():
        check_positive_int("n_lb", params["n_lb"], shape.n - 1, f"the number of vertices of {path} minus one")


class Bases:
    """Each basis of the two shapes computed once, when first needed; the LB eigenpairs solved
    once for all that use them, as many as the workflow's LB stage solves (k, or n_lb when a
    method needs descriptors), so that the LB atoms, the descriptors and ZoomOut's LB path are
    the same numbers as the workflow's."""

    def __init__(self, args, shapes, paths):
        self.args, self.shapes, self.paths, self.done = args, shapes, paths, {}

    def solve_lb(self, k):
        for shape, path in zip(self.shapes, self.paths):
            if not any(len(ev) >= k for ev, _ in shape.eigen.values()):
                progress(f"computing {k} LB eigenpairs of {path}...")
                shape.lb(k)

    def __call__(self, kind):
        if kind not in self.done:
            params = values_of(registry.basis(kind), self.args)
            self.done[kind] = tuple(
                compute_basis(S, p, kind, self.args.k, params).atoms for S, p in zip(self.shapes, self.paths)
            )
        return self.done[kind]


def cmd_match(args):
    """``pcgau match``: match two shapes with each basis and method asked for (the bases, LB
    eigenpairs and descriptors computed once), write the maps, print one JSON line per map."""
    M, N = (
        load(args.source, args.largest_component, args.mesh_scale, args.laplacian_neighbours),
        load(args.target, args.largest_component, args.mesh_scale, args.laplacian_neighbours),
    )
    paths = (args.source, args.target)
    corr = correspondence(args.correspondence, M, N, paths)
    bases, methods = list(dict.fromkeys(args.basis)), list(dict.fromkeys(args.method))
    for m in (m for m in methods if registry.method(m).needs_gt and corr is None):
        raise InputError(
            "method",
            f"{m} needs a ground-truth correspondence "
            "(--correspondence identity identity, two .vts files, or map MAPFILE)",
        )
    outputs = {key: check_output(path) for key, path in output_paths(args.output, bases, methods).items()}
    landmarks = landmarks_of(args.landmarks, corr)
    sym = mirrored_of(args.symmetry, args.correspondence, corr, M, N)
    params = {m: pipeline.method_params(m, values_of(registry.method(m), args)) for m in methods}
    alts = _check_bases(args, bases, params, (M, N), paths)
    for m in methods:
        check_match(args, m, params[m], M, N, landmarks)
    built = Bases(args, (M, N), paths)
    no17_n_lb = values_of(registry.method("no17"), args)["n_lb"]  # for a method without n_lb: the workflow's
    n_lb = {m: params[m].get("n_lb", no17_n_lb) for m in methods if registry.method(m).needs_descriptors}
    if n_lb or LB in bases or LB in alts.values() or any(second_paths(p) & {LB, "auto"} for p in params.values()):
        built.solve_lb(max([args.k, *n_lb.values()]))
    descriptors = {}
    for b in bases:
        for m in methods:
            t0 = time.perf_counter()
            Phi_M, Phi_N = built(b)
            alt = built(alts[b]) if alts.get(b) and "auto" in second_paths(params[m]) else None
            if m in n_lb and n_lb[m] not in descriptors:
                descriptors[n_lb[m]] = descriptors_for(M, N, landmarks, n_lb[m])
            desc = descriptors.get(n_lb.get(m))
            progress(f"matching {args.target} to {args.source}: {b} {m} (k={args.k})...")
            _, p2p = pipeline.match(
                M, N, Phi_M, Phi_N, m, corr, landmarks, k=args.k, descriptors=desc, alt=alt, **params[m]
            )
            seconds = time.perf_counter() - t0
            if outputs:
                write_map(outputs[(b, m)], map_to_file(p2p, M, N))  # the files' ids; -1 on a dropped target vertex
            ages = ages_of(args, M, N, p2p, corr, sym)
            record = summary(args, b, m, M, N, corr, ages, seconds, values_of(registry.basis(b), args), params[m])
            print(json.dumps(dict(record, map=outputs.get((b, m)))), flush=True)
    return 0


def ages_of(args, M, N, p2p, corr, sym):
    """``{age, coverage, age_sym, age_up_to_sym, mirrored}`` of a map (None without the ground truth
    or its mirror); ``coverage``: the share of N's ground-truth points with a counterpart (partial shapes)."""
    age, up = None, dict.fromkeys(("age_sym", "age_up_to_sym", "mirrored"))
    if corr is None:
        return dict(age=age, **up, coverage=None)
    progress(f"evaluating the geodesic error on {args.source}...")
    result = pipeline.evaluate(M, p2p, corr, geodesics=args.evaluation_geodesics, sym=sym)
    age, up = result[1], (result[2] if sym is not None else up)
    return dict(age=age, **up, coverage=corr.coverage)


def _check_bases(args, bases, params, shapes, paths):
    """Every basis's parameters against both meshes, and those of the second path of ZoomOut's
    ``--upsample auto`` and NO17's ``--start auto`` (:func:`_alt_basis`), before any long
    computation; ``{basis: alt basis}``."""
    for b in bases:
        check_basis_params(b, args.k, values_of(registry.basis(b), args), shapes, paths)
    asking = [f"--{name}" for name in SECOND_PATHS if any(acting(p).get(name) == "auto" for p in params.values())]
    alts = {b: _alt_basis(b) for b in bases} if asking else {}
    for alt in set(alts.values()) - {None}:
        try:
            check_basis_params(alt, args.k, values_of(registry.basis(alt), args), shapes, paths)
        except InputError as exc:  # the user asked for another basis: say why this one is built
            raise InputError(
                exc.what,
                f"{exc.problem} ({' and '.join(f'{a} auto' for a in asking)} also build{'s' * (len(asking) == 1)} "
                f"{alt} as the second path; give it parameters that fit, or {' '.join(f'{a} own' for a in asking)})",
            ) from None
    return alts


def mirrored_of(path, specs, corr, M, N):
    """The mirrored ground truth of ``--symmetry`` (:func:`pcgau.geometry.correspondence.mirrored`),
    or None without it: the source's ``.sym.vts`` with the target's ``.vts``, or the mirror file
    of an identity correspondence."""
    if path is None:
        return None
    if corr is None or corr.kind not in ("vts", "identity"):
        raise InputError(
            "symmetry",
            "--symmetry needs --correspondence SOURCE.vts TARGET.vts (or identity identity and a mirror file)",
        )
    return mirrored(corr.kind, [path, specs[1]] if corr.kind == "vts" else [path], M, N)


def summary(args, basis, method, M, N, corr, ages, seconds, basis_params, params):
    """The JSON object ``pcgau match`` prints for one map: the AGE (and up to symmetry), the time,
    what was matched and how."""
    result = {
        **ages,
        "seconds": round(seconds, 6),  # microseconds: a GT map in a reused basis can take under a millisecond
        "basis": basis,
        "method": method,
        "k": args.k,
        "n_source": M.n,
        "n_target": N.n,
        "correspondence": corr.kind if corr else None,
        "n_landmarks": len(args.landmarks or ()),
        "map": None,
        "evaluation_geodesics": args.evaluation_geodesics,
    }
    result.update({name: basis_params[name] for name in registry.basis(basis).summary})
    result.update(params)  # the method's parameters, by name
    return result


def cmd_inspect(args):
    """``pcgau inspect``: print what an artifact holds and the parameters that made it."""
    if not os.path.isfile(args.file):
        raise InputError(args.file, "no such file")
    import h5py

    if not h5py.is_hdf5(args.file):  # a map text file, a mesh: not an artifact, nothing to rebuild
        raise InputError(
            args.file,
            "not an HDF5 file: pcgau inspect reads the .h5 artifacts of pcgau basis and of "
            "the workflow (a map written by pcgau match -o is text: one source vertex id per line)",
        )
    for line in store.describe_artifact(args.file):
        print(line)
    return 0


def build_parser():
    """The parser of ``pcgau`` (:func:`pcgau.cliparser.build_parser`) with this module's commands."""
    return cliparser.build_parser({"basis": cmd_basis, "match": cmd_match, "inspect": cmd_inspect})


def main(argv=None):
    """Run ``pcgau``; return the exit code (0, or 2 for bad input, 130 when interrupted)."""
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        if getattr(args, "preset", None):  # the preset's values as the defaults: the options given still win
            parser.commands[args.command].set_defaults(**PRESETS[args.preset], **BASIS_PRESETS[args.preset])
            args = parser.parse_args(argv)
        progress_module.show()  # the library's own progress (ZoomOut's sizes, NO17's descriptors) on stderr
        with one_line_warnings():
            return args.run(args)
    except (InputError, UsageError) as exc:
        print(f"pcgau: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("pcgau: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
