"""The checks of the workflow's config that a schema cannot make, and their one-line errors.

The Snakefile validates the config against ``config/schema.yaml`` first (types, ranges, unknown
keys); :func:`schema_error_line` turns Snakemake's report of a failed validation into one line.
Everything else raises :class:`ConfigError`, ``config <key>: <problem>``.
"""

import re

from ..errors import InputError

CORRESPONDENCES = ("identity", "vts", "map", "none")
RESERVED = ("tables", "figures", "benchmarks", "logs")  # folders of results/ beside the datasets'
NAME_RE = re.compile(r"^[^\W_][\w.+-]*$")  # letters of any alphabet, digits, _ . + -; a letter or digit first
NAME_RULE = (
    "letters (of any alphabet), digits, '_', '.', '+' and '-', starting with a letter or digit, "
    "with no '__' (it joins the two shapes of a pair in file names)"
)


class ConfigError(InputError):
    """A bad configuration: ``config <key>: <problem>`` on one line."""

    def __init__(self, key, problem):
        super().__init__(f"config {key}", problem)


def check_dataset_name(key, name):
    """A dataset's name names its folder of results/: a file-name word, not one of :data:`RESERVED`."""
    if not _good_name(name) or name in RESERVED:
        raise ConfigError(key, f"dataset name {name!r} must be {NAME_RULE}, and not {'/'.join(RESERVED)}")


def check_mesh_names(key, files):
    """A mesh's name (its file's stem) names its files: every bad name of a dataset in one error.
    ``files``: name -> path."""
    bad = [f"{name!r} ({path})" for name, path in files.items() if not _good_name(name)]
    if bad:
        raise ConfigError(
            key,
            f"mesh name{'s' if len(bad) > 1 else ''} {', '.join(bad)}: a mesh's name (its file name "
            f"without the extension) names its results, so it must be {NAME_RULE}; rename the "
            f"file{'s' if len(bad) > 1 else ''}",
        )


def _good_name(name):
    return bool(NAME_RE.match(name)) and "__" not in name


def as_list(value):
    """A scalar or a list of them, as a list."""
    return list(value) if isinstance(value, (list, tuple)) else [value]


def positive_ints(key, value):
    """A positive integer or a list of them (``k``), as a list of ints."""
    out = []
    for v in as_list(value):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not float(v).is_integer() or v < 1:
            raise ConfigError(key, f"must be a positive integer or a list of them, got {v!r}")
        out.append(int(v))
    if not out:
        raise ConfigError(key, "empty list")
    return out


def unique(values):
    """``values`` without repeats, in their order."""
    seen = []
    for v in values:
        if v not in seen:
            seen.append(v)
    return seen


def schema_error_line(text):
    """One line from Snakemake's schema-validation error: ``<key>: <problem>``.

    ``text`` is the message of the WorkflowError raised by ``snakemake.utils.validate``, which
    holds the jsonschema message (``ValidationError: ...``) and the instance path
    (``On instance['a']['b']:``) among a dump of the schema.
    """
    message = next((ln.split(":", 1)[1].strip() for ln in text.splitlines() if ln.startswith("ValidationError:")), None)
    where = next((ln for ln in text.splitlines() if ln.startswith("On instance")), "")
    keys = re.findall(r"\[(?:'([^']*)'|(\d+))\]", where)
    key = ".".join(a or b for a, b in keys) or "(top level)"
    if message is None:
        message = " ".join(text.split())[:300]
    hint = SCHEMA_HINTS.get(key.split(".")[-1]) if "is not valid under any of the given schemas" in message else None
    return f"config {key}: {message}" + (f"; {hint}" if hint else "")


SCHEMA_HINTS = {
    "pairs": "use all, a list of [source, target], {random: N, seed: S} or {file: PAIRS.txt}",
    "landmarks": (
        "use a list of vertex ids (or .vts rows), {fps: N} or {fps: N, seed: S}, "
        "or (correspondence: none) one list per shape"
    ),
}
