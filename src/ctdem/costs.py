"""What each workflow job will cost (threads, memory, runtime), known before anything is cut.

The workflow's rules take their ``threads``, ``mem_mb`` and ``runtime`` from here, so that
``snakemake --profile profiles/slurm`` asks the scheduler for what a job needs.  Snakemake
evaluates these while it builds the DAG, before a specimen exists, so a simulation's cost is
estimated from the configuration alone, and simply:

- **particles** of a disc of diameter D: ``SOLID_FRACTION * pi D^2 / 4 * n_A``, with ``n_A``
  the spheres per unit solid area of ``pack.matrix_grading`` (:func:`spheres_per_solid_area`);
  of a random mesostructure (a samples-sheet row with image ``random``), ``pack.random.grading``
  and :data:`RANDOM_SOLID_FRACTION`.
  The model is one layer of spheres, so the disc's thickness (``pack.thickness_mm``) does
  not change the count.  Loading bodies, grains (rigid clusters of 1 mm spheres) and voids
  are lumped into :data:`SOLID_FRACTION`, measured on the sample's discs.
- **time step**: ``dem.dt_s``, or ``dem.dt_safety`` times the critical step estimated as
  ``DT_CRITICAL_FACTOR * d_min sqrt(rho f / E)`` (smallest sphere of the grading, density
  times ``dem.mass_scaling``, the stiffer of the matrix and ITZ moduli).
- **steps**: the solver's own bound (:func:`ctdem.dem.guard.estimate_steps`):
  ``END_OVER_PEAK * peak_strain_factor * D T / E / (rate dt)``, at most ``dem.max_steps``.
  On the sample's nine discs it is 10 to 86 times the steps the runs took (they stopped at
  0.14-1.2 D T / E of CMOD; lattice and random discs went to 10 D T / E, ctdem.dem.controls),
  so a job is not killed at its time limit; a tighter figure would be a measured one.
- **runtime**: ``SIMULATE_STARTUP_S + RUNTIME_SAFETY * particles * steps / throughput``, with
  the measured :data:`PARTICLE_STEPS_PER_S`, times Snakemake's ``attempt`` (a job killed at
  its limit is retried with twice the time, and resumes from its checkpoint).  A limit, not a
  prediction.
- **expected runtime** (the custom resource ``expected_runtime_s``, listed by a dry run):
  ``WARM_STARTUP_S + particles * expected_steps / throughput``, the steps from the measured
  median of the controlled displacement at the end of a test (:data:`END_STRAIN`) instead of
  the bound; the runs it was measured on took 0.19 to 1.76 times its steps (BENCHMARKS.md,
  paper, "the dry run's expected runtimes").
- **memory**: the solver's own prediction (:func:`ctdem.memory.predict_memory_bytes`, the
  one the run checks itself against) times :data:`MEMORY_MARGIN`.

``dem.preset`` is applied (its ``dem`` keys replace the configured ones) as the solver does.
The other stages take measured figures (:data:`STAGES`, the report's by specimen count).

Memory is in MB as Snakemake's ``mem_mb`` wants: bytes / 1e6 rounded up, which is also
enough when a scheduler reads it as MiB.  Runtime is in whole minutes (Snakemake's
``runtime``).  Only the standard library and :mod:`yaml` are imported: this runs while
Snakemake parses the DAG.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import yaml

from ctdem.memory import predict_memory_bytes

__all__ = ["StageCost", "STAGES", "spheres_per_solid_area", "particles", "time_step_s",
           "steps", "expected_steps", "simulate_threads", "simulate_mem_mb",
           "simulate_runtime_min", "simulate_expected_runtime_s", "report_mem_mb",
           "report_runtime_min", "PARTICLE_STEPS_PER_S"]

#: Particle-steps per second of one simulate job, one thread, whole runs: the nine sample
#: discs at 2 mm/s (`snakemake -j2`, two jobs at a time, the 2-core AMD EPYC VM; particles
#: x steps over the run loop's wall time in the simulate jobs' logs) gave 1.02e7 to 1.12e7.  The
#: solver benchmark (BENCHMARKS.md "solver") gives 1.5e7 on a quiet VM, 7e6 in its slow group.
PARTICLE_STEPS_PER_S = 1.0e7
#: Runtime over the measured throughput: 1 / 1.5 of it, 6.7e6, is below the slow group.
RUNTIME_SAFETY = 1.5
#: Imports, loading the specimen and compiling the kernels on a node whose Numba cache is
#: cold (measured warm: 2.5-3 s, benchmark s minus the run's wall; cold compile not measured,
#: ctdem pack's was 25 s).
SIMULATE_STARTUP_S = 120.0
#: Imports, loading the specimen and the kernels from a warm Numba cache (2.5-3 s measured,
#: above): the expected runtime's fixed part.
WARM_STARTUP_S = 3.0
#: The controlled displacement at the end of a whole test over D T / E (T, E of the matrix),
#: the median of measured runs under the default bearing strips: CMOD control, rate x the
#: run's time (the controller's target; 0.14-1.17 on the sample pipeline's eleven discs of
#: 2026-12-25, median 0.72); velocity control, the top's displacement (0.59-1.15 on sixteen
#: D50 and D150 discs of the paper's CT series, median 0.88).  The solver's bound
#: (END_OVER_PEAK x PEAK_STRAIN_FACTOR) is 12 and 15.
END_STRAIN = {"cmod": 0.72, "velocity": 0.88}
#: Scene particles over pi D^2/4 times the grading's spheres per solid area: 0.882, 0.882
#: and 0.888 on the sample's D = 30, 38, 45 mm discs (1134, 1820, 2569 particles; the
#: D = 150 mm CT disc of BENCHMARKS.md, 28,359: 0.882), rounded up.
SOLID_FRACTION = 0.9
#: The same for a random mesostructure (``ctdem pack --random``, the Sect. 8 grading of
#: config/paper.yaml, seed 0): 1.04, 0.912 and 0.931 at D = 30, 74 and 100 mm (2052, 10,851
#: and 20,227 spheres; the paper's 10k and 19k at 74 and 100 mm; a small disc holds fewer
#: large grains, so more spheres), the largest rounded up: an estimate that does not fall short.
RANDOM_SOLID_FRACTION = 1.05
#: The critical step over ``d_min sqrt(rho / E)``: 0.755-0.786 on the nine sample discs
#: (critical 1.101e-7 to 1.146e-7 s with d_min 0.35 mm, 2600 kg/m^3, 15 GPa); the smaller
#: end, so that steps are not underestimated.
DT_CRITICAL_FACTOR = 0.75
#: The solver's memory prediction (an upper bound: 322.6 MiB predicted, 196 MB resident
#: measured on D45_a060_s0) times this, for the estimated particle count.
MEMORY_MARGIN = 1.25
#: Threads of a simulate job whose scene runs the parallel kernels (dem.parallel_min_particles
#: and more): 2 threads measured 1.6-1.9x (20k) and 1.9-2.0x (170k) one on an idle machine
#: (BENCHMARKS.md, solver); more are not measured.
PARALLEL_THREADS = 2
#: The solver's step bound (ctdem.dem.guard.END_OVER_PEAK and each control's
#: peak_strain_factor and rate key in ctdem.dem.controls.CONTROLS; a test checks they agree).
END_OVER_PEAK = 3.0
PEAK_STRAIN_FACTOR = {"cmod": 4.0, "velocity": 5.0}
RATE_KEY = {"cmod": "cmod_rate_m_s", "velocity": "velocity_m_s"}
#: The presets file of ``dem.preset`` (ctdem.dem.presets.PRESETS_FILE).
PRESETS_FILE = Path(__file__).with_name("dem") / "presets.yaml"


@dataclass(frozen=True)
class StageCost:
    """Resources of one job of a stage whose cost does not depend on the configuration.

    Attributes
    ----------
    mem_mb : int
        Memory, MB.
    runtime_min : int
        Wall time, minutes.
    """

    mem_mb: int
    runtime_min: int


#: Measured on the 2-core VM (load about 1), one job, `/usr/bin/time` (wall s, max resident
#: MB), on the sample: segment 4.3 s, 220 MB (a 2000 x 2000 phantom: 4.3-6.7 s, BENCHMARKS.md
#: segment); pack 3.4 s warm (28.6 s with a cold Numba cache), 206 MB; cut D = 45 mm 3.1 s,
#: 202 MB; analyze D45_a060_s0 1.3 s, 63 MB (the FPZ search alone takes up to 5.5 s at
#: D = 290 mm); export 1.2 s, 67 MB (a 170k-particle snapshot in under 10 s).  Asked: five
#: times the memory or more; 5 minutes for cut and analyze (batched by the slurm profile, a
#: batch adds them up), 10 for export, 15 for pack and segment (larger slices).
STAGES = {
    "segment": StageCost(mem_mb=2000, runtime_min=15),
    "pack": StageCost(mem_mb=2000, runtime_min=15),
    "cut": StageCost(mem_mb=1000, runtime_min=5),
    "analyze": StageCost(mem_mb=500, runtime_min=5),
    # one round of the sample's spares (specimen.spares): nine metrics.json judged in 2 s
    "spares": StageCost(mem_mb=500, runtime_min=5),
    "export": StageCost(mem_mb=1000, runtime_min=10),
    # the table across samples of 1000 replicates (sweep.max_simulations' default; copies of
    # a real metrics.json): 5.0 s, 241 MB resident
    "size_effect": StageCost(mem_mb=1000, runtime_min=5),
    # the sample's calibration, targets E, f_t, f_c: 5 test sets on 982 particles in 8.4 s
    # (BENCHMARKS.md "calibrate"); an hour leaves room for larger rectangles and nu targets
    "calibrate": StageCost(mem_mb=2000, runtime_min=60),
}
#: The report of n specimens: 10.4 s for 1, 16.3 s for 3, 63 s and 1077 MB resident for the
#: nine sample discs (BENCHMARKS.md "analyze and report"; the nine measured like STAGES); with
#: its PNGs written by a forked child (ctdem.report.pngs), the two processes' resident sets
#: add up to 1655 MB for the nine (shared pages counted twice).
REPORT_BASE_S, REPORT_PER_SPECIMEN_S = 10.0, 7.5
REPORT_BASE_MB, REPORT_PER_SPECIMEN_MB = 300.0, 150.0
#: The report's measured figures times this.
REPORT_SAFETY = 2.0


def _dem(config) -> dict:
    """The ``dem`` section with ``dem.preset``'s keys over it (as the solver applies it)."""
    dem = dict(config["dem"])
    if dem.get("preset"):
        with open(PRESETS_FILE) as fh:
            dem.update(yaml.safe_load(fh)["presets"][dem["preset"]]["dem"])
    return dem


def spheres_per_solid_area(grading) -> float:
    """Spheres per m^2 of solid area of a grading (``pack.matrix_grading``).

    Inside a class ``1/d`` is uniform (ctdem.pack.grading), so the mean sphere area of a
    class is ``pi/4 d_min d_max`` and the class adds ``share / (pi/4 d_min d_max)``.

    Parameters
    ----------
    grading : list of dict
        Classes ``{d_min_mm, d_max_mm, percent}``.

    Returns
    -------
    float
        Spheres per m^2.

    Examples
    --------
    >>> round(spheres_per_solid_area([{"d_min_mm": 1.0, "d_max_mm": 1.0, "percent": 100}]))
    1273240
    """
    total = sum(c["percent"] for c in grading)
    return sum(c["percent"] / total / (math.pi / 4 * c["d_min_mm"] * c["d_max_mm"] * 1e-6)
               for c in grading)


def _grading(config, random):
    """The grading the spheres are drawn from: ``pack.matrix_grading`` (a CT slice's matrix)
    or ``pack.random.grading`` (a random mesostructure)."""
    return config["pack"]["random"]["grading"] if random else config["pack"]["matrix_grading"]


def particles(diameter_mm: float, config, *, random: bool = False) -> float:
    """Estimated particles of a disc of ``diameter_mm`` (``SOLID_FRACTION pi D^2/4 n_A``).

    Parameters
    ----------
    diameter_mm : float
    config : dict
        The validated configuration.
    random : bool
        A random mesostructure (``pack.random``) instead of a CT slice's packing.

    Returns
    -------
    float
    """
    area_m2 = math.pi / 4 * (1e-3 * diameter_mm) ** 2
    fraction = RANDOM_SOLID_FRACTION if random else SOLID_FRACTION
    return fraction * area_m2 * spheres_per_solid_area(_grading(config, random))


def time_step_s(config, *, random: bool = False) -> float:
    """Estimated time step: ``dem.dt_s``, else ``dt_safety DT_CRITICAL_FACTOR d_min
    sqrt(rho mass_scaling / E_max)``.

    Parameters
    ----------
    config : dict
        The validated configuration.
    random : bool
        d_min from ``pack.random.grading`` instead of ``pack.matrix_grading``.

    Returns
    -------
    float
        Seconds.
    """
    dem, material = _dem(config), config["material"]
    if dem.get("dt_s"):
        return float(dem["dt_s"])
    d_min_m = 1e-3 * min(c["d_min_mm"] for c in _grading(config, random))
    modulus_pa = 1e9 * max(material["matrix_E_GPa"], material["itz_E_GPa"])
    density = material["density_kg_m3"] * dem.get("mass_scaling", 1.0)
    return dem["dt_safety"] * DT_CRITICAL_FACTOR * d_min_m * math.sqrt(density / modulus_pa)


def _steps_to(end_over_d_strain: float, diameter_mm: float, config, random: bool) -> float:
    """Steps until the controlled displacement reaches ``end_over_d_strain`` D T / E, at most
    ``dem.max_steps``."""
    dem, material = _dem(config), config["material"]
    strain = material["matrix_T_MPa"] / (material["matrix_E_GPa"] * 1e3)
    u_end_m = end_over_d_strain * 1e-3 * diameter_mm * strain
    rate_m_s = dem[RATE_KEY[dem["control"]]]
    return min(float(dem["max_steps"]),
               u_end_m / (rate_m_s * time_step_s(config, random=random)))


def steps(diameter_mm: float, config, *, random: bool = False) -> float:
    """Steps of the test, the solver's bound: ``END_OVER_PEAK peak_strain_factor D T / E /
    (rate dt)``, at most ``dem.max_steps``.

    Parameters
    ----------
    diameter_mm : float
    config : dict
        The validated configuration.
    random : bool
        A random mesostructure (its time step, :func:`time_step_s`).

    Returns
    -------
    float
    """
    factor = END_OVER_PEAK * PEAK_STRAIN_FACTOR[_dem(config)["control"]]
    return _steps_to(factor, diameter_mm, config, random)


def expected_steps(diameter_mm: float, config, *, random: bool = False) -> float:
    """Steps the test is expected to take: ``END_STRAIN[control] D T / E / (rate dt)``, at
    most ``dem.max_steps`` (a median of measured runs, :data:`END_STRAIN`); the parameters and
    the return value of :func:`steps`, which is the bound."""
    return _steps_to(END_STRAIN[_dem(config)["control"]], diameter_mm, config, random)


def simulate_threads(diameter_mm: float, config, *, random: bool = False) -> int:
    """1, or :data:`PARALLEL_THREADS` for a scene that runs the parallel kernels."""
    many = particles(diameter_mm, config, random=random) >= _dem(config)["parallel_min_particles"]
    return PARALLEL_THREADS if many else 1


def simulate_mem_mb(diameter_mm: float, config, *, random: bool = False) -> int:
    """Memory of a simulate job, MB: the solver's prediction times :data:`MEMORY_MARGIN`.

    The time series rows are those the solver predicts with (``dem.max_steps /
    dem.output_every_steps + 1``, at most 1e6); clusters are left out (128 bytes each).
    """
    dem = _dem(config)
    rows = min(dem["max_steps"] // dem["output_every_steps"] + 1, 10**6)
    need = predict_memory_bytes(math.ceil(particles(diameter_mm, config, random=random)),
                                n_rows=rows)
    return math.ceil(MEMORY_MARGIN * need / 1e6)


def simulate_runtime_min(diameter_mm: float, config, attempt: int = 1, *,
                         random: bool = False) -> int:
    """Wall time of a simulate job, minutes: ``(SIMULATE_STARTUP_S + RUNTIME_SAFETY
    particles steps / PARTICLE_STEPS_PER_S) attempt / 60``, rounded up.

    Parameters
    ----------
    diameter_mm : float
    config : dict
        The validated configuration.
    attempt : int
        Snakemake's attempt (1, then 2, ... for a job retried after its time limit).
    random : bool
        A random mesostructure (:func:`particles`, :func:`steps`).

    Returns
    -------
    int
    """
    work_s = (RUNTIME_SAFETY * particles(diameter_mm, config, random=random)
              * steps(diameter_mm, config, random=random))
    return math.ceil(attempt * (SIMULATE_STARTUP_S + work_s / PARTICLE_STEPS_PER_S) / 60)


def simulate_expected_runtime_s(diameter_mm: float, config, *, random: bool = False) -> int:
    """Expected wall time of a simulate job, whole seconds: ``WARM_STARTUP_S + particles
    expected_steps / PARTICLE_STEPS_PER_S``, rounded up (one thread's throughput; what a dry
    run lists beside the limit, :func:`simulate_runtime_min`); the parameters of
    :func:`expected_steps`."""
    work = (particles(diameter_mm, config, random=random)
            * expected_steps(diameter_mm, config, random=random))
    return math.ceil(WARM_STARTUP_S + work / PARTICLE_STEPS_PER_S)


def report_mem_mb(n_specimens: int) -> int:
    """Memory of the report of ``n_specimens``, MB (measured, times :data:`REPORT_SAFETY`)."""
    return math.ceil(REPORT_SAFETY * (REPORT_BASE_MB + REPORT_PER_SPECIMEN_MB * n_specimens))


def report_runtime_min(n_specimens: int, attempt: int = 1) -> int:
    """Wall time of the report of ``n_specimens``, minutes (measured, times
    :data:`REPORT_SAFETY` and ``attempt``), rounded up."""
    seconds = REPORT_SAFETY * (REPORT_BASE_S + REPORT_PER_SPECIMEN_S * n_specimens)
    return math.ceil(attempt * seconds / 60)
