"""The DEM solver of ctdem: YADE's cohesive-frictional sphere model in 2D, in Numba.

``ctdem.dem.simulate`` runs a Brazilian test on a specimen file; the modules are
``scene`` (arrays of a specimen), ``contacts`` (bonds, neighbour list), the law and
integration kernels, ``timestep``, ``loading``, ``energy`` and ``run`` (the driver).
"""

import os as _os

# Numba's OpenMP threads spin while they wait at the end of a parallel loop; on a machine
# shared with other jobs the spinning threads steal the cores the others need and a step
# of a small scene takes milliseconds.  Passive waiting (set before the OpenMP runtime
# starts, i.e. before the first parallel kernel runs) costs nothing when the machine is
# idle.  A value set by the user wins.
_os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

from ctdem.dem._kernel_cache import drop_stale as _drop_stale  # noqa: E402

# the step kernel compiles the law and integration kernels of other files into itself;
# Numba's cache does not see their edits (ctdem.dem._kernel_cache)
_drop_stale()
