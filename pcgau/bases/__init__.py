"""The functional bases, each a registry entry in a module of its own: :mod:`.pcgau` (PC-GAU),
:mod:`.lb` (Laplace-Beltrami), :mod:`.variants` (the multi-amplitude and hybrid bases),
:mod:`.auto` (PC-GAU with sigma chosen per mesh).
"""
