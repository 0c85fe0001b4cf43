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
"""

import contextlib
import re
from dataclasses import dataclass
from typing import Callable

from .errors import InputError, check_positive_int
from .sampling import METHODS as SAMPLINGS

# The paper's parameters: basis size k; PC-GAU's q Gaussians of amplitude sigma (unit area),
# normalized, centred by Euclidean farthest point sampling; NO17 from 200 LB eigenpairs with 5
# ICP passes; ZoomOut from NO17 at k0=20, upsampled in the basis itself.
DEFAULTS = {"k": 60, "q": 1000, "sigma": 0.05, "normalize": True, "sampling": "euclidean",
            "k0": 20, "icp": 5, "n_lb_descr": 200, "upsample": "own", "final_iters": 10}


@dataclass(frozen=True)
class Param:
    """A parameter of a basis or method: its name, default and meaning.

    ``config`` is its key path in the workflow config (``("bases", "pcgau", "q")``), or None
    when the workflow does not expose it; ``choices`` lists the allowed values of a categorical one.
    """

    name: str
    default: object
    help: str = ""
    config: tuple = None
    choices: tuple = None


def _param(name, help, config=None, choices=None):
    return Param(name, DEFAULTS[name], help, config, choices)


def fmt_number(x):
    """A number as it appears in file names: ``0.05``, ``1e-05``, ``1000`` (6 significant digits)."""
    return format(float(x), ".6g")


@dataclass(frozen=True)
class Basis:
    """A functional basis.

    compute : ``(shape, k, **params) -> Phi (n, k)``, orthonormal in ``shape.mass``, on a
        :class:`pcgau.pipeline.Shape`; may also take ``workers=`` (thread count)
    params : its :class:`Param` besides k
    slug : ``params dict -> str``, the file-name slug (default: the name); ``parse_slug`` is its
        inverse (``str -> params dict``, or None when the string is not this basis's slug) and
        ``slug_re`` the regex of its slugs (a workflow wildcard constraint)
    check : ``(shape, k, path, **params)``: raise :class:`InputError` before a long computation
        when the parameters do not fit the mesh ``path`` (default: k below the vertex count)
    memory : ``(n, k, **params) -> MB`` a job needs beyond the Python process, for an n-vertex
        mesh (the workflow passes ``q``); default 30 n k float64
    extras : ``(shape, k) -> dict`` of datasets stored beside the atoms by ``pcgau basis``
    summary : the parameters shown in the command line's progress and JSON output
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
    extras: Callable = None
    summary: tuple = ()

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


@dataclass(frozen=True)
class Method:
    """A way of estimating the functional map C and the point-wise map of a pair.

    run : ``(M, N, Phi_M, Phi_N, k, corr, landmarks, descriptors, alt, **params) -> C, p2p``
        (see :func:`pcgau.pipeline.match`; a method ignores the inputs it does not use)
    needs_gt : needs the ground-truth correspondence
    needs_descriptors : needs NO17's descriptors (so ``n_lb_descr`` LB eigenpairs and, in the
        workflow, landmarks)
    """

    name: str
    label: str
    run: Callable
    params: tuple = ()
    needs_gt: bool = False
    needs_descriptors: bool = False

    @property
    def defaults(self):
        return {p.name: p.default for p in self.params}

    def param(self, name):
        return next(p for p in self.params if p.name == name)


_BASES = {}
_METHODS = {}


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
    return tuple(_BASES)


def method_names():
    return tuple(_METHODS)


def basis(name):
    """The :class:`Basis` ``name``; an unknown name is an :class:`InputError`."""
    if name not in _BASES:
        raise InputError("basis", f"unknown basis {name!r}; choose one of {', '.join(_BASES)}")
    return _BASES[name]


def method(name):
    """The :class:`Method` ``name``; an unknown name is an :class:`InputError`."""
    if name not in _METHODS:
        raise InputError("method", f"unknown method {name!r}; choose one of {', '.join(_METHODS)}")
    return _METHODS[name]


def bases():
    return tuple(_BASES.values())


def methods():
    return tuple(_METHODS.values())


def param_names():
    """Every parameter name declared by a registered basis."""
    return {p.name for b in _BASES.values() for p in b.params}


# ----- PC-GAU and LB ----------------------------------------------------------------------------

MB = 8e-6  # one float64 in MB


def _pcgau(shape, k, q=DEFAULTS["q"], sigma=DEFAULTS["sigma"], normalize=DEFAULTS["normalize"],
           sampling=DEFAULTS["sampling"], workers=None):
    from .bases import pc_gau_basis

    return pc_gau_basis(shape.V, shape.F, shape.mass, q=q, sigma=sigma, k=k, normalize=normalize,
                        sampling=sampling, workers=workers)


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


register_basis(Basis(
    "pcgau", "PC-GAU", "tab:red", _pcgau,
    params=(_param("q", "number of Gaussians, 1 <= k <= q <= n", ("bases", "pcgau", "q")),
            _param("sigma", "Gaussian amplitude, > 0, for unit area", ("bases", "pcgau", "sigma")),
            _param("normalize", "normalize the Gaussians in the mesh inner product", ("bases", "pcgau", "normalize")),
            _param("sampling", "how the q centres are chosen", None, SAMPLINGS)),
    slug=_pcgau_slug, parse_slug=_pcgau_parse, slug_re=r"pcgau_q\d+_s[0-9][0-9.e+-]*_n[01]",
    check=_pcgau_check, needs_geodesics=True, summary=("q", "sigma"),
    # float32 D, the float64 Gaussians; the Gram matrix
    memory=lambda n, k, q=DEFAULTS["q"], **_: 2 * n * q * MB + 3 * q * q * MB))

register_basis(Basis(
    "lb", "LB", "tab:blue", lambda shape, k: shape.lb(k)[1],
    extras=lambda shape, k: {"evals": shape.lb(k)[0]},
    memory=lambda n, k, **_: 30 * n * k * MB))  # shift-invert factorization and Lanczos vectors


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
register_method(Method(
    "zoomout", "ZoomOut", _in_pipeline("run_zoomout"), needs_descriptors=True,
    params=(_param("k0", "size of the initial NO17 map", ("zoomout", "k0")), _ICP, _NLB,
            _param("upsample", "where NO17 and the upsampling from k0 to k run", ("zoomout", "upsample"), ("own", "lb", "auto")),
            _param("final_iters", "fixed-size iterations in the basis after the LB upsampling"))))
