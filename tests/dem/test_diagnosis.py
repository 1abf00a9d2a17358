"""ctdem.dem.diagnosis: the advice of an energy-residual stop follows what the ledger shows."""

import numpy as np

from ctdem.dem.diagnosis import residual_advice


def _rows(n=30, **terms):
    base = {"W": np.linspace(0, 1.0, n), "kinetic": np.zeros(n), "friction": np.zeros(n),
            "residual": np.linspace(0, 0.2, n)}
    base.update(terms)
    return base


def test_a_fast_loading_is_told_to_slow_down():
    advice = residual_advice(_rows(kinetic=np.linspace(0, 0.2, 30)), np.zeros(30),
                             rate_key="cmod_rate_m_s")
    assert "20% of W" in advice and "dem.cmod_rate_m_s" in advice


def test_a_residual_that_mirrors_friction_points_at_chattering_contacts():
    n = 30
    # openings book stored energy as friction: friction up, the residual down as much
    chatter = _rows(friction=np.linspace(0, 0.19, n), residual=-np.linspace(0, 0.2, n))
    advice = residual_advice(chatter, np.zeros(n), rate_key="velocity_m_s")
    assert "loading_stiffness_factor" in advice
    # a residual that grows beside friction is not explained by it
    assert "loading_stiffness_factor" not in residual_advice(
        _rows(friction=np.linspace(0, 0.19, n)), np.zeros(n), rate_key="velocity_m_s")


def test_a_burst_of_breaks_asks_for_a_smaller_step():
    broken = np.concatenate([np.full(20, 3), np.linspace(3, 300, 10)])
    advice = residual_advice(_rows(), broken, rate_key="velocity_m_s")
    assert advice.startswith("297 of 300 broken bonds broke") and "dem.dt_safety" in advice


def test_otherwise_the_step():
    assert residual_advice(_rows(), np.full(30, 5), rate_key="velocity_m_s") == \
        "lower dem.dt_safety"
