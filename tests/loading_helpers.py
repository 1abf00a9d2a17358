"""Helpers of the loading-body tests: a perfectly round disc, and ``ctdem cut`` with a config."""

import numpy as np

from ctdem.cli import main
from ctdem.formats.assembly import Assembly


def round_disc(radius):
    """A constructed disc: one sphere of ``radius`` (m) at (0, 0), a perfectly round outline."""
    return Assembly(np.zeros(1), np.zeros(1), np.array([radius]), np.ones(1, np.uint8),
                    np.full(1, -1, np.int32), np.zeros(0), np.zeros(0), np.zeros(0),
                    np.zeros(0), 2600.0, 1e-3, "yade_sum", {})


def cut_with(assembly_file, tmp_path, config_text, name, diameter_mm=18):
    """``ctdem cut`` of ``assembly_file`` with the config ``config_text``.

    Returns
    -------
    code : int
        The exit code.
    out : Path
        The specimen file it was asked to write, ``tmp_path / (name + ".h5")``.
    """
    config = tmp_path / f"{name}.yaml"
    config.write_text(config_text)
    out = tmp_path / f"{name}.h5"
    code = main(["cut", str(assembly_file), "--diameter-mm", f"{diameter_mm:g}", "-o", str(out),
                 "--config", str(config)])
    return code, out
