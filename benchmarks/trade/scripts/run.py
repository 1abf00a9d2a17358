"""Snakemake script of rule trade_run: `ctdem simulate` then `ctdem analyze` for one setting."""

import logging
import sys
from pathlib import Path

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(levelname)s %(name)s: %(message)s")
sys.path.insert(0, str(Path(snakemake.scriptdir).parent))  # noqa: F821

import numba  # noqa: E402
from tradelib import run_setting  # noqa: E402

numba.set_num_threads(1)
run_setting(snakemake.input.specimen, snakemake.wildcards.setting,  # noqa: F821
            snakemake.params.dem, snakemake.output.sim, snakemake.output.metrics)  # noqa: F821
