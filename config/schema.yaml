$schema: "https://json-schema.org/draft/2020-12/schema"
description: Configuration of the PC-GAU workflow (see README.md, "Configuration").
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
      meshes: {type: string, minLength: 1, description: "glob of the user's mesh files"}
      correspondence: {enum: [identity, vts, map, none]}
      maps: {type: string, minLength: 1, description: "map file (pattern with {source}, {target})"}
      landmarks:
        description: "vertex ids (identity), .vts rows (vts), target vertex ids (map); {fps: N}; for none, one list per shape"
        oneOf:
          - {$ref: "#/$defs/vertex_ids"}
          - {type: object, additionalProperties: false, required: [fps], properties: {fps: {type: integer, minimum: 1}}}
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
      methods: {$ref: "#/properties/methods"}
      up: {enum: [auto, x, y, z, -x, -y, -z], description: "vertical axis of the mesh views"}
properties:
  datasets:
    type: object
    minProperties: 1
    additionalProperties: {$ref: "#/$defs/dataset"}
  bases:
    type: object
    description: "the bases to compare: registered names (pcgau.registry, plug-ins too), each a mapping of parameters (a value or a list: a grid), or false to leave it out"
    additionalProperties: {type: [object, boolean, "null"]}
    properties:
      pcgau:
        type: [object, boolean, "null"]
        additionalProperties: false
        properties:
          q: {$ref: "#/$defs/posints"}
          sigma:
            type: [number, array]
            exclusiveMinimum: 0
            items: {type: number, exclusiveMinimum: 0}
            minItems: 1
            uniqueItems: true
          normalize:
            type: [boolean, array]
            items: {type: boolean}
            minItems: 1
            uniqueItems: true
      lb: {type: [object, boolean, "null"], additionalProperties: false, properties: {}}
      pcgau_multi:
        type: [object, boolean, "null"]
        additionalProperties: false
        properties:
          q: {$ref: "#/$defs/posints"}
          sigmas:
            description: "the amplitudes of one dictionary, or a list of such lists (a sweep)"
            type: array
            minItems: 1
            items: {type: [number, array], exclusiveMinimum: 0, items: {type: number, exclusiveMinimum: 0}, minItems: 1}
          normalize: {type: [boolean, array], items: {type: boolean}, minItems: 1, uniqueItems: true}
      hybrid:
        type: [object, boolean, "null"]
        additionalProperties: false
        properties:
          k_lb: {type: [integer, array], minimum: 0, items: {type: integer, minimum: 0}, minItems: 1, uniqueItems: true}
          q: {$ref: "#/$defs/posints"}
          sigma: {type: [number, array], exclusiveMinimum: 0, items: {type: number, exclusiveMinimum: 0}, minItems: 1, uniqueItems: true}
          normalize: {type: [boolean, array], items: {type: boolean}, minItems: 1, uniqueItems: true}
      pcgau_auto:
        type: [object, boolean, "null"]
        additionalProperties: false
        properties:
          q: {$ref: "#/$defs/posints"}
          sigma_min: {type: [number, array], exclusiveMinimum: 0, items: {type: number, exclusiveMinimum: 0}, minItems: 1, uniqueItems: true}
          sigma_max: {type: [number, array], exclusiveMinimum: 0, items: {type: number, exclusiveMinimum: 0}, minItems: 1, uniqueItems: true}
          steps: {$ref: "#/$defs/posints"}
          normalize: {type: [boolean, array], items: {type: boolean}, minItems: 1, uniqueItems: true}
  reference: {type: string, description: "the basis that RE and MRE are computed against (default lb)"}
  k: {$ref: "#/$defs/posints"}
  methods:
    type: array
    minItems: 1
    uniqueItems: true
    description: "registered methods (pcgau.registry: gt, no17, zoomout, and plug-ins); the plan checks the names"
    items: {type: string}
  no17:
    type: object
    additionalProperties: false
    properties:
      n_lb: {type: integer, minimum: 2}
      icp: {type: integer, minimum: 0}
  zoomout:
    type: object
    additionalProperties: false
    properties:
      k0: {$ref: "#/$defs/posint"}
      upsample: {enum: [own, lb, auto]}
  metrics:
    type: object
    additionalProperties: false
    properties:
      s: {type: integer, minimum: 2}
      t: {type: integer, minimum: 1}
  evaluation:
    type: object
    additionalProperties: false
    properties:
      full_geodesics_max_n: {type: integer, minimum: 0}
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
