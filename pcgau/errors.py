"""The one exception the library raises for bad input, and the one warning for odd meshes.

Every check at a boundary (a file, a parameter, a correspondence) raises
:class:`InputError` with a one-line message that names the offending file or
parameter and the problem. The command line and the workflow print that line
and exit with code 2, without a traceback.

A mesh the method can use although it is unusual (vertices of a self-contact at one
position, non-manifold edges) is accepted with one :class:`MeshWarning`, a one-line
message of the same form; the command line prints it as ``pcgau: warning: <file>: ...``.
What is only worth saying (a mesh file without faces, read as a point cloud) is a
:class:`MeshNote`, printed as ``pcgau note: <file>: ...``.
"""

import contextlib
import numbers
import sys
import warnings

import numpy as np


def counted(n, noun, plural=None):
    """``n`` and the noun, singular for one: ``counted(1, "pair")`` is "1 pair", ``counted(2,
    "vertex", "vertices")`` "2 vertices" (messages and labels that count)."""
    n = int(n)
    return f"{n} {noun if n == 1 else (plural or noun + 's')}"


class InputError(ValueError):
    """Bad input: the message is one line naming the file (or parameter) and the problem."""

    def __init__(self, what, problem):
        self.what = str(what)
        self.problem = str(problem)
        super().__init__(f"{self.what}: {self.problem}")


class MeshWarning(UserWarning):
    """A mesh accepted as is with something unusual: one line naming the file (or the
    mesh's label) and what was accepted. Filter it like any warning
    (``warnings.simplefilter("ignore", MeshWarning)``)."""

    def __init__(self, what, problem=None):
        self.what = str(what) if problem is not None else ""
        self.problem = str(problem if problem is not None else what)
        super().__init__(f"{self.what}: {self.problem}" if self.what else self.problem)


class MeshNote(MeshWarning):
    """A :class:`MeshWarning` that is only a note: the input is fine, but read in a way worth one
    line (a ``.off``/``.ply``/``.obj`` file without faces, read as a point cloud). Printed as
    ``pcgau note: <file>: <what>``; filtered with the warnings (it is one)."""


#: the prefix of a :class:`MeshNote`'s line on stderr (the command line and the workflow)
NOTE_PREFIX = "pcgau note: "


@contextlib.contextmanager
def one_line_warnings():
    """Print each :class:`MeshWarning` once as ``pcgau: warning: <file>: <what>`` on stderr
    (a :class:`MeshNote` as ``pcgau note: <file>: <what>``), not as Python's two-line warning;
    other warnings as usual."""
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
                prefix = NOTE_PREFIX if issubclass(category, MeshNote) else "pcgau: warning: "
                print(f"{prefix}{text}", file=sys.stderr, flush=True)

        warnings.showwarning = show_one_line
        yield


def run_tool(prog, body):
    """Run ``body()`` for a command-line tool of the package (``pcgau.cli`` has its own main): its
    :class:`InputError` as the one line ``<prog>: error: <file>: <problem>`` on stderr and exit
    code 2, its mesh warnings one line each (:func:`one_line_warnings`); else ``body()``'s code."""
    try:
        with one_line_warnings():
            return body() or 0
    except InputError as exc:
        print(f"{prog}: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2


def warn_mesh(what, problem, category=MeshWarning):
    """Warn ``category`` (:class:`MeshWarning` or :class:`MeshNote`) ``what: problem``,
    attributed to the first caller outside pcgau (the user's line, not ours)."""
    frame, level = sys._getframe(1), 2  # warn_mesh's caller is level 2 of warnings.warn here
    while frame is not None and frame.f_globals.get("__name__", "").startswith("pcgau."):
        frame, level = frame.f_back, level + 1
    warnings.warn(category(what, problem), stacklevel=level)


def check_positive_int(name, value, upper=None, upper_name=None):
    """Validate an integer parameter ``1 <= value (<= upper)``; return it as int.

    Integers and integral floats (``60.0``) are accepted; ``None``, strings, booleans and
    fractional or non-finite numbers are refused."""
    if (
        isinstance(value, (bool, np.bool_))
        or not isinstance(value, (numbers.Integral, numbers.Real))
        or not float(value).is_integer()
    ):
        raise InputError(name, f"must be a positive integer, got {value!r}")
    value = int(value)
    if value < 1:
        raise InputError(name, f"must be a positive integer, got {value}")
    if upper is not None and value > upper:
        raise InputError(name, f"{name}={value} exceeds {upper_name or 'the limit'} ({upper})")
    return value


MAX_COORDINATE = 1e50
"""The largest coordinate (in absolute value) a shape may have: its triangles' areas take fourth
powers of the coordinates (in a norm of a cross product), which overflow past about 1e77."""


def check_finite_coordinates(label, V):
    """Raise :class:`InputError` naming ``label`` if a row of ``V`` (n, 3), a mesh's vertices or a
    cloud's points, has a NaN or infinite coordinate, or one beyond :data:`MAX_COORDINATE` (a
    corrupted file's; its areas and distances would overflow): how many, and the first. Returns None."""
    bad = ~np.isfinite(V).all(axis=1)
    if bad.any():
        raise InputError(
            label,
            f"NaN or infinite coordinates at {counted(bad.sum(), 'vertex', 'vertices')} (first: {int(np.argmax(bad))})",
        )
    huge = (np.abs(V) > MAX_COORDINATE).any(axis=1)
    if huge.any():
        first = int(np.argmax(huge))
        raise InputError(
            label,
            f"coordinates beyond 1e50 in absolute value at {counted(huge.sum(), 'vertex', 'vertices')} "
            f"(first: {first}, {float(np.abs(V[first]).max()):.3g}): its areas and distances would overflow",
        )
