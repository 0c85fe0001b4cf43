"""The workflow config's JSON schema: ``config/schema.yaml`` completed from the registry.

``config/schema.yaml`` describes what no registry entry owns (datasets, k, evaluation,
figures); every parameter of a registered basis (``bases.<name>.<param>``, a value or a list of
values) and of a registered method or metric (its ``config`` key: ``zoomout.k0``, ``metrics.s``,
a plug-in's own) is added here from its :class:`~pcgau.params.Param`, with its type, choices,
default and description. The Snakefile validates the config against the result with
``set_default=True``, so that the defaults come from one place, the registry.
"""

import json
import os

from .. import registry


def config_schema(base):
    """The full schema: the dict ``base`` (``config/schema.yaml``) with the registry's blocks."""
    schema = json.loads(json.dumps(base))  # a deep copy
    props = schema.setdefault("properties", {})
    bases = props.setdefault("bases", {"type": "object"}).setdefault("properties", {})
    for b in registry.bases():
        bases[b.name] = {
            "type": ["object", "boolean", "null"],
            "additionalProperties": False,
            "description": f"{b.label}: its parameters (each a value or a list: a grid), or false to leave it out",
            "properties": {p.name: p.schema(grid=True) for p in b.grid_params},
        }
    for entry in registry.methods() + registry.metrics("shape") + registry.metrics("pair"):
        for p in entry.params:
            if p.config:
                section, key = p.config
                block = props.setdefault(section, {"type": "object", "additionalProperties": False})
                block.setdefault("properties", {})[key] = p.schema()
    return schema


def write_schema(source, target):
    """Write :func:`config_schema` of the YAML file ``source`` to ``target`` (JSON, atomically:
    cluster jobs parse the Snakefile too); returns the absolute path of ``target``."""
    import yaml

    with open(source, encoding="utf-8") as fh:
        schema = config_schema(yaml.safe_load(fh))
    target = os.path.abspath(target)
    os.makedirs(os.path.dirname(target), exist_ok=True)
    tmp = f"{target}.{os.getpid()}.tmp"
    with open(tmp, "w", encoding="utf-8") as fh:
        json.dump(schema, fh, indent=1)
    os.replace(tmp, target)
    return target
