"""Snakemake script of rule analyze: the same call as `ctdem analyze SIM.h5 -o METRICS.json`."""

import logging

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(levelname)s %(name)s: %(message)s")

import ctdem.analysis  # noqa: E402
from ctdem.config import validate_config  # noqa: E402

ctdem.analysis.run(snakemake.input.sim, snakemake.output.metrics,  # noqa: F821
                   validate_config(snakemake.params.config),  # noqa: F821
                   metrics_csv=snakemake.output.row)  # noqa: F821
