"""Snakemake script of rule cut: the same call as `ctdem cut ASSEMBLY.h5 --diameter-mm D`."""

import logging

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(levelname)s %(name)s: %(message)s")

from ctdem.specimen import run_cut  # noqa: E402

out = snakemake.output  # noqa: F821
run_cut(snakemake.input.assembly, out.specimen,  # noqa: F821
        float(snakemake.wildcards.d) * 1e-3, snakemake.params.config,  # noqa: F821
        figure_path=out.figure)
