"""A run the solver ended before its stop criterion is flagged as incomplete, never silently."""

import logging

import pytest

import ctdem.analysis
from ctdem.analysis.completeness import completeness
from ctdem.config import defaults
from ctdem.formats.metrics import load_metrics
from simfactory import STOP_CRITERION, make_sim


def _analyze(tmp_path, caplog, **kwargs):
    sim = tmp_path / "sim.h5"
    make_sim(sim, **kwargs)
    with caplog.at_level(logging.WARNING, logger="ctdem"):
        ctdem.analysis.run(sim, tmp_path / "metrics.json", defaults())
    return load_metrics(tmp_path / "metrics.json"), sim


def test_a_run_stopped_by_max_steps_is_incomplete_and_warned(tmp_path, caplog):
    m, sim = _analyze(tmp_path, caplog, stop_reason="max_steps")
    assert m["stop_reason"] == "max_steps"
    assert m["complete"] is False and m["complete_from"] == "stop_reason"
    warnings = [r for r in caplog.records if r.levelno == logging.WARNING]
    assert len(warnings) == 1
    text = warnings[0].getMessage()
    assert str(sim) in text
    assert "stopped by max_steps before the stop criterion" in text
    assert "sigma_max is a lower bound" in text and "dem.max_steps" in text


def test_a_run_ended_by_the_stop_criterion_is_complete_without_a_warning(tmp_path, caplog):
    m, _ = _analyze(tmp_path, caplog)
    assert m["stop_reason"] == STOP_CRITERION
    assert m["complete"] is True and m["complete_from"] == "stop_reason"
    assert not [r for r in caplog.records if r.levelno >= logging.WARNING]


def test_without_the_attribute_completeness_is_inferred_from_the_series(tmp_path, caplog):
    m, _ = _analyze(tmp_path, caplog, stop_reason=None)  # P falls to 0.2 P_max after the peak
    assert m["stop_reason"] == "unknown"
    assert m["complete"] is True and m["complete_from"] == "series"
    assert not [r for r in caplog.records if r.levelno >= logging.WARNING]


@pytest.mark.parametrize("reason", ["displacement limit", "CMOD limit"])
def test_every_limit_is_incomplete_even_after_the_peak(reason):
    fell = [0.0, 1.0, 0.1]  # P fell far: still not the stop criterion
    assert completeness(reason, fell) == {"stop_reason": reason, "complete": False,
                                          "complete_from": "stop_reason"}
    assert completeness("P below 0.10 P_max after the peak", fell)["complete"] is True


@pytest.mark.parametrize("P, complete", [([0.0, 0.5, 1.0], False),  # peak at the end
                                         ([0.0, 1.0, 0.6], False),  # fell, not below 0.5
                                         ([0.0, 1.0, 0.49], True), ([], False)])
def test_the_series_rule_needs_a_fall_below_half_the_peak(P, complete):
    for absent in (None, ""):
        verdict = completeness(absent, P)
        assert verdict == {"stop_reason": "unknown", "complete": complete,
                           "complete_from": "series"}
