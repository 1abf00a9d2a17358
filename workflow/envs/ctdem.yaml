# Software environment of every rule (snakemake --sdm conda). The pip line installs ctdem
# itself from this checkout with the dependencies listed in pyproject.toml.
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - -e ../..
