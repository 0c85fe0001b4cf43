"""What each figure of the workflow reads and is told: the plan's figure wiring.

The per-dataset figures (:data:`~pcgau.workflow.paths.FIGURES`) are drawn on the dataset's
first shape, with every basis at its first setting and the first k, by one job per dataset that
runs each figure's adapter (``workflow/scripts/fig_<name>.py``); Figure 1 is drawn once per
pair, for the first ``figures.pairs`` pairs of the dataset (:meth:`FigureWiring.figure_pairs`),
each in its own file ``fig1_transfer_<source>__<target>.png``. Every figure is a PNG (the
report's) and, for each other format of ``figures.format``, the same figure beside it
(``.pdf``, ``.svg``): outputs of the same job (:func:`format_files`). The interactive 3D view of
a dataset (``rule view3d``, one HTML file) shows Figure 1's maps for every pair.
:class:`FigureWiring` is the part of :class:`~pcgau.workflow.plan.Plan` that names their inputs,
outputs and parameters; it uses the plan's settings (``first_settings``, ``ks``, ``kmax``) and
paths (``path``, ``basis_file``, ``shape_metric_files``).
"""

from .paths import FIGURES, PATHS
from .resources import view3d_mb

ATOMS = [1, 2, 3, 5, 10, 20]  # Figure 2's atoms (0 is the first) unless figures.atoms says
FORMATS = ["png", "pdf"]  # unless figures.format says; the PNG is always made (the report shows it)
DPI = 200  # unless figures.dpi says
PAIRS = 6  # Figure 1's pairs per dataset unless figures.pairs says (an int or "all")
FIGURE_TITLES = {  # each figure's name in the report (its "figure" label): what its caption calls it
    "fig1_transfer": "Figure 1: colour transfer",
    "fig2_atoms": "Figure 2: the first atoms of each basis",
    "fig4_dirichlet": "Figure 4: Dirichlet energy of the atoms",
    "fig5_spatial": "Figure 5: spatial distribution of Dis and of the error",
    "locality": "Locality: EGDC and MGD maps",
    "relative_error": "Relative error per pair",
    "sweep": "AGE against {param}",  # the swept parameter's wildcard
    "times": "Time per stage",
    "view3d": "Interactive 3D view",
}


def pair_label(source, target):
    """A pair as the report's labels and tables name it: ``source → target``."""
    return f"{source} \u2192 {target}"


def format_files(png, formats):
    """The files of a figure: the PNG ``png`` (a path or a pattern) and the same name with each
    other extension of ``formats``, the PNG first."""
    stem = png[: -len(".png")]
    return [png] + [f"{stem}.{ext}" for ext in formats if ext != "png"]


class FigureWiring:
    """The figures' targets, inputs and parameters (a base class of :class:`~pcgau.workflow.plan.Plan`)."""

    @property
    def figure_formats(self):
        """The formats of every figure (``figures.format``), the PNG first."""
        given = self.figures.get("format", FORMATS)
        return list(dict.fromkeys(["png"] + ([given] if isinstance(given, str) else list(given))))

    @property
    def figure_dpi(self):
        return int(self.figures.get("dpi", DPI))

    def figure_pairs(self, dataset):
        """The pairs drawn in Figure 1 (one file each): the dataset's first ``figures.pairs``
        pairs, in the order of its pairs, or all of them."""
        cap = self.figures.get("pairs", PAIRS)
        pairs = [tuple(p) for p in self.datasets[dataset].pairs]
        return pairs if cap == "all" else pairs[: int(cap)]

    def per_pair(self):
        """Every pair of the run for the per-pair table: ``[dataset, source, target, Figure 1's
        PNG or None]``, a dataset's pairs in their order (None past :meth:`figure_pairs`)."""
        out = []
        for d, ds in self.datasets.items():
            drawn = set(self.figure_pairs(d))
            out += [
                [d, a, t, self._figure_png("fig1_transfer", (a, t), d) if (a, t) in drawn else None]
                for a, t in ds.pairs
            ]
        return out

    def figure_items(self, dataset):
        """The figures drawn by a dataset's job, each ``(key, figure, pair)``: Figure 1 once
        per pair of :meth:`figure_pairs` (key ``fig1_transfer_<i>``), then the others of
        :data:`FIGURES` (key: the figure's name; pair None)."""
        out = []
        for figure in FIGURES:
            if figure == "fig1_transfer":
                out += [(f"{figure}_{i}", figure, pair) for i, pair in enumerate(self.figure_pairs(dataset))]
            else:
                out.append((figure, figure, None))
        return out

    def _figure_png(self, figure, pair, dataset="{dataset}"):
        name = figure if pair is None else f"{figure}_{pair[0]}__{pair[1]}"
        return PATHS["figure"].format(dataset=dataset, figure=name)

    def dataset_figure_outputs(self, dataset):
        """The outputs of a dataset's figure job, each ``(key, path, figure, pair, format)``: for
        each item of :meth:`figure_items` its PNG (key: the item's) and its other formats (key
        ``<item>_<format>``). The paths keep the ``{dataset}`` wildcard (the captions use it)."""
        out = []
        for key, figure, pair in self.figure_items(dataset):
            for fmt, path in zip(
                self.figure_formats, format_files(self._figure_png(figure, pair), self.figure_formats)
            ):
                out.append((key if fmt == "png" else f"{key}_{fmt}", path, figure, pair, fmt))
        return out

    def figure_files(self):
        """Every figure file of the run: per dataset, its figures (:meth:`figure_items`), the 3D
        view and the relative errors (with ground truth), one per sweep, and the time per stage;
        each PNG with its other formats."""
        pngs = [self._figure_png(f, pair, d) for d in self.datasets for _, f, pair in self.figure_items(d)]
        pngs += [
            PATHS["figure"].format(dataset=d, figure="relative_error") for d, ds in self.datasets.items() if ds.has_gt
        ]
        pngs += [PATHS["sweep_figure"].format(param=p) for p in self.swept()]
        views = [PATHS["view3d"].format(dataset=d) for d in self.datasets]
        return [f for png in pngs + [PATHS["times_figure"]] for f in format_files(png, self.figure_formats)] + views

    def reference_shape(self, dataset):
        """The shape the per-dataset figures are drawn on: the first by name of those in pairs."""
        return self.datasets[dataset].paired_shapes[0]

    def figure_method(self, dataset):
        """The method of the maps in Figures 1 and 5: the dataset's first, or None."""
        methods = self.datasets[dataset].methods
        return methods[0] if methods else None

    def figure_inputs(self, figure, dataset):
        """Named inputs of a per-dataset figure, every basis at its first setting and the first
        k: ``basis_<b>`` (Figure 2), ``metrics_<b>`` (Figures 4, 5 and locality; a list per
        shape in Figure 5), ``map_<b>`` and ``err_<b>`` (Figure 1, of its first pair;
        ``err_<b>`` a list per pair in Figure 5) for each basis name ``<b>``."""
        inputs = {
            "fig1_transfer": lambda d: self._transfer_inputs(d, self.figure_pairs(d)[0]),
            "fig2_atoms": self._atoms_inputs,
            "fig4_dirichlet": self._metrics_inputs,
            "locality": self._metrics_inputs,
            "fig5_spatial": self._spatial_inputs,
        }
        if figure not in inputs:
            raise KeyError(figure)
        return inputs[figure](dataset)

    def dataset_figure_inputs(self, dataset):
        """The inputs of every figure of a dataset's job (:meth:`figure_items`), each named
        ``<item>__<input>`` (see :meth:`figure_inputs`)."""
        out = {}
        for key, figure, pair in self.figure_items(dataset):
            inputs = self._transfer_inputs(dataset, pair) if pair is not None else self.figure_inputs(figure, dataset)
            out.update({f"{key}__{name}": value for name, value in inputs.items()})
        return out

    def figure_params(self, dataset):
        """The parameters of a dataset's figure job: what the figures show and how they are
        written (``formats``, ``dpi``); ``items``: ``[key, figure, pair or None]`` of each
        figure (:meth:`figure_items`)."""
        ds = self.datasets[dataset]
        return {
            "dataset": dataset,
            "up": ds.up,
            "atoms": [a for a in self.figures.get("atoms", ATOMS) if a < self.kmax][:8],
            "correspondence": ds.correspondence,
            "method": self.figure_method(dataset),
            "k": self.ks[0],
            "bases": [st.describe() for st in self.first_settings().values()],
            "reference_basis": self.reference_basis,
            "shapes": ds.shapes,
            "pairs": [list(p) for p in ds.pairs],
            "reference": self.reference_shape(dataset),
            "formats": self.figure_formats,
            "dpi": self.figure_dpi,
            "items": [[key, figure, list(pair) if pair else None] for key, figure, pair in self.figure_items(dataset)],
        }

    def view3d_inputs(self, dataset):
        """Named inputs of the 3D view of a dataset: ``shapes``, one file per shape of
        :meth:`view3d_params`'s ``shapes``; with a method, Figure 1's ``map_<b>`` and, with
        ground truth, ``err_<b>`` for every pair, each a list in the order of the pairs."""
        ds = self.datasets[dataset]
        out = {"shapes": [self._shape_file(dataset, s) for s in ds.paired_shapes]}
        out.update(self._pair_inputs(dataset, ds.pairs, lambda files: files))
        return out

    def view3d_params(self, dataset):
        """What the 3D view is told: Figure 1's parameters (the method, k, the bases at their first
        setting, the vertical axis), every paired shape and every pair, in its inputs' order."""
        ds = self.datasets[dataset]
        return {
            "dataset": dataset,
            "up": ds.up,
            "method": self.figure_method(dataset),
            "k": self.ks[0],
            "bases": [st.describe() for st in self.first_settings().values()],
            "shapes": list(ds.paired_shapes),
            "pairs": [list(p) for p in ds.pairs],
        }

    def view3d_mem_mb(self, dataset):
        """``mem_mb`` of the 3D view's job (:func:`~pcgau.workflow.resources.view3d_mb`)."""
        ds = self.datasets[dataset]
        n = {s: self.vertex_count(dataset, s) or 20000 for s in ds.paired_shapes}
        return view3d_mb(
            list(n.values()), [n[t] for _, t in ds.pairs], len(self.bases) if self.figure_method(dataset) else 0
        )

    # ----- the inputs of each figure ----------------------------------------------------------
    def _per_basis(self, prefix, files):
        """``{<prefix>_<basis>: files(setting)}`` for the first setting of every basis."""
        return {f"{prefix}_{b}": files(st) for b, st in self.first_settings().items()}

    def _shape_file(self, dataset, shape):
        return self.path("shape", dataset=dataset, shape=shape)

    def _shape_metrics(self, dataset, setting, shapes):
        return self.shape_metric_files(dataset, shapes, [setting.slug], [self.ks[0]])

    def _map_file(self, kind, dataset, setting, source, target):
        """The map (``fmap``) or its errors (``pair_metrics``) of a pair, by the figure's method."""
        return self.path(
            kind,
            dataset=dataset,
            source=source,
            target=target,
            basis=setting.slug,
            method=self.figure_method(dataset),
            k=self.ks[0],
        )

    def _atoms_inputs(self, dataset):  # Figure 2
        ref = self.reference_shape(dataset)
        return dict(
            shape=self._shape_file(dataset, ref),
            **self._per_basis("basis", lambda st: self.basis_file(dataset, ref, st.slug)),
        )

    def _metrics_inputs(self, dataset):  # Figure 4, locality
        ref = self.reference_shape(dataset)
        return dict(
            shape=self._shape_file(dataset, ref),
            **self._per_basis("metrics", lambda st: self._shape_metrics(dataset, st, [ref])[0]),
        )

    def _spatial_inputs(self, dataset):  # Figure 5
        ds = self.datasets[dataset]
        out = dict(
            shape=self._shape_file(dataset, self.reference_shape(dataset)),
            templates=ds.template_files(),
            **self._per_basis("metrics", lambda st: self._shape_metrics(dataset, st, ds.paired_shapes)),
        )
        if ds.has_gt and self.figure_method(dataset):
            out.update(
                self._per_basis(
                    "err", lambda st: [self._map_file("pair_metrics", dataset, st, a, t) for a, t in ds.pairs]
                ),
                target=self._shape_file(dataset, ds.pairs[0][1]),
            )
        return out

    def _pair_inputs(self, dataset, pairs, pick):
        """``map_<b>`` (and ``err_<b>``, with ground truth) of every basis for ``pairs``, by the
        figures' method (none without one): ``pick`` makes each basis's list of files (one per
        pair) the input (the list itself, or its one file)."""
        ds = self.datasets[dataset]
        out = {}
        if self.figure_method(dataset):
            kinds = {"map": "fmap", "err": "pair_metrics"} if ds.has_gt else {"map": "fmap"}
            for prefix, kind in kinds.items():
                out.update(
                    self._per_basis(
                        prefix, lambda st: pick([self._map_file(kind, dataset, st, a, t) for a, t in pairs])
                    )
                )
        return out

    def _transfer_inputs(self, dataset, pair):  # Figure 1 of a pair
        ds = self.datasets[dataset]
        a, t = pair
        out = {"source": self._shape_file(dataset, a), "target": self._shape_file(dataset, t)}
        out.update(self._pair_inputs(dataset, [(a, t)], lambda files: files[0]))
        return out
