"""Loading of the Brazilian test: the top body moves, the bottom one is fixed.

The controls of :data:`ctdem.dem.controls.CONTROLS` (the servo itself runs inside the
step kernel, ``_kernels_loading``, once per step):

- ``velocity``: the top body moves down at ``velocity_m_s``.
- ``cmod``: the top body's downward speed is ``gain (cmod_rate t - CMOD)``, clipped to
  ``+-servo_max_velocity_m_s``.  When the disc releases elastic energy after the peak,
  CMOD runs ahead of its target and the servo moves the top back up, so the
  snap-back branch of large discs is followed instead of jumped over.

CMOD is ``mean x(right gauge) - mean x(left gauge)`` minus its initial value; P is the
force of the specimen on the top body, positive in compression; the displacement
``v_top`` is the downward motion of the top body since the start.
"""

from __future__ import annotations

import numpy as np

from ctdem.dem.controls import CONTROLS
from ctdem.dem.layout import (
    PRM_CMOD0,
    PRM_CMOD_GAIN,
    PRM_CMOD_RATE,
    PRM_CONTROL,
    PRM_V_MAX,
    PRM_VELOCITY,
)
from ctdem.errors import InputError

__all__ = ["configure", "cmod_now", "top_displacement"]


def configure(state, dem: dict) -> None:
    """Set the loading parameters of ``state`` from the ``dem`` config section."""
    scene = state.scene
    if scene.top.size == 0 or scene.bottom.size == 0:
        raise InputError(scene.source, "/loading/top", "no loading bodies",
                         "cut the specimen with loading bodies (ctdem cut / import)")
    control = CONTROLS[dem["control"]]
    if control.needs_gauge and (scene.cmod_left.size == 0 or scene.cmod_right.size == 0):
        raise InputError(scene.source, "/cmod/left", "no CMOD gauge for CMOD control",
                         "add /cmod/{left,right} or set dem.control: velocity")
    prm = state.prm
    prm[PRM_CONTROL] = float(control.kernel_id)
    prm[PRM_VELOCITY] = dem["velocity_m_s"]
    prm[PRM_CMOD_RATE] = dem["cmod_rate_m_s"]
    prm[PRM_CMOD_GAIN] = dem["cmod_gain_per_s"]
    prm[PRM_V_MAX] = dem["servo_max_velocity_m_s"]
    prm[PRM_CMOD0] = _gauge(scene, state.p["x"]) if scene.cmod_left.size else 0.0


def _gauge(scene, x):
    return float(np.mean(x[scene.cmod_right]) - np.mean(x[scene.cmod_left]))


def cmod_now(state) -> float:
    """CMOD at the current positions (m)."""
    if state.scene.cmod_left.size == 0:
        return 0.0
    return _gauge(state.scene, state.p["x"]) - float(state.prm[PRM_CMOD0])


def top_displacement(state) -> float:
    """Downward displacement of the top loading body since the start (m)."""
    top = state.scene.top[0]
    return float(state.scene.y[top] - state.p["y"][top])
