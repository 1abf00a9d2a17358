"""Snakemake script of rule cut: the same call as `ctdem cut ASSEMBLY.h5 --diameter-mm D`."""

import logging

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(levelname)s %(name)s: %(message)s")

from ctdem import specimen  # noqa: E402

out = snakemake.output  # noqa: F821
specimen.run(snakemake.input.assembly, out.specimen, snakemake.params.config,  # noqa: F821
             diameter_m=float(snakemake.wildcards.d) * 1e-3, figure=out.figure)  # noqa: F821
