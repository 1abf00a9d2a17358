# The tiny configuration the test suite runs the real workflow on (tests/test_workflow.py):
# the sample slice, two small discs, defaults everywhere else.
sample: data/sample/sample.yaml
results_dir: results
specimen:
  diameters_mm: [20, 30]
