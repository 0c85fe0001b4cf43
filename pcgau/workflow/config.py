"""The checks of the workflow's config that a schema cannot make, and their one-line errors.

The Snakefile validates the config against ``config/schema.yaml`` first (types, ranges, unknown
keys); :func:`schema_error_line` turns Snakemake's report of a failed validation into one line.
Everything else raises :class:`ConfigError`, ``config <key>: <problem>``.
"""

import difflib
import json
import os
import re

from ..errors import InputError

CORRESPONDENCES = ("identity", "vts", "map", "none")
RESERVED = ("tables", "figures", "benchmarks", "logs", "runs")  # folders of results/ beside the datasets'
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


def run_name(config, configfiles):
    """The run's name (``results/runs/<name>/`` holds its tables and figures), or None for
    ``results/`` itself: the config's ``run`` (``run: null``: None), else the name of the last
    of ``configfiles`` (the ``--configfile`` files) without its extension, else None."""
    if "run" in config:
        name, key = config["run"], "run"
    elif configfiles:
        name, key = os.path.splitext(os.path.basename(str(configfiles[-1])))[0], None
    else:
        return None
    if name is not None and not _good_name(str(name)):
        where = f"run {name!r}" if key else f"the config file's name {name!r} (the run's name by default)"
        raise ConfigError("run", f"{where} must be {NAME_RULE}; set run: NAME in the config")
    return None if name is None else str(name)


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


def schema_error_line(text, schema=None):
    """One line from Snakemake's schema-validation error: ``<key>: <problem>``.

    ``text`` is the message of the WorkflowError raised by ``snakemake.utils.validate``, which
    holds the jsonschema message (``ValidationError: ...``) and the instance path
    (``On instance['a']['b']:``) among a dump of the schema. With the ``schema`` validated
    against (a dict or the path of its JSON file), an unknown key gets the nearest known one
    ("did you mean 'sigma'?") or the list of the keys allowed there.
    """
    message = next((ln.split(":", 1)[1].strip() for ln in text.splitlines() if ln.startswith("ValidationError:")), None)
    where = next((ln for ln in text.splitlines() if ln.startswith("On instance")), "")
    keys = re.findall(r"\[(?:'([^']*)'|(\d+))\]", where)
    key = ".".join(a or b for a, b in keys) or "(top level)"
    if message is None:
        message = " ".join(text.split())[:300]
    hint = SCHEMA_HINTS.get(key.split(".")[-1]) if "is not valid under any of the given schemas" in message else None
    if schema is not None and "Additional properties are not allowed" in message:
        hint = _key_hint(message, schema, [a or b for a, b in keys])
    return f"config {key}: {message}" + (f"; {hint}" if hint else "")


def _key_hint(message, schema, path):
    """For the unexpected keys of ``message`` at ``path``: the nearest key allowed there ("did you
    mean 'sigma'?"), else the nearest anywhere in the config ("did you mean bases.pcgau.sigma?"),
    else the keys allowed there."""
    if isinstance(schema, str):
        with open(schema, encoding="utf-8") as fh:
            schema = json.load(fh)
    unexpected = re.findall(r"'([^']*)'", message.split("(", 1)[-1])
    allowed = tuple(_properties(schema, _block(schema, path)))
    near = [m for u in unexpected for m in difflib.get_close_matches(u, allowed, n=1, cutoff=0.6)]
    if near:
        return f"did you mean {' or '.join(repr(m) for m in near)}?"
    everywhere = {}
    _all_keys(schema, schema, (), everywhere)
    near = [everywhere[m] for u in unexpected for m in difflib.get_close_matches(u, list(everywhere), n=1, cutoff=0.8)]
    if near:
        return f"did you mean {' or '.join(near)}?"
    return f"the keys here are {', '.join(allowed)}" if allowed else None


def _resolve(schema, node):
    while isinstance(node, dict) and str(node.get("$ref", "")).startswith("#/"):  # a local reference
        ref, node = node["$ref"], schema
        for part in ref[2:].split("/"):
            node = node.get(part, {})
    return node if isinstance(node, dict) else {}


def _properties(schema, node):
    return _resolve(schema, node).get("properties", {})


def _block(schema, path):
    """The sub-schema of the block at ``path`` (a list of keys; a dataset's name goes through
    ``additionalProperties``)."""
    node = schema
    for key in path:
        node = _resolve(schema, node)
        node = node.get("properties", {}).get(key, node.get("additionalProperties"))
    return node


def _all_keys(schema, node, prefix, out, depth=3):
    """``{key: its dotted path}`` of every block's keys down to ``depth`` (the first path of a key)."""
    for key, sub in _properties(schema, node).items():
        out.setdefault(key, ".".join((*prefix, key)))
        if depth > 1:
            _all_keys(schema, sub, (*prefix, key), out, depth - 1)
    extra = _resolve(schema, node).get("additionalProperties")
    if isinstance(extra, dict) and depth > 1:
        _all_keys(schema, extra, (*prefix, "<name>"), out, depth - 1)


SCHEMA_HINTS = {
    "pairs": "use all, a list of [source, target], {random: N, seed: S} or {file: PAIRS.txt}",
    "landmarks": (
        "use a list of vertex ids (or .vts rows), {fps: N} or {fps: N, seed: S}, "
        "or (correspondence: none) one list per shape"
    ),
    "polish": "use an integer >= 0, or k (as many LB eigenfunctions as the basis has atoms)",
}
