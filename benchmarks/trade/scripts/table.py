"""Snakemake script of rule trade_table: table, summary, Pareto figures, presets."""

import logging
import sys
from pathlib import Path

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(levelname)s %(name)s: %(message)s")
sys.path.insert(0, str(Path(snakemake.scriptdir).parent))  # noqa: F821

from tradelib import finish  # noqa: E402

finish(snakemake.params.study, snakemake.params.out, snakemake.output)  # noqa: F821
