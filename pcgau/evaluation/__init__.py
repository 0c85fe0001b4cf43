"""The paper's metrics (:mod:`.metrics`), the per-shape metrics' registry entries
(:mod:`.shape_metrics`), Tables 1 and 2 (:mod:`.tables`) and the relative errors and failed maps
(:mod:`.relative`).
"""
