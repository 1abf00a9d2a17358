"""Snakemake script of rule report: the same call as `ctdem report METRICS... -o DIR`."""

import logging
from pathlib import Path

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(levelname)s %(name)s: %(message)s")

import ctdem.report  # noqa: E402
from ctdem.config import validate_config  # noqa: E402

inp = snakemake.input  # noqa: F821
ctdem.report.run(list(inp.metrics), Path(snakemake.output.pdf).parent,  # noqa: F821
                 validate_config(snakemake.params.config), sims=list(inp.sims),  # noqa: F821
                 extra_figures=[*([inp.overlay] if "overlay" in inp.keys() else []),
                                *inp.packing],
                 input_tables=[inp.phase_fractions] if "phase_fractions" in inp.keys() else [],
                 sample=snakemake.params.sample)  # noqa: F821
