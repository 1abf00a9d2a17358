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


def test_a_disc_the_loaders_lost_is_called_a_failed_test_not_a_fast_one():
    """The paper's random D74 disc: P rose to 12 N at the first contact, then the plate knocked
    the disc away (P = 0, kinetic energy 25-57 % of W) while the ledger drifted."""
    n = 30
    P = np.concatenate([np.linspace(0, 12.0, 10), np.linspace(12.0, 0, 5), np.zeros(15)])
    rows = _rows(kinetic=np.linspace(0, 0.25, n))
    advice = residual_advice(rows, np.zeros(n), rate_key="velocity_m_s", P=P)
    assert advice.startswith("P has been 0 for the last 5 rows after carrying up to 12 N")
    assert "lost the specimen" in advice and "25% of W" in advice
    # still carried at the end: the kinetic share decides, as before
    assert "too fast" in residual_advice(rows, np.zeros(n), rate_key="velocity_m_s",
                                         P=np.linspace(0, 12.0, n))
