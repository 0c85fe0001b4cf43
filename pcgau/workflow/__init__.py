"""The workflow's side of the package: the config expanded into a plan of jobs, and what the
jobs share. Pure Python (no snakemake import), so that every check can be unit-tested.

- :mod:`~pcgau.workflow.config`: the config checks a schema cannot make, :class:`ConfigError`
  and the one-line report of a schema error (:func:`schema_error_line`);
- :mod:`~pcgau.workflow.settings`: the bases of a run, each a grid of :class:`Setting`;
- :mod:`~pcgau.workflow.datasets`: each dataset's meshes, pairs, correspondence and landmarks;
- :mod:`~pcgau.workflow.meshcache`: what loading each user mesh gave, cached between runs;
- :mod:`~pcgau.workflow.plan`: :class:`Plan`, everything the rules need, and
  :mod:`~pcgau.workflow.build`: :func:`make_plan`, which makes it from the config;
- :mod:`~pcgau.workflow.schema`: the config's schema, completed from the registry;
- :mod:`~pcgau.workflow.figures`: the figures' inputs and parameters (part of the plan);
- :mod:`~pcgau.workflow.paths`: every path under ``results/`` (:data:`PATHS`);
- :mod:`~pcgau.workflow.resources`: the jobs' memory estimates (:func:`resources_mb`);
- :mod:`~pcgau.workflow.job`: a job's log and one-line errors, its artifacts' parameters.

The Snakefile calls :func:`make_plan`; the rules (``workflow/rules/*.smk``) read the plan and
:data:`PATHS`; the job scripts (``workflow/scripts/*.py``) use :mod:`~pcgau.workflow.job`.
"""

from .build import make_plan
from .config import ConfigError, schema_error_line
from .datasets import Dataset
from .paths import PATHS
from .plan import Plan
from .resources import resources_mb
from .settings import Setting

__all__ = [
    "ConfigError",
    "Dataset",
    "PATHS",
    "Plan",
    "Setting",
    "make_plan",
    "resources_mb",
    "schema_error_line",
]
