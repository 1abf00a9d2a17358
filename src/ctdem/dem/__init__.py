"""The DEM solver of ctdem: YADE's cohesive-frictional sphere model in 2D, in Numba.

``ctdem.dem.simulate`` runs a Brazilian test on a specimen file; the modules are
``scene`` (arrays of a specimen), ``contacts`` (bonds, neighbour list), the law and
integration kernels, ``timestep``, ``loading``, ``energy`` and ``run`` (the driver).
"""
