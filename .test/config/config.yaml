# The tiny configuration the test suite runs the real workflow on (tests/test_workflow.py):
# the sample slice, two small discs, defaults everywhere else.
sample: data/sample/sample.yaml
results_dir: results
specimen:
  diameters_mm: [20, 30]
  replicates: [2, 1]              # two loading axes (0 and 90 degrees) of D20: the replicates' jobs
