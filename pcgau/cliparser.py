"""The argument parser of the ``pcgau`` command, derived from the registry.

Every parameter of a registered basis or method is one option, spelled as its name
(:attr:`pcgau.params.Param.flag`: ``n_lb`` is ``--n-lb``, a bool on by default ``--no-name``),
typed by its default, with its choices and help; a plug-in's parameters appear in ``--help``
like the built-in ones; and what ``-o`` names (:func:`output_paths`, :func:`check_output`). The
commands themselves are in :mod:`pcgau.cli`.
"""

import argparse
import os

from . import __version__, registry
from .defaults import BASIS_PRESETS, DEFAULTS, LB, PRESETS
from .errors import InputError
from .geometry.geodesics import METHODS as GEODESICS
from .geometry.mesh import STRAY_MAX_SHARE


class UsageError(Exception):
    """A command-line usage error, reported like an :class:`~pcgau.errors.InputError`."""


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line, like the library's errors; no
    abbreviated options (``--landmark`` is not ``--landmarks``)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, allow_abbrev=False, **kwargs)

    def error(self, message):
        raise UsageError(f"{message.removeprefix('argument ')} (see {self.prog} --help)")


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


def declared(entries):
    """Each parameter of ``entries`` (bases or methods) once, by name: ``{name: [(entry, Param)]}``."""
    options = {}
    for entry in entries:
        for param in entry.params:
            options.setdefault(param.name, []).append((entry, param))
    return options


def _shown(value):
    if isinstance(value, tuple):
        return ",".join(map(str, value))
    return ("on" if value else "off") if isinstance(value, bool) else value


def _or_words(typed, words):
    """An argparse type: one of ``words`` as it is, else ``typed`` of the text."""

    def parse(text):
        if text in words:
            return text
        try:
            return typed(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {' or '.join(['an integer', *words])}, got {text!r}") from None

    return parse


def add_param_options(p, entries):
    """One option per parameter name of ``entries`` (:func:`declared`).

    The first entry that declares a name decides its option's form and type: a bool is a flag
    (``--no-name`` when on by default), an int or float is typed, ``choices`` are kept. When the
    entries disagree on the default, the option's default is None and each entry takes its own
    (:func:`values_of`).
    """
    for name, owners in declared(entries).items():
        first = owners[0][1]
        defaults = [(entry.label, param.default) for entry, param in owners]
        agree = all(type(d) is type(first.default) and d == first.default for _, d in defaults)
        shown = _shown(first.default) if agree else ", ".join(f"{label} {_shown(d)}" for label, d in defaults)
        labels = ", ".join(entry.label for entry, _ in owners)
        if isinstance(first.default, bool):  # the help says what the parameter does when on
            kind = dict(action="store_false" if first.default else "store_true")
            text = f"{labels}: do not {first.help}" if first.default else f"{labels}: {first.help}"
            shown = f"{name} {shown}"
        else:
            typed = number_list if isinstance(first.default, tuple) else type(first.type_sample)
            typed = _or_words(typed, first.words) if first.words else typed
            kind = dict(type=typed, choices=first.choices)
            text = f"{labels}: {first.help}"
        default = first.default if agree else None
        p.add_argument(
            first.flag, dest=name, default=default, help=f"{text} (default: {shown})".replace("%", "%%"), **kind
        )


def values_of(entry, args):
    """The parsed values of the parameters ``entry`` (a basis or method) declares, by name; one
    without a value (``None``: its entries disagree on the default, or ``entry`` was registered
    after the parser was built) takes ``entry``'s default."""
    values = {p.name: getattr(args, p.name, None) for p in entry.params}
    return {name: entry.defaults[name] if value is None else value for name, value in values.items()}


def basis_help():
    """The description of ``pcgau basis``, listing the registered bases and their options."""
    flags = {name: owners[0][1].flag for name, owners in declared(registry.bases()).items()}
    lines = []
    for spec in registry.bases():
        listed = ", ".join(flags[p.name] for p in spec.params)
        lines.append(f"  {spec.name:<10} {spec.label}" + (f": {listed}" if listed else ""))
    bases = "\n".join(lines)
    return f"""\
Compute a basis of a mesh (--basis, see below) and store it in an HDF5 artifact.

The mesh is scaled to unit total area first. The artifact holds the atoms `Phi` (n, k),
orthonormal in the lumped mass (the same key as the workflow's bases), the mass diagonal `mass` (n,),
the basis's own extra datasets (the eigenvalues `evals` (k,) for LB), `kept` (the file's id of
each row) when components were dropped (stray pieces, or all but the largest with
--largest-component), and as attributes the parameters, the pcgau version and the SHA-256 of
the mesh. The defaults: k={DEFAULTS["k"]} atoms, and for each basis the options below (PC-GAU's
amplitude and distances are not the paper's, 0.05 along the edges: --sigma 0.05 --geodesics edges).

bases (--basis) and their options:
{bases}

example:
  pcgau basis tr_reg_000.off --basis {DEFAULTS["basis"]} --q 1000 --sigma 0.03 --k 60 -o tr_reg_000_pcgau.h5
"""


def match_help():
    """The description of ``pcgau match``, listing the registered methods and their options."""
    flags = {name: owners[0][1].flag for name, owners in declared(registry.methods()).items()}
    methods = "\n".join(
        f"  {m.name:<10} {m.label}" + (f": {', '.join(flags[p.name] for p in m.params)}" if m.params else "")
        for m in registry.methods()
    )
    return f"""\
Match TARGET to SOURCE: point-wise map from TARGET vertices to SOURCE vertices.

Both meshes are scaled to unit total area. The correspondence is two specs: `identity
identity` (same vertex order), two .vts files (1-based, one per mesh; row r is the same
template point), or `map MAPFILE` (one 0-based SOURCE index per TARGET vertex). Omit it when
there is none: gt is then impossible and age is null. Landmarks index the correspondence:
vertex ids for identity and map (TARGET ids), rows (0-based) for vts. Under --upsample auto
and --start auto, the second path of --basis {LB} runs in {registry.basis(DEFAULTS["basis"]).label}.

methods (--method) and their options: gt (C from the ground truth), no17 (Nogneng &
Ovsjanikov 2017: WKS and landmark heat-kernel descriptors), zoomout (NO17 at k0 or NO17's map
at k, --init, refined by ZoomOut up to k)
{methods}

A mesh whose other components are stray pieces (together at most {100 * STRAY_MAX_SHARE:g}% of
its vertices and of its area) is matched on its largest component, with one warning; ground
truth and landmarks are still given in the files' ids (pairs on a dropped vertex are left
out; a landmark there is an error). --largest-component keeps the largest whatever the others.

Several --basis and --method values match every basis with every method, computing each basis,
the LB eigenpairs and the descriptors once (as many LB eigenpairs as the workflow's LB stage, so
the maps are the workflow's). -o writes each map in the files' vertex ids, one 0-based SOURCE
index per TARGET vertex per line (-1 for a TARGET vertex dropped with a stray piece). stdout
has one JSON object per map, one per line, as each map is done: age (mean geodesic error on
SOURCE at the corresponded points, unit area); with --symmetry age_sym (against the mirrored
ground truth), age_up_to_sym (min of the two, the literature's error up to symmetry) and
mirrored (age_sym < age), else null; seconds (the bases it was the first to need, and its
matching), basis, method, k, n_source, n_target, map, the method's parameters, ...

example:
  pcgau match tr_reg_000.off tr_reg_007.off --basis pcgau lb --method gt no17 zoomout \\
      --correspondence identity identity --landmarks 500,1500,2500,3500,4500,5500 \\
      -o map_{{basis}}_{{method}}.txt
"""


INSPECT_HELP = """\
Print the datasets (shape, dtype) of an HDF5 artifact and its attributes: the parameters
that made it, the pcgau version and its inputs' digests.

example:
  pcgau inspect tr_reg_000_pcgau.h5
"""


def _subparser(sub, name, help, description):
    return sub.add_parser(
        name, help=help, description=description, formatter_class=argparse.RawDescriptionHelpFormatter
    )


def _basis_options(p, several=False):
    """``--basis`` (one, or with ``several`` one or more), ``--k`` and every registered basis's parameters."""
    if several:
        p.add_argument(
            "--basis",
            nargs="+",
            choices=registry.basis_names(),
            default=[DEFAULTS["basis"]],
            help="one basis or several, each matched with every --method (default: %(default)s)",
        )
    else:
        p.add_argument(
            "--basis",
            choices=registry.basis_names(),
            default=DEFAULTS["basis"],
            help="which basis (default: %(default)s)",
        )
    p.add_argument("--k", type=int, default=DEFAULTS["k"], help="number of atoms (default: %(default)s)")
    add_param_options(p, registry.bases())


def _largest_option(p):
    p.add_argument(
        "--largest-component",
        action="store_true",
        help="keep only the largest connected component, whatever the others (without it, stray pieces, "
        f"other components with at most {100 * STRAY_MAX_SHARE:g}%% of the vertices and of the area, are "
        "dropped with a warning, and larger ones are an error)",
    )
    p.add_argument(
        "--keep-scale",
        dest="mesh_scale",
        action="store_const",
        const="file",
        default="unit_area",
        help="keep each mesh's scale instead of scaling it to unit area (partial shapes written at the scale of "
        "the shape they were cut from, pcgau.synthetic.partial; the partial method reads their area ratio)",
    )
    p.add_argument(
        "--laplacian-neighbours",
        type=int,
        default=DEFAULTS["laplacian_neighbours"],
        help="a point cloud's mass and Laplacian: neighbours of robust-laplacian's local triangulations "
        "(default: %(default)s; a mesh ignores it; the neighbour graph of PC-GAU's Gaussians: --cloud-neighbours)",
    )


def _shown_values(values):
    return ", ".join(f"--{k.replace('_', '-')} {v}" for k, v in values.items())


def build_parser(commands):
    """The argument parser of ``pcgau`` and its subcommands; ``commands`` maps ``basis``,
    ``match`` and ``inspect`` to the functions that run them (:mod:`pcgau.cli`)."""
    parser = Parser(
        prog="pcgau",
        description="PC-GAU: functional bases and shape matching with functional maps.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"pcgau {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=Parser)

    p = _subparser(sub, "basis", "compute a basis of a mesh into an HDF5 artifact", basis_help())
    p.add_argument("mesh", metavar="MESH", help="mesh file (.off .ply .obj .stl .mat)")
    _basis_options(p)
    _largest_option(p)
    p.add_argument("-o", "--output", required=True, metavar="OUT.h5", help="artifact to write")
    p.set_defaults(run=commands["basis"])

    p = _subparser(sub, "match", "match two shapes, write the map, print a JSON summary", match_help())
    p.add_argument("source", metavar="SOURCE", help="source mesh M (the map's values are its vertex ids)")
    p.add_argument("target", metavar="TARGET", help="target mesh N (the map has one entry per vertex)")
    _basis_options(p, several=True)
    p.add_argument(
        "--method",
        nargs="+",
        choices=registry.method_names(),
        required=True,
        help="how C is estimated: one method or several (the bases and descriptors are computed once)",
    )
    add_param_options(p, registry.methods())
    _match_options(p)
    p.set_defaults(run=commands["match"])
    parser.commands = {"match": p}  # pcgau.cli.main sets a --preset's values as this parser's defaults

    p = _subparser(sub, "inspect", "print what an HDF5 artifact holds and its parameters", INSPECT_HELP)
    p.add_argument("file", metavar="FILE.h5", help="artifact written by pcgau or the workflow")
    p.set_defaults(run=commands["inspect"])
    return parser


def _match_options(p):
    """``pcgau match``'s ground truth, landmarks, evaluation and output."""
    p.add_argument(
        "--preset",
        choices=sorted(PRESETS),
        default=None,
        help="start from a named set of parameters instead of the defaults (options given still win): "
        + "; ".join(f"{name}: {_shown_values({**values, **BASIS_PRESETS[name]})}" for name, values in PRESETS.items()),
    )
    p.add_argument(
        "--correspondence",
        nargs=2,
        metavar=("SPEC_SOURCE", "SPEC_TARGET"),
        default=None,
        help="ground truth: 'identity identity', SOURCE.vts TARGET.vts, or 'map MAPFILE' (default: none)",
    )
    p.add_argument(
        "--symmetry",
        default=None,
        metavar="FILE",
        help="the mirrored ground truth, for the age up to symmetry: SOURCE.sym.vts (with two .vts files; paired "
        "with TARGET.vts) or, with identity, the mirror file (one 0-based vertex id per line) (default: none)",
    )
    p.add_argument(
        "--landmarks",
        type=landmark_list,
        default=None,
        metavar="I,J,...",
        help="NO17/ZoomOut landmarks, indices into the correspondence (default: none, WKS only)",
    )
    p.add_argument(
        "--evaluation-geodesics",
        choices=GEODESICS,
        default=DEFAULTS["evaluation_geodesics"],
        help="the geodesics of the age: along the edges (the paper's), heat method, exact (default: %(default)s)",
    )
    _largest_option(p)
    p.add_argument(
        "-o",
        "--output",
        default=None,
        metavar="MAP.txt",
        help="write the map here; for several maps a pattern with {basis} and {method}, e.g. map_{basis}_{method}.txt",
    )


# ----- the output paths (-o) ---------------------------------------------------------------------


def output_paths(pattern, bases, methods):
    """``{(basis, method): path}`` of ``-o``: a plain path for one map; for several bases a
    pattern with ``{basis}``, for several methods with ``{method}``; ``{}`` without ``-o``."""
    if not pattern:
        return {}
    missing = [f"{{{name}}}" for name, many in (("basis", bases), ("method", methods)) if len(many) > 1]
    missing = [field for field in missing if field not in pattern]
    if missing:
        raise InputError(
            "--output",
            f"{len(bases) * len(methods)} maps need {' and '.join(missing)} in the file name, "
            "e.g. -o map_{basis}_{method}.txt",
        )
    try:
        return {(b, m): pattern.format(basis=b, method=m) for b in bases for m in methods}
    except (KeyError, IndexError, ValueError):
        raise InputError("--output", f"bad pattern {pattern!r}: only {{basis}} and {{method}} may be used") from None


def check_output(path):
    """Refuse, before any computation, an output path that is a directory (the write would fail only
    at the end, after the work)."""
    if path and os.path.isdir(path):
        raise InputError(path, "is a directory; -o takes a file name (e.g. -o out/shape_pcgau.h5)")
    return path
