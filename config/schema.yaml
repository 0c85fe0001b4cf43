$schema: "https://json-schema.org/draft/2020-12/schema"
description: Configuration of the PC-GAU workflow (see README.md, "Configuration"); the blocks of the registered bases, methods and metrics are added by pcgau.workflow.schema.
type: object
additionalProperties: false
$defs:
  posint: {type: integer, minimum: 1}
  posints:  # one value or a list of them (a sweep); no oneOf, so that errors name the bad value
    type: [integer, array]
    minimum: 1
    items: {$ref: "#/$defs/posint"}
    minItems: 1
    uniqueItems: true
  vertex_ids: {type: array, items: {type: integer, minimum: 0}, minItems: 1}
  dataset:
    type: object
    additionalProperties: false
    properties:
      enabled: {type: boolean, description: "false skips the dataset"}
      generate:
        type: object
        description: "synthetic shapes made by pcgau.synthetic.write_dataset"
        additionalProperties: false
        properties:
          seed: {type: integer, minimum: 0}
          n_poses: {type: integer, minimum: 1}
          n_remeshed: {type: integer, minimum: 0}
          resolution: {type: integer, minimum: 200, description: "template vertex count (approximate)"}
          partial: {type: boolean, description: "the poses and a cut and holes of each (pcgau.synthetic.partial), at scale file; pairs default to the partial-to-full ones (docs/partial.md)"}
      meshes: {type: string, minLength: 1, description: "glob of the user's mesh files"}
      correspondence: {enum: [identity, vts, map, none]}
      cloud_neighbours: {type: integer, minimum: 1, description: "a point cloud's k of the k-nearest-neighbour graph of PC-GAU's geodesics (default 10; the evaluation's stays 10; a mesh ignores it)"}
      laplacian_neighbours: {type: integer, minimum: 1, description: "a point cloud's mass and Laplacian: neighbours of robust-laplacian's local triangulations (default 30; a mesh ignores it)"}
      scale: {enum: [unit_area, file], description: "each mesh scaled to unit area (the method's), or kept at its file's scale (partial shapes written at their whole shape's scale by pcgau.synthetic.partial, whose area ratio the partial method reads)"}
      maps: {type: string, minLength: 1, description: "map file (pattern with {source}, {target})"}
      symmetry: {type: string, minLength: 1, description: "the mirrored ground truth, for the AGE up to symmetry: with vts a suffix (sym.vts: each mesh's <name>.sym.vts beside it), with identity the template's mirror file (one 0-based vertex id per line)"}
      landmarks:
        description: "vertex ids (identity), .vts rows (vts), target vertex ids (map); {fps: N} or {fps: N, seed: S}; for none, one list per shape"
        oneOf:
          - {type: "null", description: "no landmarks: NO17 and ZoomOut from WKS alone, with the orientation term"}
          - {$ref: "#/$defs/vertex_ids"}
          - type: object
            additionalProperties: false
            required: [fps]
            properties: {fps: {type: integer, minimum: 1}, seed: {type: integer, minimum: 0}}
          - {type: object, not: {required: [fps]}, additionalProperties: {$ref: "#/$defs/vertex_ids"}}
      pairs:
        oneOf:
          - {const: all}
          - type: array
            minItems: 1
            items: {type: array, items: {type: string}, minItems: 2, maxItems: 2}
          - type: object
            additionalProperties: false
            required: [random]
            properties:
              random: {type: integer, minimum: 1}
              seed: {type: integer, minimum: 0}
          - type: object
            additionalProperties: false
            required: [file]
            properties:
              file: {type: string, minLength: 1, description: "a benchmark's pair list: 'source target' per line"}
      methods: {$ref: "#/properties/methods"}
      up: {enum: [auto, x, y, z, -x, -y, -z], description: "vertical axis of the mesh views"}
properties:
  datasets:
    type: object
    minProperties: 1
    additionalProperties: {$ref: "#/$defs/dataset"}
  bases:
    type: object
    description: "the bases to compare: registered names (pcgau.registry, plug-ins too), each a mapping of parameters (a value or a list: a grid), or false to leave it out; each basis's block is generated from its registry entry (pcgau.workflow.schema)"
    additionalProperties: {type: [object, boolean, "null"]}
  reference: {type: string, description: "the basis that RE and MRE are computed against (default lb)"}
  run:
    type: [string, "null"]
    description: >-
      the run's name: its maps, tables and figures go to results/runs/<run>/ (shapes and bases are shared by
      every config). Default the name of the last --configfile (mine.yaml: results/runs/mine/);
      null: results/tables and results/figures, as the default run
  k: {$ref: "#/$defs/posints"}
  methods:
    type: array
    minItems: 1
    uniqueItems: true
    description: "registered methods (pcgau.registry: gt, no17, zoomout, and plug-ins); the plan checks the names"
    items: {type: string}
  # no17:, zoomout:, metrics: the methods' and metrics' parameters, generated from their registry
  # entries (pcgau.workflow.schema), like each basis's block of bases:
  evaluation:
    type: object
    additionalProperties: false
    properties:
      full_geodesics_max_n: {type: integer, minimum: 0}
      geodesics:
        description: "the evaluation's geodesics: along the edges (the paper's), heat method, or exact (the literature's)"
        enum: [edges, heat, exact]
  figures:
    type: object
    additionalProperties: false
    properties:
      atoms: {type: array, items: {type: integer, minimum: 0}, minItems: 1, maxItems: 8}
      format:
        description: "files of each figure: the PNG (in the report) and a PDF or SVG beside it"
        oneOf:
          - {enum: [png, pdf, svg]}
          - {type: array, items: {enum: [png, pdf, svg]}, minItems: 1, uniqueItems: true}
      dpi: {type: integer, minimum: 50, maximum: 1200, description: "resolution of the PNG files"}
      pairs:
        description: "the pairs of a dataset drawn in Figure 1 (one file each): the first N, or all"
        oneOf:
          - {type: integer, minimum: 1}
          - {enum: [all]}
