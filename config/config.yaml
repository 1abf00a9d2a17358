# ctdem default configuration: the sample slice, quick enough for a laptop.
# Every key and its bounds: workflow/schemas/config.schema.yaml. Missing keys take defaults.
sample: data/sample/sample.yaml
results_dir: results
