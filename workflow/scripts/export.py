"""Snakemake script of rule export: the same call as `ctdem export SIM.h5 -o DIR`."""

import logging

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(levelname)s %(name)s: %(message)s")

import ctdem.export  # noqa: E402
from ctdem.config import validate_config  # noqa: E402

ctdem.export.run(snakemake.input.sim, snakemake.output.vtk,  # noqa: F821
                 validate_config(snakemake.params.config))  # noqa: F821
