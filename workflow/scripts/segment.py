"""Snakemake script of rule segment: the same call as `ctdem segment IMAGE -o PHASES.h5`."""

import logging

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(levelname)s %(name)s: %(message)s")
logging.captureWarnings(True)

from ctdem import segment  # noqa: E402

out = snakemake.output  # noqa: F821
params = snakemake.params  # noqa: F821
segment.run(snakemake.input.image, out.phases, params.config,  # noqa: F821
            pixel_size_mm=params.pixel_size_mm, slice_index=params.slice, overlay=out.overlay,
            fractions=out.fractions, aggregates=out.aggregates,
            model_output=out.get("model"),
            pixel_size_is_assumption=params.pixel_size_is_assumption)
