"""The loading controls, one entry each: a new control is one entry here plus its kernel.

Each :class:`Control` says what the solver needs of it: its kernel id (the branch of
:func:`ctdem.dem._kernels_loading.top_velocity` that moves the top body), the ``dem`` key
of its nominal rate (read by the guard's inertial number and raised by the rate guard),
the peak-strain factor that sizes the rate guard, and whether it needs a CMOD gauge.  The
config schema's ``dem.control`` enum lists the same names (a test checks it).
"""

from __future__ import annotations

import dataclasses

from ctdem.dem._kernels_loading import CONTROL_CMOD, CONTROL_VELOCITY

__all__ = ["Control", "CONTROLS", "nominal_rate"]


@dataclasses.dataclass(frozen=True)
class Control:
    """A loading control.

    Attributes
    ----------
    name : str
        ``dem.control``.
    kernel_id : int
        The branch of the loading kernel (``SimState.prm[PRM_CONTROL]``).
    rate_key : str
        The ``dem`` key of the nominal loading rate (m/s).
    peak_strain_factor : float
        The peak displacement of the top body (velocity control) or the CMOD at the peak
        (CMOD control) over ``D T / E_matrix``: an upper bound, used only to size the rate
        guard.  Measured (velocity control): v_peak/D = 0.6-11.8 T/E, v_end/D = 0.6-12.1
        T/E and CMOD_end/D up to 10 T/E on the lattice discs of the tests, the CT D25 disc
        and the random D40 discs of benchmarks/trade (BENCHMARKS.md "trade").
    needs_gauge : bool
        The control reads the CMOD gauge (a specimen without one is refused).
    """

    name: str
    kernel_id: int
    rate_key: str
    peak_strain_factor: float
    needs_gauge: bool


#: every loading control by name
CONTROLS = {c.name: c for c in (
    Control("velocity", CONTROL_VELOCITY, "velocity_m_s", 5.0, False),
    Control("cmod", CONTROL_CMOD, "cmod_rate_m_s", 4.0, True),
)}


def nominal_rate(dem) -> float:
    """The nominal loading rate (m/s) of the ``dem`` config section's control."""
    return dem[CONTROLS[dem["control"]].rate_key]
