"""Snakemake script of rule trade_specimen: `ctdem pack` (+ `--random`) then `ctdem cut`."""

import logging
import sys
from pathlib import Path

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(levelname)s %(name)s: %(message)s")
sys.path.insert(0, str(Path(snakemake.scriptdir).parent))  # noqa: F821

from tradelib import make_specimen  # noqa: E402

make_specimen(snakemake.wildcards.spec, snakemake.params.variant,  # noqa: F821
              snakemake.params.diameter_mm, snakemake.input.phases,  # noqa: F821
              snakemake.output.specimen)  # noqa: F821
