"""The ``pcgau`` command line: a basis of one mesh, a match between two, an artifact's contents.

    pcgau basis shape.off --kind pcgau -o shape_pcgau.h5
    pcgau match source.off target.off --basis pcgau --method zoomout \\
        --correspondence identity identity --landmarks 500,1500,2500 -o map.txt
    pcgau inspect shape_pcgau.h5

A thin layer over :mod:`pcgau.pipeline`, :mod:`pcgau.store` and
:mod:`pcgau.correspondence`: progress goes to stderr, results to stdout. Bad input ends with
exit code 2 and one line ``pcgau: error: <file or parameter>: <problem>`` on stderr, and
leaves no output file behind. A mesh accepted although it is unusual (a self-contact,
non-manifold edges) gives one line ``pcgau: warning: <file>: <what>`` on stderr.
"""

import argparse
import contextlib
import json
import os
import sys
import time
import warnings

import numpy as np

from . import __version__, metrics, pipeline, registry, store
from . import progress as progress_module
from .correspondence import Correspondence
from .errors import InputError, MeshWarning, check_positive_int
from .shape import load_shape

EXIT_BAD_INPUT = 2
DEFAULTS = registry.DEFAULTS
DEFAULT_BASIS = DEFAULTS["basis"]  # --kind and --basis when not given
LB = registry.LB  # the basis of ZoomOut's LB path (pcgau.pipeline.run_zoomout)


class UsageError(Exception):
    """A command-line usage error, reported like an :class:`InputError`."""


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line, like the library's errors."""

    def error(self, message):
        raise UsageError(f"{message.removeprefix('argument ')} (see {self.prog} --help)")


def progress(message):
    """Write a progress message to stderr."""
    print(message, file=sys.stderr, flush=True)


def number_list(text):
    """Parse ``X,Y,...`` into a tuple of floats (argparse type of a list-valued parameter)."""
    try:
        return tuple(float(t) for t in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected comma-separated numbers such as 0.02,0.05,0.1, got {text!r}"
        ) from None


def landmark_list(text):
    """Parse ``I,J,...`` into a list of ints (argparse type)."""
    try:
        return [int(t) for t in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected comma-separated integers such as 500,1500,2500, got {text!r}"
        ) from None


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


def load(path, largest=False):
    """A :class:`~pcgau.shape.Shape` scaled to unit area, with a progress message."""
    progress(f"loading {path}...")
    return load_shape(path, largest=largest)


def params_of(kind, args):
    """The parsed values of the parameters the basis ``kind`` declares, by name.

    A parameter without a value on the command line (``None``: its bases disagree on the
    default, or ``kind`` was registered after the parser was built) takes ``kind``'s default.
    """
    spec = registry.basis(kind)
    values = {p.name: getattr(args, p.name, None) for p in spec.params}
    return {name: spec.defaults[name] if value is None else value for name, value in values.items()}


def check_basis_params(kind, k, params, shapes, paths):
    """Validate k and the basis's ``params`` against every mesh before any long computation.

    The checks are the basis's own (:attr:`pcgau.registry.Basis.check`), with the offending
    file named in the limit.
    """
    spec = registry.basis(kind)
    for shape, path in zip(shapes, paths):
        spec.validate(shape, k, path, **params)


def compute_basis(shape, path, kind, k, params):
    """Atoms (n, k) of ``kind`` with ``params`` on ``shape``, with a progress message."""
    spec = registry.basis(kind)
    detail = ", ".join([f"{name}={params[name]}" for name in spec.summary] + [f"k={k}"])
    progress(f"computing {spec.label} basis of {path} ({detail})...")
    return pipeline.basis(shape, kind, k=k, **params)


def _alt_basis(name):
    """The basis of the second path of ``--upsample auto`` for the basis ``name``, or None.

    That second path runs NO17 and the upsampling in LB (:data:`LB`), so a basis other than LB
    needs nothing more (None: LB's eigenvectors). For LB itself the LB path is its own path, so
    its second path runs in the default basis instead (:data:`DEFAULT_BASIS`): every basis
    gets two different starts.
    """
    return DEFAULT_BASIS if name == LB else None


def cmd_basis(args):
    """``pcgau basis``: compute a basis and store it as an HDF5 artifact."""
    shape = load(args.mesh, args.largest_component)
    basis_params = params_of(args.kind, args)
    check_basis_params(args.kind, args.k, basis_params, [shape], [args.mesh])
    t0 = time.perf_counter()
    Phi = compute_basis(shape, args.mesh, args.kind, args.k, basis_params)
    seconds = time.perf_counter() - t0
    spec = registry.basis(args.kind)
    datasets = {"Phi": Phi, "mass": shape.mass.diagonal()}
    params = {"kind": args.kind, "k": args.k, "largest_component": args.largest_component}
    extras = spec.extras(shape, args.k) if spec.extras else {}
    datasets.update(extras)
    params.update(basis_params)
    if shape.kept is not None:
        datasets["kept"] = shape.kept
    with writing(args.output):
        store.write_artifact(args.output, datasets, params, inputs=[args.mesh])
    err = metrics.orthonormality_error(Phi, shape.mass)
    chosen = "".join(f", {name}={float(v):.4g}" for name, v in extras.items() if np.ndim(v) == 0)  # pcgau_auto's sigma
    print(
        f"{args.output}: {spec.label} basis of {args.mesh}, n={shape.n}, k={Phi.shape[1]}{chosen}, "
        f"orthonormality error {err:.1e}, {seconds:.1f} s"
    )
    return 0


def correspondence(specs, M, N, paths):
    """The :class:`Correspondence` of two ``--correspondence`` specs, or None without them.
    ``identity`` needs one connectivity: other vertex counts, or fewer than half of the triangles
    in common, are refused naming both mesh files; a few triangles that differ give a warning."""
    if specs is None:
        return None
    if tuple(specs) == ("identity", "identity"):
        from .mesh import IDENTITY_MIN_SHARED, shared_triangles

        both = f"{paths[0]}, {paths[1]}"
        if M.n != N.n:
            raise InputError(
                both, f"identity needs the same vertices: {M.n} and {N.n}; give two .vts files or a map instead"
            )
        shared = shared_triangles(M.F, N.F)
        if shared < IDENTITY_MIN_SHARED:
            raise InputError(
                both,
                f"identity needs one connectivity: {M.n} vertices each but {100 * shared:.0f}% of the "
                "triangles in common; give two .vts files or a map instead",
            )
        if shared < 1:
            warnings.warn(
                MeshWarning(
                    both,
                    f"identity: {100 * shared:.1f}% of the triangles in common; the vertex order "
                    "is taken as the correspondence",
                )
            )
    return Correspondence.from_specs(specs[0], specs[1], M.n, N.n)


def landmark_pairs(indices, corr):
    """Landmark vertex pairs (lm_M, lm_N) from indices into the correspondence, or ()."""
    if not indices:
        return ()
    if corr is None:
        raise InputError("landmarks", "landmarks index the correspondence: give --correspondence too")
    return corr.landmarks(indices)


def cmd_match(args):
    """``pcgau match``: match two shapes, write the map, print a JSON summary."""
    M, N = load(args.source), load(args.target)
    corr = correspondence(args.correspondence, M, N, (args.source, args.target))
    method = registry.method(args.method)
    if method.needs_gt and corr is None:
        raise InputError(
            "method",
            f"{args.method} needs a ground-truth correspondence "
            "(--correspondence identity identity, two .vts files, or map MAPFILE)",
        )
    landmarks = landmark_pairs(args.landmarks, corr)
    basis_params = params_of(args.basis, args)
    check_basis_params(args.basis, args.k, basis_params, [M, N], [args.source, args.target])
    alt_kind = _alt_basis(args.basis) if "upsample" in method.defaults and args.upsample == "auto" else None
    alt_params = params_of(alt_kind, args) if alt_kind else None
    if alt_kind:
        check_basis_params(alt_kind, args.k, alt_params, [M, N], [args.source, args.target])
    if "k0" in method.defaults:
        check_positive_int("k0", args.k0, args.k, "k")
    for shape, path in ((M, args.source), (N, args.target)) if method.needs_descriptors else ():
        check_positive_int(
            "lb-descriptors", args.lb_descriptors, shape.n - 1, f"the number of vertices of {path} minus one"
        )
    t0 = time.perf_counter()
    Phi_M = compute_basis(M, args.source, args.basis, args.k, basis_params)
    Phi_N = compute_basis(N, args.target, args.basis, args.k, basis_params)
    alt = (
        None
        if alt_kind is None
        else tuple(
            compute_basis(S, path, alt_kind, args.k, alt_params) for S, path in ((M, args.source), (N, args.target))
        )
    )
    progress(f"matching {args.target} to {args.source} with {args.method} (k={args.k})...")
    _, p2p = pipeline.match(
        M,
        N,
        Phi_M,
        Phi_N,
        args.method,
        corr,
        landmarks,
        k=args.k,
        k0=args.k0,
        n_lb_descr=args.lb_descriptors,
        upsample=args.upsample,
        alt=alt,
    )
    seconds = time.perf_counter() - t0
    age = None
    if corr is not None:
        progress(f"evaluating the geodesic error on {args.source}...")
        age = pipeline.evaluate(M, p2p, corr)[1]
    if args.output:
        write_map(args.output, p2p)
    result = {
        "age": age,
        "seconds": round(seconds, 3),
        "basis": args.basis,
        "method": args.method,
        "k": args.k,
        "n_source": M.n,
        "n_target": N.n,
        "correspondence": corr.kind if corr else None,
        "n_landmarks": len(args.landmarks or ()),
        "map": args.output,
    }
    result.update({name: basis_params[name] for name in registry.basis(args.basis).summary})
    if method.needs_descriptors:
        result["lb_descriptors"] = args.lb_descriptors
    if "k0" in method.defaults:
        result.update(k0=args.k0, upsample=args.upsample)
    print(json.dumps(result))
    return 0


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


def basis_options():
    """Each parameter of the registered bases once, by name: ``{name: [(Basis, Param), ...]}``."""
    options = {}
    for spec in registry.bases():
        for param in spec.params:
            options.setdefault(param.name, []).append((spec, param))
    return options


def _flag(name, default):
    """The option of a basis parameter: ``--name``, or ``--no-name`` for a bool that is on by default."""
    return f"--no-{name.replace('_', '-')}" if default is True else f"--{name.replace('_', '-')}"


def _shown(value):
    return ("on" if value else "off") if isinstance(value, bool) else value


def basis_help():
    """The description of ``pcgau basis``, listing the registered bases and their options."""
    first = {name: declared[0][1].default for name, declared in basis_options().items()}
    lines = []
    for spec in registry.bases():
        flags = ", ".join(_flag(p.name, first[p.name]) for p in spec.params)
        lines.append(f"  {spec.name:<10} {spec.label}" + (f": {flags}" if flags else ""))
    bases = "\n".join(lines)
    return f"""\
Compute a basis of a mesh (--kind, see below) and store it in an HDF5 artifact.

The mesh is scaled to unit total area first. The artifact holds the atoms `Phi` (n, k),
orthonormal in the lumped mass (the same key as the workflow's bases), the mass diagonal `mass` (n,),
the basis's own extra datasets (the eigenvalues `evals` (k,) for LB), `kept` (original vertex ids)
with --largest-component, and as attributes the parameters, the pcgau version and the SHA-256 of
the mesh. The defaults are the paper's: k={DEFAULTS["k"]} atoms, and for each basis the options below.

bases (--kind) and their options:
{bases}

example:
  pcgau basis tr_reg_000.off --kind {DEFAULT_BASIS} --q 1000 --sigma 0.05 --k 60 -o tr_reg_000_pcgau.h5
"""


MATCH_HELP = f"""\
Match TARGET to SOURCE: point-wise map from TARGET vertices to SOURCE vertices.

Both meshes are scaled to unit total area. Methods: gt (C from the ground-truth
correspondence), no17 (Nogneng & Ovsjanikov 2017: WKS and landmark heat-kernel
descriptors), zoomout (NO17 at k0, refined by ZoomOut up to k). The correspondence is two
specs: `identity identity` (same vertex order), two .vts files (1-based, one per mesh; row r
is the same template point), or `map MAPFILE` (one 0-based SOURCE index per TARGET vertex).
Omit it when there is none: gt is then impossible and age is null. Landmarks index the
correspondence: vertex ids for identity and map (TARGET ids), rows (0-based) for vts.

-o writes the map, one 0-based SOURCE index per TARGET vertex per line. The last line on
stdout is one JSON object: age (mean geodesic error on SOURCE at the corresponded points,
unit area), seconds (bases and matching), basis, method, k, n_source, n_target, ...

example:
  pcgau match tr_reg_000.off tr_reg_007.off --basis pcgau --method zoomout \\
      --correspondence identity identity --landmarks 500,1500,2500,3500,4500,5500 -o map.txt
"""

INSPECT_HELP = """\
Print the datasets (shape, dtype) of an HDF5 artifact and its attributes: the parameters
that made it, the pcgau version and its inputs' digests.

example:
  pcgau inspect tr_reg_000_pcgau.h5
"""


def add_basis_parameters(p):
    """The basis parameters shared by ``basis`` and ``match``: ``--k``, then one option per
    parameter name of the registered bases (:func:`basis_options`).

    The first basis that declares a name decides its option's form and type: a bool is a flag
    (``--no-name`` when on by default), an int or float is typed, ``choices`` are kept. When
    the bases disagree on the default, the option's default is None and each basis takes its
    own (:func:`params_of`).
    """
    p.add_argument("--k", type=int, default=DEFAULTS["k"], help="number of atoms (default: %(default)s)")
    for name, declared in basis_options().items():
        first = declared[0][1]
        defaults = [(spec.label, param.default) for spec, param in declared]
        agree = all(type(d) is type(first.default) and d == first.default for _, d in defaults)
        shown = _shown(first.default) if agree else ", ".join(f"{label} {_shown(d)}" for label, d in defaults)
        labels = ", ".join(spec.label for spec, _ in declared)
        if isinstance(first.default, bool):  # the help says what the parameter does when on
            kind = dict(action="store_false" if first.default else "store_true")
            text = f"{labels}: do not {first.help}" if first.default else f"{labels}: {first.help}"
            shown = f"{name} {shown}"
        else:
            typed = (
                number_list
                if isinstance(first.default, tuple)
                else type(first.default)
                if isinstance(first.default, (int, float))
                else str
            )
            kind = dict(type=typed, choices=first.choices)
            text = f"{labels}: {first.help}"
        p.add_argument(
            _flag(name, first.default),
            dest=name,
            default=first.default if agree else None,
            help=f"{text} (default: {shown})".replace("%", "%%"),
            **kind,
        )


def build_parser():
    """The argument parser of ``pcgau`` and its subcommands."""
    parser = _Parser(
        prog=__package__,  # the command is named after the package: pcgau
        description="PC-GAU: functional bases and shape matching with functional maps.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"pcgau {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=_Parser)

    p = sub.add_parser(
        "basis",
        help="compute a basis of a mesh into an HDF5 artifact",
        description=basis_help(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("mesh", metavar="MESH", help="mesh file (.off .ply .obj .stl .mat)")
    p.add_argument(
        "--kind", choices=registry.basis_names(), default=DEFAULT_BASIS, help="which basis (default: %(default)s)"
    )
    add_basis_parameters(p)
    p.add_argument(
        "--largest-component",
        action="store_true",
        help="keep only the largest connected component (otherwise a disconnected mesh is an error)",
    )
    p.add_argument("-o", "--output", required=True, metavar="OUT.h5", help="artifact to write")
    p.set_defaults(run=cmd_basis)

    p = sub.add_parser(
        "match",
        help="match two shapes, write the map, print a JSON summary",
        description=MATCH_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("source", metavar="SOURCE", help="source mesh M (the map's values are its vertex ids)")
    p.add_argument("target", metavar="TARGET", help="target mesh N (the map has one entry per vertex)")
    p.add_argument(
        "--basis", choices=registry.basis_names(), default=DEFAULT_BASIS, help="which basis (default: %(default)s)"
    )
    add_basis_parameters(p)
    p.add_argument("--method", choices=registry.method_names(), required=True, help="how C is estimated")
    p.add_argument(
        "--correspondence",
        nargs=2,
        metavar=("SPEC_SOURCE", "SPEC_TARGET"),
        default=None,
        help="ground truth: 'identity identity', SOURCE.vts TARGET.vts, or 'map MAPFILE' (default: none)",
    )
    p.add_argument(
        "--landmarks",
        type=landmark_list,
        default=None,
        metavar="I,J,...",
        help="NO17/ZoomOut landmarks, indices into the correspondence (default: none, WKS only)",
    )
    p.add_argument(
        "--k0", type=int, default=DEFAULTS["k0"], help="zoomout: size of the initial NO17 map (default: %(default)s)"
    )
    p.add_argument(
        "--upsample",
        choices=pipeline.UPSAMPLE,
        default=DEFAULTS["upsample"],
        help="zoomout: run NO17 and the upsampling from k0 to k in the basis itself (own, the paper) or in "
        "LB, then 10 fixed-size iterations in the basis (lb); auto runs both (for --basis "
        f"{LB} the second path is {registry.basis(_alt_basis(LB)).label}'s) and keeps the map "
        "that sends low LB frequencies to low frequencies best (see docs/remeshed.md) "
        "(default: %(default)s)",
    )
    p.add_argument(
        "--lb-descriptors",
        type=int,
        default=DEFAULTS["n_lb_descr"],
        metavar="N",
        help="no17/zoomout: LB eigenpairs behind the WKS and heat-kernel descriptors (default: %(default)s)",
    )
    p.add_argument("-o", "--output", default=None, metavar="MAP.txt", help="write the map here")
    p.set_defaults(run=cmd_match)

    p = sub.add_parser(
        "inspect",
        help="print what an HDF5 artifact holds and its parameters",
        description=INSPECT_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("file", metavar="FILE.h5", help="artifact written by pcgau or the workflow")
    p.set_defaults(run=cmd_inspect)
    return parser


@contextlib.contextmanager
def one_line_warnings():
    """Print each :class:`MeshWarning` once as ``pcgau: warning: <file>: <what>`` on stderr
    (not as Python's two-line warning); other warnings as usual."""
    seen = set()
    with warnings.catch_warnings():
        warnings.simplefilter("always", MeshWarning)
        show = warnings.showwarning

        def show_one_line(message, category, filename, lineno, file=None, line=None):
            if not issubclass(category, MeshWarning):
                return show(message, category, filename, lineno, file, line)
            text = " ".join(str(message).split())
            if text not in seen:
                seen.add(text)
                print(f"pcgau: warning: {text}", file=sys.stderr, flush=True)

        warnings.showwarning = show_one_line
        yield


def main(argv=None):
    """Run ``pcgau``; return the exit code (0, or 2 for bad input, 130 when interrupted)."""
    try:
        args = build_parser().parse_args(argv)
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
