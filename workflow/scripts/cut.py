"""Snakemake script of rule cut: `ctdem cut ASSEMBLY.h5 --diameter-mm D [--angle-deg A]` for
the replicate the wildcard names (ctdem.specimen.replicates, resolved by the rule)."""

import logging

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(levelname)s %(name)s: %(message)s")

from ctdem import specimen  # noqa: E402
from ctdem.specimen.replicates import Replicate  # noqa: E402

out = snakemake.output  # noqa: F821
rep = Replicate(**snakemake.params.replicate)  # noqa: F821
specimen.run(snakemake.input.assembly, out.specimen, snakemake.params.config,  # noqa: F821
             diameter_m=rep.diameter_mm * 1e-3, angle_deg=rep.angle_deg,
             center_index=rep.center_index, replicate=rep.replicate, seed=rep.seed,
             figure=out.figure)
