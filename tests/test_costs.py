"""The workflow's cost model (ctdem.costs) against numbers worked out by hand."""

import math

import pytest

from ctdem import costs
from ctdem.config import validate_config
from ctdem.memory import predict_memory_bytes

#: spheres per mm^2 of solid of the default matrix grading (0.35-0.5 mm 9.1 %, 0.5-1 30.3 %,
#: 1-2 60.6 %): 0.091 / (pi/4 0.35 0.5) + 0.303 / (pi/4 0.5 1) + 0.606 / (pi/4 1 2)
N_A_PER_MM2 = 0.66208 + 0.77158 + 0.38579


@pytest.fixture(scope="module")
def config():
    return validate_config({})


def test_spheres_per_solid_area_of_the_default_grading(config):
    n_a = costs.spheres_per_solid_area(config["pack"]["matrix_grading"])
    assert n_a * 1e-6 == pytest.approx(N_A_PER_MM2, rel=1e-4)


def test_particles_of_a_45_mm_disc(config):
    # 0.9 x pi 45^2 / 4 mm^2 x 1.81945 per mm^2 = 0.9 x 1590.43 x 1.81945 = 2604.3
    # (the sample's D45 discs have 2569)
    assert costs.particles(45, config) == pytest.approx(2604.3, rel=1e-4)


def test_time_step_from_the_smallest_sphere(config):
    # 0.8 x 0.75 x 0.35e-3 m x sqrt(2600 / 15e9) = 0.6 x 1.45716e-7 = 8.7429e-8 s
    # (the sample's discs ran at 8.81e-8 to 9.17e-8 s)
    assert costs.time_step_s(config) == pytest.approx(8.7429e-8, rel=1e-4)
    fixed = validate_config({"dem": {"dt_s": 1e-8}})
    assert costs.time_step_s(fixed) == 1e-8
    scaled = validate_config({"dem": {"mass_scaling": 4.0}})
    assert costs.time_step_s(scaled) == pytest.approx(2 * 8.7429e-8, rel=1e-4)


def test_steps_are_the_solvers_bound_capped_by_max_steps(config):
    # 3 x 4 x 0.045 m x 25 / 15000 / (0.002 m/s x 8.7429e-8 s) = 9.0e-4 / 1.74859e-10
    assert costs.steps(45, config) == pytest.approx(5.1470e6, rel=1e-4)
    capped = validate_config({"dem": {"max_steps": 1000}})
    assert costs.steps(45, capped) == 1000


def test_simulate_runtime_from_particles_steps_and_the_measured_throughput(config):
    # (120 s + 1.5 x 2604.3 x 5.1470e6 / 1e7) / 60 = (120 + 2010.6) / 60 = 35.5 -> 36 minutes
    assert costs.simulate_runtime_min(45, config) == 36
    assert costs.simulate_runtime_min(45, config, attempt=2) == 72


def test_expected_steps_and_runtime_from_the_measured_end_of_a_test(config):
    # 0.72 x 0.045 m x 25 / 15000 / (0.002 m/s x 8.7429e-8 s) = 5.4e-5 / 1.74858e-10
    assert costs.expected_steps(45, config) == pytest.approx(3.0882e5, rel=1e-4)
    # 3 s + 2604.3 x 3.0882e5 / 1e7 = 3 + 80.43 -> 84 s
    assert costs.simulate_expected_runtime_s(45, config) == 84
    # the expectation is the bound's END_STRAIN / (END_OVER_PEAK PEAK_STRAIN_FACTOR)
    assert costs.expected_steps(45, config) / costs.steps(45, config) == pytest.approx(
        0.72 / 12.0, rel=1e-12)
    capped = validate_config({"dem": {"max_steps": 1000}})
    assert costs.expected_steps(45, capped) == 1000
    velocity = validate_config({"dem": {"control": "velocity", "velocity_m_s": 0.05}})
    assert costs.expected_steps(45, velocity) == pytest.approx(
        0.88 * 0.045 * 25 / 15000 / (0.05 * 8.7429e-8), rel=1e-4)


def test_simulate_memory_is_the_solvers_prediction_with_its_margin(config):
    # 2605 particles, 2e7 / 500 + 1 = 40001 rows: 338.36 MB x 1.25 = 422.95 -> 423 MB
    need = predict_memory_bytes(2605, n_rows=40001)
    assert need == pytest.approx(338.36e6, rel=1e-4)
    assert costs.simulate_mem_mb(45, config) == math.ceil(1.25 * need / 1e6) == 423


def test_threads_follow_the_solvers_switch_to_parallel_kernels(config):
    assert costs.simulate_threads(45, config) == 1
    # 150 mm: 0.9 x 17671 mm^2 x 1.819 = 28,940 particles, above parallel_min_particles 4096
    assert costs.simulate_threads(150, config) == costs.PARALLEL_THREADS == 2


def test_a_preset_changes_the_steps_as_the_solver_applies_it(config):
    # fast's velocity v and dt_safety s from the shipped presets (chosen by the trade study);
    # the critical step of the D45 disc is 8.7429e-8 s / 0.8 = 1.09286e-7 s, so the steps are
    # 3 x 5 x 0.045 x 25 / 15000 / (v x 1.09286e-7 s x s) = 1.125e-3 m / (v dt)
    from ctdem.dem.presets import load_presets

    dem = load_presets()["presets"]["fast"]["dem"]
    assert dem["control"] == "velocity"
    fast = validate_config({"dem": {"preset": "fast"}})
    dt_s = 1.09286e-7 * dem["dt_safety"]
    assert costs.steps(45, fast) == pytest.approx(1.125e-3 / (dem["velocity_m_s"] * dt_s),
                                                  rel=1e-3)
    assert costs.steps(45, fast) < costs.steps(45, config) / 2  # fast is faster than default


def test_report_resources_grow_with_the_specimens():
    # 2 x (10 + 7.5 x 9) s = 155 s -> 3 min; 2 x (300 + 150 x 9) MB = 3300 MB
    assert costs.report_runtime_min(9) == 3
    assert costs.report_mem_mb(9) == 3300


def test_the_step_bound_agrees_with_the_solvers():
    from ctdem.dem import guard
    from ctdem.dem.controls import CONTROLS
    from ctdem.dem.presets import PRESETS_FILE

    assert costs.END_OVER_PEAK == guard.END_OVER_PEAK
    assert costs.PEAK_STRAIN_FACTOR == {n: c.peak_strain_factor for n, c in CONTROLS.items()}
    assert costs.RATE_KEY == {n: c.rate_key for n, c in CONTROLS.items()}
    assert costs.PRESETS_FILE == PRESETS_FILE


def test_particles_of_a_random_mesostructure_follow_its_own_grading(tmp_path):
    """The estimate from pack.random.grading against a packed random disc (paper grading)."""
    from ctdem.config import load_config
    from ctdem.pack.random import pack_random

    paper = load_config("config/paper.yaml")
    estimate = costs.particles(30.0, paper, random=True)
    packed = pack_random(0.030, paper["pack"], seed=0, source="paper.yaml").n
    # RANDOM_SOLID_FRACTION is the largest measured fraction (1.04, this disc's) rounded up
    assert packed <= estimate <= 1.05 * packed
    d_min = min(c["d_min_mm"] for c in paper["pack"]["random"]["grading"])
    assert costs.time_step_s(paper, random=True) == pytest.approx(
        costs.time_step_s(paper) * d_min / 0.35, rel=1e-12)
