"""Snakemake script of rule pack: the same call as `ctdem pack PHASES.h5`."""

import logging
import os

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(levelname)s %(name)s: %(message)s")

from ctdem import pack  # noqa: E402

out = snakemake.output  # noqa: F821
pack.run(snakemake.input.phases, out.assembly, snakemake.params.config,  # noqa: F821
         report=out.report, figure_dir=os.path.dirname(out.figure))
