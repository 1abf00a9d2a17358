$schema: "https://json-schema.org/draft/2020-12/schema"
title: ctdem samples sheet
description: >
  The samples sheet (config/samples.tsv, the config key `samples`): tab-separated, one header
  row naming the columns, then one row per CT slice or slice of a stack; lines starting with
  `#` are comments. Each row is one sample, the `{sample}` of every path the workflow writes
  (results/<sample>/...), with its own report; every sample gets the specimens of
  specimen (or sweep). A cell is read as the type its column says; an empty cell of an
  optional column takes its default.
type: object
additionalProperties: false
required: [sample, image, pixel_size_mm, source, licence]
properties:
  sample:
    description: >
      The sample's name, unique in the sheet: the folder results/<sample>/ and the log names.
      Letters, digits, `_`, `.` and `-`, starting with a letter or digit.
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]*$"
  image:
    description: >
      The CT image (TIFF, PNG, PGM; a TIFF or PGM stack with `slice`), relative to the
      workflow's working directory (the repository root; `.test` for the test run); or
      `random`: no image, the random mesostructure of pack.random (the paper's Sect. 8)
      packed anew for each specimen, as a disc of its diameter with its pack seed.
    type: string
    minLength: 1
  pixel_size_mm:
    description: The pixel size, mm; empty for `image` random.
    type: [number, "null"]
    exclusiveMinimum: 0
  source:
    description: Where the image comes from (publication, database, instrument).
    type: string
    minLength: 1
  licence:
    description: The image's licence.
    type: string
    minLength: 1
  slice:
    description: >
      The slice of a 3-D stack (0-based); empty for a 2-D image. Several rows of one stack,
      each its own slice, are independent meso-structures of one scan.
    type: [integer, "null"]
    minimum: 0
    default: null
  series:
    description: >
      The series (material, scan) the sample belongs to: the combined size-effect table
      pools the replicates of every sample of a series (several slices of one scan); empty -
      the sample's own name, a series of one.
    type: [string, "null"]
    pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]*$"
    default: null
  pixel_size_is_assumption:
    description: true when the pixel size is assumed, not stated by the source (the report says so).
    type: boolean
    default: false
  config:
    description: >
      A YAML file of configuration sections that differ for this sample (its loading,
      material, diameters, ...), merged over the study's config (mappings key by key, other
      values replaced) and validated; relative to the workflow's working directory. Empty -
      the study's config alone. Not with a sweep.
    type: [string, "null"]
    minLength: 1
    default: null
  note:
    description: Free text shown with the sample on the report's inputs page.
    type: [string, "null"]
    default: null
