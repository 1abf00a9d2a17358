"""The DEM solver of ctdem: YADE's cohesive-frictional sphere model in 2D, in Numba.

``ctdem.dem.simulate`` runs a Brazilian test on a specimen file; the modules are
``scene`` (arrays of a specimen), ``contacts`` (bonds, neighbour list), the law and
integration kernels, ``timestep``, ``loading``, ``energy`` and ``run`` (the driver).
"""

import os as _os

# Numba's OpenMP (libgomp) threads wait for the next parallel loop of a step.  Spinning
# without bound (libgomp's default, ~3 ms) steals the cores other jobs need on a shared
# machine: a step of a small scene took milliseconds.  Sleeping at once (passive, no spin)
# costs a futex wake-up of a halted virtual CPU per loop, about 0.2 ms on this VM, two per
# step: 30 % of a step of a 28k-particle disc.  So: passive, after a short spin of 10,000
# iterations (libgomp estimates 100,000 per ms): on an idle machine the partner thread is
# still spinning when the next loop starts.  Set before the OpenMP runtime starts (before
# the first parallel kernel runs); values set by the user win.  BENCHMARKS.md ## solver.
_os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
_os.environ.setdefault("GOMP_SPINCOUNT", "10000")

from ctdem.dem._kernel_cache import drop_stale as _drop_stale  # noqa: E402

# the step kernel compiles the law and integration kernels of other files into itself;
# Numba's cache does not see their edits (ctdem.dem._kernel_cache)
_drop_stale()
