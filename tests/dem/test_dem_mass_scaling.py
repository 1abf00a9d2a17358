"""dem.mass_scaling: every mass and inertia times f, the automatic time step times sqrt(f)."""

import math

import h5py
import numpy as np
import pytest

from ctdem.config import validate_config
from ctdem.dem.driver import prepare, run_scene
from ctdem.dem.scene import materials_from_config
from ctdem.dem.synthetic import lattice_disc
from ctdem.errors import InputError

FAST = {"control": "velocity", "velocity_m_s": 0.05, "output_every_steps": 100,
        "progress_every_steps": 5000, "checkpoint_every_steps": 5000}


def _disc():
    cfg = validate_config({})
    return lattice_disc(0.012, 0.5e-3, materials_from_config(cfg["material"]), jitter=0.02,
                        seed=1, clusters=2)


def test_masses_inertias_and_dt_scale():
    scene = _disc()
    base = prepare(scene, validate_config({"dem": FAST}))
    scaled = prepare(scene, validate_config({"dem": {**FAST, "mass_scaling": 9.0}}))
    assert np.allclose(scaled.scene.m, 9.0 * scene.m, rtol=1e-15, atol=0)
    assert np.allclose(scaled.scene.inertia, 9.0 * scene.inertia, rtol=1e-15, atol=0)
    assert np.allclose(scaled.scene.cl_m, 9.0 * scene.cl_m, rtol=1e-15, atol=0)
    assert np.allclose(scaled.scene.cl_inertia, 9.0 * scene.cl_inertia, rtol=1e-15, atol=0)
    assert scaled.dt / base.dt == pytest.approx(3.0, rel=1e-12)
    assert scene.m is not scaled.scene.m  # the caller's scene is not changed


def _run(scene, tmp_path, f, vel, dmax=0.01):
    cfg = validate_config({"dem": {**FAST, "velocity_m_s": vel, "mass_scaling": f,
                                   "max_displacement_mm": dmax}})
    out = tmp_path / f"s{f}_{vel}.h5"
    run_scene(scene, cfg, out)
    with h5py.File(out) as h5:
        return (float(h5.attrs["mass_scaling"]), h5["series/t"][()], h5["series/v_top"][()],
                h5["series/P"][()])


def test_mass_scaling_is_the_same_run_as_a_faster_load(tmp_path):
    """m -> f m and t -> sqrt(f) t leave the equations invariant (local damping is
    rate-free): the run with 4x the mass at half the speed is the same run, step for step."""
    scene = _disc()
    f1, t1, v1, P1 = _run(scene, tmp_path, 1.0, 0.01)
    f4, t4, v4, P4 = _run(scene, tmp_path, 4.0, 0.005)
    assert (f1, f4) == (1.0, 4.0)
    assert np.array_equal(P1, P4) and np.array_equal(v1, v4)
    assert np.allclose(t4, 2.0 * t1, rtol=1e-14, atol=0)
    # and slow enough to be quasi-static: 4x the mass at the same speed, stiffness within 2 %
    _, _, v4b, P4b = _run(scene, tmp_path, 4.0, 0.01)
    k = [np.polyfit(v[v > 0.5 * v[-1]], P[v > 0.5 * v[-1]], 1)[0]
         for v, P in ((v1, P1), (v4b, P4b))]
    assert k[1] / k[0] == pytest.approx(1.0, abs=0.02)


def test_factor_below_one_is_refused():
    with pytest.raises(InputError):
        validate_config({"dem": {"mass_scaling": 0.5}})
    assert math.isclose(validate_config({})["dem"]["mass_scaling"], 1.0)
