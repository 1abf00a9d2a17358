"""Snakemake script of rule calibrate: the same call as `ctdem calibrate [ASSEMBLY.h5]`."""

import logging

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(levelname)s %(name)s: %(message)s")

import ctdem.calibrate  # noqa: E402
from ctdem.config import validate_config  # noqa: E402

ctdem.calibrate.run(snakemake.input.get("assembly"),  # noqa: F821
                    snakemake.output.calibration,  # noqa: F821
                    validate_config(snakemake.params.config))  # noqa: F821
