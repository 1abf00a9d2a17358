"""Snakemake script of rule size_effect: the size-effect table across samples, the replicates
of every sample of a series pooled (ctdem.report.combined)."""

import logging

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(levelname)s %(name)s: %(message)s")

from ctdem.config import validate_config  # noqa: E402
from ctdem.report.combined import write_combined  # noqa: E402

# a run's folder holds one folder per specimen, each with its metrics.json
entries = [{"metrics": path, **snakemake.params.origins[path.rsplit("/", 2)[0]]}  # noqa: F821
           for path in snakemake.input.metrics]  # noqa: F821
write_combined(entries, snakemake.output.table, snakemake.output.replicates,  # noqa: F821
               validate_config(snakemake.params.config))  # noqa: F821
