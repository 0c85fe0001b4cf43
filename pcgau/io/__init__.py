"""On disk: HDF5 artifacts with provenance (:mod:`.store`), atomic writes (:mod:`.atomic`), the
workflow's typed artifacts (:mod:`.artifacts`) and the tables' CSV, Markdown and HTML files
(:mod:`.tablefiles`).
"""
