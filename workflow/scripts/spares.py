"""Snakemake script of checkpoint spares: the spares of one round (ctdem.specimen.spares),
planned from whether the size-effect fit takes each specimen tested so far."""

import logging
from pathlib import Path

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(levelname)s %(name)s: %(message)s")

from ctdem.config import validate_config  # noqa: E402
from ctdem.formats.metrics import load_metrics  # noqa: E402
from ctdem.formats.spares import write_spares  # noqa: E402
from ctdem.report.inputs import Specimen  # noqa: E402
from ctdem.specimen.spares import plan_spares, replaced_by  # noqa: E402

log = logging.getLogger("spares")
config = validate_config(snakemake.params.config)  # noqa: F821
modes = tuple(config["report"]["fit_failure_modes"])
tested = {Path(path).parent.name: Specimen(Path(path).parent.name, load_metrics(path), None, modes)
          for path in snakemake.input.metrics}  # noqa: F821
verdicts = {name: spec.fitted for name, spec in tested.items()}
stands_in = {spare: test for test, spare in replaced_by(config, verdicts).items()}
pairs = [(stands_in[spare], spare) for spare in plan_spares(config, verdicts)
         if spare not in verdicts]
for test, spare in pairs:
    log.info("%s %s: the spare %s stands in for it", test, tested[test].mark, spare)
log.info("round %s: %d spare(s) of %d tests", snakemake.wildcards.round,  # noqa: F821
         len(pairs), len(tested))
write_spares(snakemake.output.spares, int(snakemake.wildcards.round), pairs)  # noqa: F821
