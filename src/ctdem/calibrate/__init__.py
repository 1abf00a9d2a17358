"""Stage ``calibrate``: virtual uniaxial tests of a rectangle and their macroscopic constants.

:func:`run` puts a rectangle (a regular lattice, :func:`lattice_rectangle`, or a cut of an
assembly, :func:`cut_rectangle`) through a tension and a compression test between clamped,
bonded platens (:mod:`ctdem.calibrate.virtual`) and measures E, nu and the strengths
(:mod:`ctdem.calibrate.measure`); :mod:`ctdem.calibrate.closedform` holds the triangular
lattice's closed-form answers the tests check them against.  No optimisation loop yet.
"""

from __future__ import annotations

from ctdem.calibrate.closedform import triangular_elastic_constants, triangular_strengths
from ctdem.calibrate.measure import ELASTIC_WINDOW, measure
from ctdem.calibrate.rectangle import MIN_ACROSS, Rectangle, cut_rectangle, lattice_rectangle
from ctdem.calibrate.virtual import uniaxial

__all__ = ["run", "Rectangle", "lattice_rectangle", "cut_rectangle", "uniaxial", "measure",
           "triangular_elastic_constants", "triangular_strengths", "ELASTIC_WINDOW",
           "MIN_ACROSS", "COMPRESSION_STRAIN_FACTOR"]

#: the compression test's strain scale over the tension test's (``T / E`` of the matrix)
COMPRESSION_STRAIN_FACTOR = 3.0


def run(rect, config, *, steps_to_peak=10000, window=ELASTIC_WINDOW) -> dict:
    """Tension and compression tests of a rectangle: E, nu, f_t and f_c, with their windows.

    Parameters
    ----------
    rect : Rectangle
        From :func:`lattice_rectangle` or :func:`cut_rectangle`.
    config : dict
        Validated configuration (``material``, ``dem``).
    steps_to_peak : int
        Steps to the strain scale of each test (``T / E`` of the matrix in tension,
        :data:`COMPRESSION_STRAIN_FACTOR` times that in compression).
    window : (float, float)
        Elastic stage as shares of each test's peak stress (:mod:`ctdem.calibrate.measure`).

    Returns
    -------
    dict
        ``E_Pa`` and ``nu`` (compression test's gauge fit), ``f_t_Pa`` (peak stress of the
        tension test), ``f_c_Pa`` (peak stress of the compression test), ``windows``
        (``{"tension": ..., "compression": ...}``, the strain windows of the fits), ``tests``
        (each :func:`measure` result plus ``dt_s``, ``platen_velocity_m_s``,
        ``transits_to_scale``, ``grip_bonds``), ``width_m``, ``height_m``, ``thickness_m``,
        ``source``.

    Examples
    --------
    >>> from ctdem.config import defaults
    >>> from ctdem.dem.scene import materials_from_config
    >>> config = defaults()
    >>> rect = lattice_rectangle(0.012, 0.024, 0.5e-3,
    ...                          materials_from_config(config["material"]))
    >>> result = run(rect, config)  # doctest: +SKIP
    """
    material = config["material"]
    scale = material["matrix_T_MPa"] / (1e3 * material["matrix_E_GPa"])
    tests = {}
    for mode, factor in (("tension", 1.0), ("compression", COMPRESSION_STRAIN_FACTOR)):
        test = uniaxial(rect, config, mode, strain_scale=factor * scale,
                        steps_to_peak=steps_to_peak)
        tests[mode] = dict(measure(test, window), **{k: test[k] for k in (
            "dt_s", "platen_velocity_m_s", "transits_to_scale", "grip_bonds")})
    return {"E_Pa": tests["compression"]["E_Pa"], "nu": tests["compression"]["nu"],
            "f_t_Pa": tests["tension"]["strength_Pa"],
            "f_c_Pa": tests["compression"]["strength_Pa"],
            "windows": {mode: t["window"] for mode, t in tests.items()}, "tests": tests,
            "width_m": rect.width_m, "height_m": rect.height_m,
            "thickness_m": rect.scene.thickness_m, "source": rect.source}
