"""The workflow's per-dataset figures, each a registry entry (:class:`pcgau.registry.Figure`) in a
module of its own: what it reads (``inputs``, from the plan's paths), how it is drawn (``draw``,
with :mod:`pcgau.plots`), its title and caption. The ``fig_dataset`` job of each dataset draws
every registered figure in one process; a figure of your own is one module and one
:func:`pcgau.registry.register` call (see CONTRIBUTING.md). The registry imports the built-in
ones by name (:data:`pcgau.registry.BUILTINS`), in this order:

- :mod:`.transfer`: Figure 1, colour transfer, once per pair of ``figures.pairs``;
- :mod:`.atoms`: Figure 2, the first atoms of each basis;
- :mod:`.dirichlet`: Figure 4, the Dirichlet energy of the atoms;
- :mod:`.spatial`: Figure 5, the spatial distribution of Dis and of the error;
- :mod:`.locality`: the EGDC and MGD maps;
- :mod:`.cut`: the atoms at a cut (what the ground truth cannot carry of the targets' atoms).
"""
