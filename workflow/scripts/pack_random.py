"""Snakemake script of rule pack_random: the same call as `ctdem pack --random --diameter-mm D`."""

import logging
import os

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(levelname)s %(name)s: %(message)s")

from ctdem import pack  # noqa: E402

out = snakemake.output  # noqa: F821
pack.run(None, out.assembly, snakemake.params.config,  # noqa: F821
         report=out.report, figure_dir=os.path.dirname(out.figure),
         diameter_m=snakemake.params.diameter_mm / 1e3,  # noqa: F821
         source=f"sample {snakemake.wildcards.sample} (image random)")  # noqa: F821
