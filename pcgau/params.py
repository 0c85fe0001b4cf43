"""A parameter, declared once (:class:`Param`): its name, default, meaning and checks.

From one declaration come its value check (:meth:`Param.parse`), its command-line option
(:attr:`Param.flag`, ``pcgau.cli``), its workflow config key and JSON schema
(:meth:`Param.schema`, ``pcgau.workflow.schema``) and, for a basis, its part of the file-name
slug (:meth:`Param.slug_text`, with the regex and parser of that part). One name everywhere:
the config key is the Python keyword, and the option is the same word with ``-`` for ``_``.
"""

import math
import re
from collections.abc import Callable
from dataclasses import dataclass

from .errors import InputError

UNSIGNED_RE = r"\d+(?:\.\d+)?(?:e[+-]\d+)?"  # a number as fmt_number writes it
FLOAT_RE = "-?" + UNSIGNED_RE


def fmt_number(x):
    """A number as it appears in file names: ``0.05``, ``1e-05``, ``1000`` (6 significant digits)."""
    return format(float(x), ".6g")


def positive_int(value):
    """A :attr:`Param.check`: None, or the problem of an integer below 1."""
    return None if value >= 1 else f"must be a positive integer, got {value}"


def positive_finite(value):
    """A :attr:`Param.check`: None, or the problem of a number that is not > 0 and finite."""
    return None if value > 0 and math.isfinite(value) else f"must be > 0 and finite, got {value}"


@dataclass(frozen=True)
class Param:
    """A parameter of a basis, method or metric: its name, default and meaning.

    ``config`` is its key path in the workflow config (``("bases", "pcgau", "q")``), or None
    when the workflow does not expose it; ``choices`` lists the allowed values of a categorical
    one; ``check`` is ``value -> problem or None``, beyond the checks of the default's type (see
    :meth:`parse`); ``slug`` is the text before its value in a basis's file-name slug (default
    ``_<name>``; ``_s`` gives ``..._s0.05``); ``slug_default`` False leaves it out of the slug
    at its default value (a parameter added later: the files named before keep their names).
    """

    name: str
    default: object
    help: str = ""
    config: tuple = None
    choices: tuple = None
    check: Callable = None
    slug: str = None
    slug_default: bool = True
    words: tuple = ()

    def parse(self, value, key=None):
        """``value`` checked against this parameter and converted to its type.

        The type is the default's: a bool must be a bool, an int an integer (``2.0`` is 2) or
        one of ``words``, a float a number (finite, unless ``check`` says otherwise), a tuple a
        non-empty list of numbers (a tuple of floats); with ``choices`` the value must be one of
        them. ``check`` sees the numbers, not the words. Raises
        :class:`InputError` (``key``, default the name) naming the value.
        """
        if value in self.words:
            return value
        value, problem = _typed(self, value)
        if problem is None and self.check is not None:
            problem = self.check(value)
        if problem:
            raise InputError(key or self.name, problem)
        return value

    @property
    def type_sample(self):
        """A value of the parameter's type: its default, or 0 when the default is one of ``words``."""
        return 0 if self.default in self.words else self.default

    @property
    def flag(self):
        """Its command-line option: ``--name`` (``_`` as ``-``), or ``--no-name`` for a bool
        that is on by default."""
        word = self.name.replace("_", "-")
        return f"--no-{word}" if self.default is True else f"--{word}"

    # ----- the file-name slug of a basis ---------------------------------------------------
    @property
    def slug_prefix(self):
        return f"_{self.name}" if self.slug is None else self.slug

    def slug_text(self, value):
        """The parameter's part of a slug: its prefix and its value (bools 0/1, numbers at 6
        significant digits, lists joined by ``-``); empty at the default without ``slug_default``."""
        if not self.slug_default and value == self.default:
            return ""
        return self.slug_prefix + _text(value)

    def slug_regex(self, group=False):
        """The regex of this parameter's part of a slug (the value a group with ``group``)."""
        value = f"({self.value_regex()})" if group else self.value_regex()
        part = re.escape(self.slug_prefix) + value
        return part if self.slug_default else f"(?:{part})?"

    def value_regex(self):
        """The regex of the values :meth:`slug_text` writes."""
        d = self.type_sample
        if self.choices is not None:
            written = [c for c in self.choices if self.slug_default or c != self.default]
            return "(?:" + "|".join(re.escape(_text(c)) for c in written) + ")"
        if isinstance(d, bool):
            return "[01]"
        if isinstance(d, int):
            return "(?:" + "|".join([r"\d+", *map(re.escape, self.words)]) + ")"
        if isinstance(d, tuple):
            return f"{FLOAT_RE}(?:-{FLOAT_RE})*"
        if isinstance(d, float):
            return FLOAT_RE
        return r"[A-Za-z0-9.+]+"

    def from_text(self, text):
        """The value of a slug part (the inverse of :meth:`slug_text`, to 6 significant digits;
        None, a part left out, is the default)."""
        d = self.type_sample
        if text is None:
            return self.default
        if self.choices is not None:
            return next(c for c in self.choices if _text(c) == text)
        if isinstance(d, bool):
            return text == "1"
        if isinstance(d, int):
            return text if text in self.words else int(text)
        if isinstance(d, tuple):
            return tuple(float(t) for t in re.findall(UNSIGNED_RE, text))  # (lists of positive numbers)
        return float(text) if isinstance(d, float) else text

    # ----- the workflow config's JSON schema -----------------------------------------------
    def schema(self, grid=False):
        """The JSON schema of this parameter's config value, with its description and default.

        With ``grid``, a value or a list of values (a basis's parameter); its default is then
        only in the description: a basis's block may be ``false``, which Snakemake's
        ``set_default`` cannot fill, and the plan fills the grid's defaults itself."""
        one = _schema_of(self)
        default = list(self.default) if isinstance(self.default, tuple) else self.default
        if grid:
            return {"anyOf": [one, _list_of(one, self)], "description": f"{self.help} (default: {default})"}
        return dict(one, description=self.help, default=default)


def _text(value):
    if isinstance(value, bool):
        return str(int(value))
    if isinstance(value, (list, tuple)):
        return "-".join(fmt_number(v) for v in value)
    if isinstance(value, float):
        return fmt_number(value)
    return str(value)


def _typed(param, value):
    """``(value converted to the default's type, problem or None)``."""
    d = param.type_sample
    if param.choices is not None:
        return (
            value,
            None if value in param.choices else f"must be one of {', '.join(map(str, param.choices))}, got {value!r}",
        )
    if isinstance(d, tuple):
        ok = isinstance(value, (list, tuple)) and value and all(_is_number(v) for v in value)
        return (
            (tuple(float(v) for v in value), None)
            if ok
            else (value, f"must be a non-empty list of numbers, got {value!r}")
        )
    if isinstance(d, bool):
        return value, None if isinstance(value, bool) else f"must be true or false, got {value!r}"
    if isinstance(d, int):
        ok = _is_number(value) and math.isfinite(value) and float(value).is_integer()
        what = " or ".join(["an integer", *param.words])
        return (int(value), None) if ok else (value, f"must be {what}, got {value!r}")
    if isinstance(d, float):
        if not _is_number(value):
            return value, f"must be a number, got {value!r}"
        value = float(value)
        finite = param.check is not None or math.isfinite(value)
        return value, None if finite else f"must be a finite number, got {value}"
    return value, None


def _is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _schema_of(param):
    d = param.type_sample
    if param.choices is not None:
        return {"enum": list(param.choices)}
    if isinstance(d, bool):
        return {"type": "boolean"}
    if isinstance(d, int):
        return {"anyOf": [{"type": "integer"}, {"enum": list(param.words)}]} if param.words else {"type": "integer"}
    if isinstance(d, float):
        return {"type": "number"}
    if isinstance(d, tuple):
        return {"type": "array", "items": {"type": "number"}, "minItems": 1}
    return {"type": "string"}


def _list_of(one, param):
    if isinstance(param.default, tuple):  # a grid of lists: a list of lists
        return {"type": "array", "items": one, "minItems": 1}
    return {"type": "array", "items": one, "minItems": 1, "uniqueItems": True}
