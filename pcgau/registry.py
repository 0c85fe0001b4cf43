"""The bases and matching methods this package knows, in one place: names, labels, parameters.

Every basis and method is an entry here; the pipeline's dispatch, the command line's choices and
the workflow's slugs and memory estimates are read from these entries. A new basis is one
function and one :func:`register_basis` call::

    def random_basis(shape, k, seed=0):          # (n, k) atoms, A-orthonormal
        ...

    register_basis(Basis("rand", "random", "tab:green", random_basis,
                         params=(Param("seed", 0, "random seed"),)))

The parameter defaults of the paper are in :data:`DEFAULTS` and nowhere else in the Python
code (``config/config.yaml`` and ``config/schema.yaml`` repeat them; a test checks that they
agree with this module).

Plug-ins: the modules (or ``.py`` files) named in the environment variable ``PCGAU_PLUGINS``
(separated by ``,``) are imported the first time the registry is read, so that a basis or
method they register is known to every process of a run: the command line, the Snakefile
and each workflow job (which inherit the environment)::

    PCGAU_PLUGINS=my_bases.py snakemake -c2 --config 'bases={my_basis: {}}'
"""

import contextlib
import importlib
import importlib.util
import math
import os
import re
from dataclasses import dataclass
from typing import Callable

from .errors import InputError, check_positive_int
from .sampling import METHODS as SAMPLINGS

# The paper's parameters: basis size k; PC-GAU's q Gaussians of amplitude sigma (unit area),
# normalized, centred by Euclidean farthest point sampling; NO17 from 200 LB eigenpairs with 5
# ICP passes; ZoomOut from NO17 at k0=20, upsampled in the basis itself.
DEFAULTS = {
    "k": 60,
    "q": 1000,
    "sigma": 0.05,
    "normalize": True,
    "sampling": "euclidean",
    "k0": 20,
    "icp": 5,
    "n_lb_descr": 200,
    "upsample": "own",
    "final_iters": 10,
    "basis": "pcgau",
    "reference": "lb",
    # the variants of pcgau.variants: the multi-amplitude dictionary, the LB + PC-GAU hybrid
    "sigmas": (0.02, 0.05, 0.1),
    "k_lb": 30,
    # pcgau_auto (pcgau.auto): the amplitudes it tries, geometric from sigma_min to sigma_max
    "sigma_min": 0.005,
    "sigma_max": 0.16,
    "steps": 11,
}
"""Besides the parameters: ``basis``, the basis of the command line and the library when none is
named, and ``reference``, the basis that the workflow's relative errors are computed against."""

LB = "lb"
"""The Laplace-Beltrami basis: NO17's descriptors are built from its eigenpairs, and ZoomOut's
``upsample: lb`` path runs in it, whatever bases are compared."""

UPSAMPLE = ("own", LB, "auto")
"""ZoomOut's paths from k0 to k: in the basis itself (the paper), in LB, or both (see
:func:`pcgau.pipeline.match`)."""

PLUGINS_ENV = "PCGAU_PLUGINS"


@dataclass(frozen=True)
class Param:
    """A parameter of a basis or method: its name, default and meaning.

    ``config`` is its key path in the workflow config (``("bases", "pcgau", "q")``), or None
    when the workflow does not expose it; ``choices`` lists the allowed values of a categorical one;
    ``check`` is ``value -> problem or None``, beyond the checks of the default's type (see
    :meth:`parse`).
    """

    name: str
    default: object
    help: str = ""
    config: tuple = None
    choices: tuple = None
    check: Callable = None

    def parse(self, value, key=None):
        """``value`` checked against this parameter and converted to its type.

        The type is the default's: a bool must be a bool, an int an integer (``2.0`` is 2), a
        float a number (finite, unless ``check`` says otherwise), a tuple a non-empty list of
        numbers (a tuple of floats); with ``choices`` the value must be one of them. Raises
        :class:`InputError` (``key``, default the name) naming the value.
        """
        key = key or self.name
        problem = None
        if self.choices is not None:
            if value not in self.choices:
                problem = f"must be one of {', '.join(map(str, self.choices))}, got {value!r}"
        elif isinstance(self.default, tuple):
            if (
                isinstance(value, (list, tuple))
                and value
                and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
            ):
                value = tuple(float(v) for v in value)
            else:
                problem = f"must be a non-empty list of numbers, got {value!r}"
        elif isinstance(self.default, bool):
            if not isinstance(value, bool):
                problem = f"must be true or false, got {value!r}"
        elif isinstance(self.default, int):
            ok = (
                not isinstance(value, bool)
                and isinstance(value, (int, float))
                and math.isfinite(value)
                and float(value).is_integer()
            )
            problem = None if ok else f"must be an integer, got {value!r}"
            value = int(value) if ok else value
        elif isinstance(self.default, float):
            ok = not isinstance(value, bool) and isinstance(value, (int, float))
            problem = None if ok else f"must be a number, got {value!r}"
            value = float(value) if ok else value
            if ok and self.check is None and not math.isfinite(value):
                problem = f"must be a finite number, got {value}"
        if problem is None and self.check is not None:
            problem = self.check(value)
        if problem:
            raise InputError(key, problem)
        return value


def _param(name, help, config=None, choices=None):
    return Param(name, DEFAULTS[name], help, config, choices)


def fmt_number(x):
    """A number as it appears in file names: ``0.05``, ``1e-05``, ``1000`` (6 significant digits)."""
    return format(float(x), ".6g")


@dataclass(frozen=True)
class Basis:
    """A functional basis.

    compute : ``(shape, k, **params) -> Phi (n, k)``, orthonormal in ``shape.mass``, on a
        :class:`pcgau.shape.Shape`; may also take ``workers=`` (thread count)
    params : its :class:`Param` besides k
    slug : ``params dict -> str``, the file-name slug (default: the name); ``parse_slug`` is its
        inverse (``str -> params dict``, or None when the string is not this basis's slug) and
        ``slug_re`` the regex of its slugs (a workflow wildcard constraint)
    check : ``(shape, k, path, **params)``: raise :class:`InputError` before a long computation
        when the parameters do not fit the mesh ``path`` (default: k below the vertex count)
    memory : ``(n, k, **params) -> MB`` a job needs beyond the Python process, for an n-vertex
        mesh (the workflow passes ``q``); default 30 n k float64
    needs_lb : it uses the LB eigenpairs (``shape.lb``); the workflow fills them from the
        shape's LB file
    needs_geodesics : its atoms come from the geodesic distances of every vertex to ``q``
        farthest-point centres (a parameter ``q``); the workflow computes those once per mesh
        and q and calls ``from_geodesics``
    from_geodesics : ``(shape, D (n, q), centers (q,), k, **params) -> Phi`` (with
        ``needs_geodesics``)
    extras : ``(shape, k) -> dict`` of datasets stored beside the atoms by ``pcgau basis`` and
        the workflow
    summary : the parameters shown in the command line's progress and JSON output
    k_limit : ``params -> (largest k, why)`` when the parameters bound the number of atoms
        (PC-GAU: ``(q, "q=1000: a PC-GAU basis has at most q atoms")``), else None
    n_limit : ``(k, params) -> (name, value)``: a mesh needs more than ``value`` vertices, a
        bound set by the parameter ``name`` (default ``("k", k)``)
    threads : the threads a workflow job of this basis uses
    """

    name: str
    label: str
    color: str
    compute: Callable
    params: tuple = ()
    slug: Callable = None
    parse_slug: Callable = None
    slug_re: str = None
    check: Callable = None
    memory: Callable = None
    needs_geodesics: bool = False
    needs_lb: bool = False
    from_geodesics: Callable = None
    extras: Callable = None
    summary: tuple = ()
    k_limit: Callable = None
    n_limit: Callable = None
    threads: int = 1

    @property
    def defaults(self):
        return {p.name: p.default for p in self.params}

    def file_slug(self, params=None):
        """The file-name slug of this basis with ``params`` (defaults filled in)."""
        return self.slug(dict(self.defaults, **(params or {}))) if self.slug else self.name

    def from_slug(self, slug):
        """Params dict of ``slug`` if it is one of this basis's slugs, else None."""
        if self.parse_slug:
            return self.parse_slug(slug)
        return {} if slug == self.name else None

    def wildcard(self):
        return self.slug_re or re.escape(self.name)

    def validate(self, shape, k, path, **params):
        if self.check:
            return self.check(shape, k, path, **params)
        check_positive_int("k", k, shape.n - 1, f"the number of vertices of {path} minus one")

    def memory_mb(self, n, k, **params):
        return self.memory(n, k, **params) if self.memory else 30 * n * k * 8e-6

    @property
    def grid_params(self):
        """The parameters the workflow config sets (``bases.<name>.<param>``), in order."""
        return tuple(p for p in self.params if p.config)

    def vertex_bound(self, k, params):
        """``(name, value)``: a mesh needs more than ``value`` vertices (see ``n_limit``)."""
        return self.n_limit(k, params) if self.n_limit else ("k", k)


@dataclass(frozen=True)
class Method:
    """A way of estimating the functional map C and the point-wise map of a pair.

    run : ``(M, N, Phi_M, Phi_N, k, corr, landmarks, descriptors, alt, **params) -> C, p2p``
        (see :func:`pcgau.pipeline.match`; a method ignores the inputs it does not use)
    needs_gt : needs the ground-truth correspondence
    needs_descriptors : needs NO17's descriptors (so ``n_lb_descr`` LB eigenpairs and, in the
        workflow, landmarks)
    run_sizes : optional ``(M, N, Phi_M, Phi_N, ks, corr, ...) -> [(C, p2p) per k]``, the maps
        of ``run`` at several k from shared work (see :func:`pcgau.pipeline.match_sizes`);
        without it each k is a call of ``run``
    """

    name: str
    label: str
    run: Callable
    params: tuple = ()
    needs_gt: bool = False
    needs_descriptors: bool = False
    run_sizes: Callable = None

    @property
    def defaults(self):
        return {p.name: p.default for p in self.params}

    def param(self, name):
        return next(p for p in self.params if p.name == name)


_BASES = {}
_METHODS = {}
_PLUGINS = {"loaded": False}


def load_plugins():
    """Import the modules and files named in ``PCGAU_PLUGINS`` (once per process); an entry that
    fails to import is an :class:`InputError` naming it."""
    if _PLUGINS["loaded"]:
        return
    _PLUGINS["loaded"] = True  # before importing: a plug-in may read the registry
    for entry in filter(None, (e.strip() for e in os.environ.get(PLUGINS_ENV, "").split(","))):
        try:
            if entry.endswith(".py"):
                name = "pcgau_plugin_" + re.sub(r"\W", "_", os.path.splitext(os.path.basename(entry))[0])
                spec = importlib.util.spec_from_file_location(name, entry)
                if spec is None or not os.path.isfile(entry):
                    raise ImportError("no such file")
                module = importlib.util.module_from_spec(spec)
                spec.loader.exec_module(module)
            else:
                importlib.import_module(entry)
        except Exception as exc:  # any failure of the plug-in's own code, said on one line
            raise InputError(PLUGINS_ENV, f"cannot import {entry}: {type(exc).__name__}: {exc}") from None


def register_basis(basis):
    """Add a :class:`Basis` (its name must be new); returns it."""
    return _register(_BASES, basis, "basis")


def register_method(method):
    """Add a :class:`Method` (its name must be new); returns it."""
    return _register(_METHODS, method, "method")


def _register(table, entry, kind):
    if not re.fullmatch(r"[a-z][a-z0-9_]*", entry.name) or entry.name in table:
        raise ValueError(f"{kind} name {entry.name!r} must be new, lower-case letters, digits and '_'")
    table[entry.name] = entry
    return entry


def unregister(name):
    """Remove the basis or method ``name``."""
    (_BASES if name in _BASES else _METHODS).pop(name)


@contextlib.contextmanager
def registered(entry):
    """Register a :class:`Basis` or :class:`Method` for the duration of a ``with`` block."""
    (register_basis if isinstance(entry, Basis) else register_method)(entry)
    try:
        yield entry
    finally:
        unregister(entry.name)


def basis_names():
    load_plugins()
    return tuple(_BASES)


def method_names():
    load_plugins()
    return tuple(_METHODS)


def basis(name):
    """The :class:`Basis` ``name``; an unknown name is an :class:`InputError`."""
    load_plugins()
    if name not in _BASES:
        raise InputError("basis", f"unknown basis {name!r}; choose one of {', '.join(_BASES)}")
    return _BASES[name]


def method(name):
    """The :class:`Method` ``name``; an unknown name is an :class:`InputError`."""
    load_plugins()
    if name not in _METHODS:
        raise InputError("method", f"unknown method {name!r}; choose one of {', '.join(_METHODS)}")
    return _METHODS[name]


def bases():
    load_plugins()
    return tuple(_BASES.values())


def methods():
    load_plugins()
    return tuple(_METHODS.values())


def param_names():
    """Every parameter name declared by a registered basis."""
    load_plugins()
    return {p.name for b in _BASES.values() for p in b.params}


# ----- PC-GAU and LB ----------------------------------------------------------------------------

MB = 8e-6  # one float64 in MB


def _pcgau(
    shape,
    k,
    q=DEFAULTS["q"],
    sigma=DEFAULTS["sigma"],
    normalize=DEFAULTS["normalize"],
    sampling=DEFAULTS["sampling"],
    workers=None,
):
    from .bases import pc_gau_basis

    return pc_gau_basis(
        shape.V, shape.F, shape.mass, q=q, sigma=sigma, k=k, normalize=normalize, sampling=sampling, workers=workers
    )


def _pcgau_from_geodesics(
    shape, D, centers, k, q=DEFAULTS["q"], sigma=DEFAULTS["sigma"], normalize=DEFAULTS["normalize"], **_
):
    from .bases import pc_gau_from_geodesics

    return pc_gau_from_geodesics(D, shape.mass, sigma, k, normalize, centers)


def positive_int(value):
    """A :attr:`Param.check`: None, or the problem of an integer below 1."""
    return None if value >= 1 else f"must be a positive integer, got {value}"


def positive_finite(value):
    """A :attr:`Param.check`: None, or the problem of a number that is not > 0 and finite."""
    return None if value > 0 and math.isfinite(value) else f"must be > 0 and finite, got {value}"


def _pcgau_check(shape, k, path, q=DEFAULTS["q"], sigma=DEFAULTS["sigma"], **_):
    from .bases import check_sigma

    check_positive_int("q", q, shape.n, f"the number of vertices of {path}")
    check_positive_int("k", k, q, "q, the number of Gaussians")
    check_sigma(sigma, shape.n, q)


def _pcgau_slug(p):
    return f"pcgau_q{p['q']}_s{fmt_number(p['sigma'])}_n{int(p['normalize'])}"


def _pcgau_parse(slug):
    m = re.fullmatch(r"pcgau_q(\d+)_s([0-9][0-9.e+-]*)_n([01])", slug)
    return {"q": int(m.group(1)), "sigma": float(m.group(2)), "normalize": m.group(3) == "1"} if m else None


register_basis(
    Basis(
        "pcgau",
        "PC-GAU",
        "tab:red",
        _pcgau,
        params=(
            Param(
                "q", DEFAULTS["q"], "number of Gaussians, 1 <= k <= q <= n", ("bases", "pcgau", "q"), check=positive_int
            ),
            Param(
                "sigma",
                DEFAULTS["sigma"],
                "Gaussian amplitude, > 0, for unit area",
                ("bases", "pcgau", "sigma"),
                check=positive_finite,
            ),
            _param("normalize", "normalize the Gaussians in the mesh inner product", ("bases", "pcgau", "normalize")),
            _param("sampling", "how the q centres are chosen", None, SAMPLINGS),
        ),
        slug=_pcgau_slug,
        parse_slug=_pcgau_parse,
        slug_re=r"pcgau_q\d+_s[0-9][0-9.e+-]*_n[01]",
        check=_pcgau_check,
        needs_geodesics=True,
        from_geodesics=_pcgau_from_geodesics,
        summary=("q", "sigma"),
        k_limit=lambda p: (p["q"], f"q={p['q']}: a PC-GAU basis has at most q atoms"),
        n_limit=lambda k, p: ("q", p["q"]),
        threads=2,
        # float32 D, the float64 Gaussians; the Gram matrix
        memory=lambda n, k, q=DEFAULTS["q"], **_: 2 * n * q * MB + 3 * q * q * MB,
    )
)

register_basis(
    Basis(
        LB,
        "LB",
        "tab:blue",
        lambda shape, k: shape.lb(k)[1],
        extras=lambda shape, k: {"evals": shape.lb(k)[0]},
        memory=lambda n, k, **_: 30 * n * k * MB,
    )
)  # shift-invert factorization and Lanczos vectors


# ----- matching methods --------------------------------------------------------------------------


def _in_pipeline(name):
    """``pcgau.pipeline.<name>``, imported when first called (the pipeline imports this module)."""

    def run(*args, **kwargs):
        from . import pipeline

        return getattr(pipeline, name)(*args, **kwargs)

    run.__name__ = run.__qualname__ = name
    run.__doc__ = f"See :func:`pcgau.pipeline.{name}`."
    return run


_ICP = _param("icp", "NO17's ICP passes", ("no17", "icp"))
_NLB = _param("n_lb_descr", "LB eigenpairs behind the WKS and heat-kernel descriptors", ("no17", "n_lb"))

register_method(Method("gt", "GT", _in_pipeline("run_gt"), needs_gt=True))
register_method(Method("no17", "NO17", _in_pipeline("run_no17"), params=(_ICP, _NLB), needs_descriptors=True))
register_method(
    Method(
        "zoomout",
        "ZoomOut",
        _in_pipeline("run_zoomout"),
        needs_descriptors=True,
        run_sizes=_in_pipeline("run_zoomout_sizes"),
        params=(
            _param("k0", "size of the initial NO17 map", ("zoomout", "k0")),
            _ICP,
            _NLB,
            _param("upsample", "where NO17 and the upsampling from k0 to k run", ("zoomout", "upsample"), UPSAMPLE),
            _param("final_iters", "fixed-size iterations in the basis after the LB upsampling"),
        ),
    )
)


# ----- bases built on PC-GAU (their own module, registered like a plug-in) ------------------------

from . import variants, auto  # noqa: E402,F401,I001  (register pcgau_multi and hybrid, then pcgau_auto)
