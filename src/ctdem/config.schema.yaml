$schema: "https://json-schema.org/draft/2020-12/schema"
title: ctdem configuration
description: >
  One file for the whole pipeline. Every key has a description, a default and bounds;
  unknown keys are rejected. Lengths are in the unit their name says (_mm), everything
  else SI. Each stage owns one section.
type: object
additionalProperties: false
properties:
  sample:
    description: Path of the sample description YAML (image, pixel size, source, licence).
    type: string
    default: data/sample/sample.yaml
  results_dir:
    description: Folder the workflow writes its results under.
    type: string
    default: results

  segment:
    description: Stage 1, CT slice to phase map (ctdem.segment).
    type: object
    additionalProperties: false
    default: {}
    properties: {}

  pack:
    description: Stage 2, phase map (or a random grading) to a packing of spheres (ctdem.pack).
    type: object
    additionalProperties: false
    default: {}
    properties: {}

  specimen:
    description: Stage 3, discs cut from the assembly, loading bodies and CMOD gauge (ctdem.specimen).
    type: object
    additionalProperties: false
    default: {}
    properties: {}

  material:
    description: Contact law parameters per phase (ctdem.dem); changing them never re-packs.
    type: object
    additionalProperties: false
    default: {}
    properties: {}

  dem:
    description: Stage 4, numerics and loading of the Brazilian test (ctdem.dem).
    type: object
    additionalProperties: false
    default: {}
    properties: {}

  analysis:
    description: Stage 5, metrics from a simulation (ctdem.analysis).
    type: object
    additionalProperties: false
    default: {}
    properties: {}

  report:
    description: Stage 6, the size-effect report (ctdem.report).
    type: object
    additionalProperties: false
    default: {}
    properties: {}
