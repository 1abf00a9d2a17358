"""Snakemake script of rule simulate: the same call as `ctdem simulate SPECIMEN.h5 -o SIM.h5`.

Resumes from the checkpoint beside the output when a killed job is re-run; a checkpoint
left by other settings (the config changed since) is set aside and the run starts afresh.
"""

import logging

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(levelname)s %(name)s: %(message)s")

import numba  # noqa: E402

from ctdem.config import validate_config  # noqa: E402
from ctdem.dem import run  # noqa: E402

numba.set_num_threads(min(int(snakemake.threads), numba.config.NUMBA_NUM_THREADS))  # noqa: F821
config = validate_config(dict(snakemake.params.config), source="workflow config")  # noqa: F821
run(snakemake.input.specimen, snakemake.output.sim, config, resume=True,  # noqa: F821
    foreign_checkpoint="set_aside")
