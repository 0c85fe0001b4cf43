"""Stages 6 and 7a adapter: at every k of the run (``params.ks``), the functional map C (k, k) and
point-wise map (target -> source) of a pair (stored in the files' vertex ids: -1 for a target
vertex dropped with a stray piece), then (on a dataset with ground truth) the geodesic
error of the map at every corresponded point, on the source at unit area, and its mean (AGE).
One artifact per k; the outputs are named ``fmap_k<k>`` and ``pair_metrics_k<k>``.

pcgau.pipeline.match_sizes with what the method declares (pcgau.registry): the ground truth
(``needs_gt``), NO17's descriptors (``needs_descriptors``: computed here, as the library and the
CLI compute them, from the LB stage's eigenpairs, ``no17.n_lb`` of them, and the landmarks of
``params.descriptors``; the landmarks are stored with the maps), and its parameters as the plan
holds them (``params.method``; ZoomOut under ``zoomout.upsample`` lb/auto and NO17 under
``no17.start`` lb/auto: the LB eigenpairs, and LB's second path, come from the basis stage's
files). Metrics: every
registered pair metric (pcgau.evaluation.pair_metrics: the AGE, the AGE up to symmetry where the
dataset has a mirrored ground truth, ``input.sym``; a plug-in's own), with its parameters as the
plan holds them (``params.pair_metrics``).
"""

from pcgau import pipeline, registry
from pcgau.evaluation.metrics import error_distances
from pcgau.evaluation.pair_metrics import PairContext, compute_all
from pcgau.geometry.correspondence import landmark_pairs, mirrored, of_shapes
from pcgau.geometry.shape import map_to_file
from pcgau.io.artifacts import evaluation_geodesics, read_basis, read_shape, with_lb
from pcgau.io.store import write_artifact
from pcgau.matching.methods import descriptors_for
from pcgau.workflow.job import one_line_errors, provenance

with one_line_errors(snakemake.rule, snakemake.log):
    wc, p, inp, out = snakemake.wildcards, snakemake.params, snakemake.input, snakemake.output
    ks, given, setting = list(p.ks), dict(p.method), dict(p.setting)
    kmax = max(ks)
    M, N = read_shape(inp.source), read_shape(inp.target)
    PM, _, _ = read_basis(inp.basis_source, kmax)
    PN, _, _ = read_basis(inp.basis_target, kmax)
    corr = of_shapes(p.correspondence, inp.corr, M, N)  # on the kept vertices of meshes with stray pieces
    sym = mirrored(p.correspondence, inp.sym, M, N)  # None without symmetry:
    method = registry.method(wc.method)
    if "eigen_source" in inp.keys():  # LB eigenpairs from the LB stage instead of a new solve
        with_lb(M, inp.eigen_source)
        with_lb(N, inp.eigen_target)
    landmarks, descriptors, stored = (), None, {}
    if p.descriptors is not None:  # and their landmarks (none: the orientation term applies)
        landmarks = landmark_pairs(p.descriptors["landmarks"], corr, M, N)
        descriptors = descriptors_for(M, N, landmarks, p.descriptors["n_lb"])
        stored = {"landmarks_M": M.file_ids(landmarks[0]), "landmarks_N": N.file_ids(landmarks[1])}
    alt = (
        (read_basis(inp.alt_source, kmax)[0], read_basis(inp.alt_target, kmax)[0])
        if "alt_source" in inp.keys()
        else None
    )
    maps = pipeline.match_sizes(
        M, N, PM, PN, wc.method, ks, corr if method.needs_gt else None, landmarks, descriptors, alt, **given
    )
    evalgeo = [inp.evalgeo] if "evalgeo" in inp.keys() else []  # heat, exact: a temporary matrix
    evaluation_only = set(inp.sym) - set(inp.corr) | set(evalgeo)
    map_inputs = [f for f in inp if f not in evaluation_only]  # what the map was made from
    D = evaluation_geodesics(evalgeo[0], M) if evalgeo else None  # read once for every k
    if D is None and corr is not None:  # no matrix: the distances of every k's errors, searched at once
        D = error_distances(M.V, M.F, corr.corr_M, corr.corr_N, [p2p for _, p2p in maps], p.geodesics)
    for k, (C, p2p) in zip(ks, maps):
        params = provenance(wc, stage="fmap", basis=setting["basis"], slug=wc.basis, k=k, **setting["params"])
        params.update(given)
        fmap = out[f"fmap_k{k}"]
        write_artifact(fmap, {"C": C, "p2p": map_to_file(p2p, M, N), **stored}, params, map_inputs)  # the files' ids
        line = f"{wc.source} -> {wc.target}, {wc.basis} {wc.method} k={k}: map written"
        if f"pair_metrics_k{k}" in out.keys():
            arrays, values = compute_all(PairContext(M, N, p2p, corr, D, p.geodesics, sym), dict(p.pair_metrics))
            params.update(stage="pair_metrics", **values)
            write_artifact(
                out[f"pair_metrics_k{k}"],
                arrays,
                params,
                [fmap, inp.source, inp.target, *evalgeo, *inp.corr, *inp.sym],
            )
            line += f", AGE {values['age']:.5f}"
            line += f" (up to symmetry {values['age_up_to_sym']:.5f})" if "age_up_to_sym" in values else ""
        print(line, flush=True)  # the job's log: its progress
