"""The macroscopic response of a rectangle at one set of micro-parameters.

:func:`respond` gives the rectangle the ``material`` section's contact law and runs the
virtual tests asked for (:func:`ctdem.calibrate.virtual.uniaxial`), then measures them
(:func:`ctdem.calibrate.measure.measure`):

- ``E_Pa`` and ``nu`` from the compression test's gauge (from the tension test when no
  compression test runs), over its elastic window;
- ``f_t_Pa``: the tension test's peak stress; ``f_c_Pa``: the compression test's.

Each test's strain scale follows the micro-parameter that governs its failure, so that the
test stays similar to itself when the parameters change: ``T / E_c`` in tension and
:data:`COMPRESSION_STRAIN_FACTOR` ``C / E_c`` in compression.  Scaling ``E_c`` by ``k``
then scales the strains of the whole run by ``1/k`` and leaves every force as it was, and
scaling ``T`` and ``C`` together by ``k`` scales every force and displacement by ``k``:
the search of :mod:`ctdem.calibrate.search` relies on both.  The compression peak came at
5.5 ``C / E_c`` on a regular lattice (its first-slip closed form) and near ``C / E_c`` on
the sample's assembly, hence a factor 2 and :data:`MAX_STRAIN_SCALES` 4 (up to 8
``C / E_c``).
"""

from __future__ import annotations

import dataclasses

from ctdem.calibrate.measure import ELASTIC_WINDOW, measure
from ctdem.calibrate.virtual import uniaxial
from ctdem.dem.scene import materials_from_config

__all__ = ["respond", "strain_scale", "TESTS", "COMPRESSION_STRAIN_FACTOR",
           "MAX_STRAIN_SCALES"]

#: the virtual tests, in the order they run
TESTS = ("tension", "compression")
#: the compression test's strain scale over ``C / E_c``
COMPRESSION_STRAIN_FACTOR = 2.0
#: a test stops at this many strain scales, peak or not
MAX_STRAIN_SCALES = 4.0


def strain_scale(material: dict, mode: str) -> float:
    """The strain scale of a test: ``T / E_c`` (tension) or 2 ``C / E_c`` (compression).

    Examples
    --------
    >>> strain_scale({"matrix_E_GPa": 10.0, "matrix_T_MPa": 20.0, "matrix_C_MPa": 50.0},
    ...              "compression")
    0.01
    """
    e_c = 1e3 * material["matrix_E_GPa"]  # MPa
    if mode == "tension":
        return material["matrix_T_MPa"] / e_c
    return COMPRESSION_STRAIN_FACTOR * material["matrix_C_MPa"] / e_c


def respond(rect, config, *, tests=TESTS, steps_to_peak=10000, window=ELASTIC_WINDOW) -> dict:
    """E, nu, f_t and f_c of a rectangle with the contact law of ``config["material"]``.

    Parameters
    ----------
    rect : Rectangle
        From :func:`ctdem.calibrate.rectangle.lattice_rectangle` or
        :func:`~ctdem.calibrate.rectangle.cut_rectangle`; its scene's materials are replaced
        by those of ``config["material"]`` (the rectangle itself is left as it is).
    config : dict
        Validated configuration (``material``, ``dem``).
    tests : iterable of {"tension", "compression"}
        The tests to run: tension gives ``f_t_Pa``, compression ``f_c_Pa``; either gives
        ``E_Pa`` and ``nu`` (the compression test's when both run).
    steps_to_peak : int
        Steps to each test's strain scale (:func:`strain_scale`).
    window : (float, float)
        Elastic stage as shares of each test's peak stress (:mod:`ctdem.calibrate.measure`).

    Returns
    -------
    dict
        ``E_Pa``, ``nu`` and ``f_t_Pa`` / ``f_c_Pa`` for the tests run; ``how`` (per value:
        ``test``, and ``strain_window`` for E and nu, ``peak_strain`` and ``peak_reached`` for
        a strength); ``tests`` (each :func:`measure` result plus ``dt_s``,
        ``platen_velocity_m_s``, ``transits_to_scale``, ``grip_bonds``, ``strain_scale``,
        ``particle_steps``); ``width_m``, ``height_m``, ``thickness_m``, ``particles``,
        ``source``.

    Examples
    --------
    >>> from ctdem.config import defaults
    >>> from ctdem.calibrate.rectangle import lattice_rectangle
    >>> config = defaults()
    >>> rect = lattice_rectangle(0.012, 0.048, 0.5e-3,
    ...                          materials_from_config(config["material"]))
    >>> result = respond(rect, config)  # doctest: +SKIP
    """
    material = config["material"]
    scene = dataclasses.replace(rect.scene, materials=materials_from_config(material))
    rect = dataclasses.replace(rect, scene=scene)
    runs = {}
    for mode in (m for m in TESTS if m in tests):
        scale = strain_scale(material, mode)
        test = uniaxial(rect, config, mode, strain_scale=scale, steps_to_peak=steps_to_peak,
                        max_strain_scales=MAX_STRAIN_SCALES)
        runs[mode] = dict(measure(test, window), strain_scale=scale,
                          particle_steps=scene.n * int(test["series"]["step"][-1]),
                          **{k: test[k] for k in ("dt_s", "platen_velocity_m_s",
                                                  "transits_to_scale", "grip_bonds")})
    elastic = "compression" if "compression" in runs else "tension"
    out = {"E_Pa": runs[elastic]["E_Pa"], "nu": runs[elastic]["nu"]}
    how = {key: {"test": elastic, "strain_window": runs[elastic]["window"]["strain_axial"],
                 "stress_share": runs[elastic]["window"]["stress_share"]}
           for key in ("E_Pa", "nu")}
    for mode, key in (("tension", "f_t_Pa"), ("compression", "f_c_Pa")):
        if mode in runs:
            out[key] = runs[mode]["strength_Pa"]
            how[key] = {"test": mode, "peak_strain": runs[mode]["peak_strain"],
                        "peak_reached": runs[mode]["peak_reached"]}
    return dict(out, how=how, tests=runs, width_m=rect.width_m, height_m=rect.height_m,
                thickness_m=scene.thickness_m, particles=scene.n, source=rect.source)
