"""From two bases to a point-wise map: the conversions (:mod:`.p2p`), NO17, ICP and ZoomOut
(:mod:`.fmaps`), the descriptors (:mod:`.descriptors`) and the registered methods GT and NO17
(:mod:`.methods`) and ZoomOut (:mod:`.zoomout`).
"""
