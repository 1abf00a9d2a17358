"""Where each value lives in the solver's packed arrays, defined once.

The step kernel takes its scalars and parameters packed in small float arrays of
:class:`~ctdem.dem.state.SimState`, and its blocks of particles report through accumulator rows:

- ``sc`` (``SC_*``, :data:`N_SC` slots): time, dt, the top body's speed, the cumulative
  energies (``_BAND`` / ``_REST``: the band ``|x| < band_half`` and the rest), the forces
  on the loading bodies, the largest move since the neighbour list was built, the CMOD;
- ``isc`` (``ISC_*``, int64): the step count;
- ``prm`` (``PRM_*``, :data:`N_PRM` slots): the run's parameters;
- ``acc[row, col]`` (``ACC_*``, :data:`N_ACC` columns): a block's sums of a step (row ``c``:
  block ``c``'s particles and own interactions; row ``nchunk + c``: its crossing interactions,
  :mod:`ctdem.dem._kernels_law`);
- ``cl_out`` (``CL_*``, :data:`N_CL` slots): the rigid clusters' sums of a step.

A region's column is ``<NAME>_BAND + region`` (``region`` 0 for the band, 1 for the rest).
The law's accumulator columns ``ACC_FRICTION_BAND .. ACC_UNTRACKED_REST`` add, in order, to
``sc[SC_FRICTION_BAND ..]`` (:data:`N_ACC_LAW` of them).  Plain module-level ints: Numba
freezes them into a kernel at compile time at no cost (this module is one of the kernel
cache's watched sources, :mod:`ctdem.dem._kernel_cache`).
"""

__all__ = ["SC_T", "SC_DT", "SC_V_TOP", "SC_FRICTION_BAND", "SC_FRICTION_REST",
           "SC_REMOVED_TENSILE_BAND", "SC_REMOVED_TENSILE_REST", "SC_REMOVED_SHEAR_BAND",
           "SC_REMOVED_SHEAR_REST", "SC_UNTRACKED_BAND", "SC_UNTRACKED_REST",
           "SC_DAMPING_BAND", "SC_DAMPING_REST", "SC_W", "SC_KINETIC_BAND", "SC_KINETIC_REST",
           "SC_P", "SC_P_BOTTOM", "SC_MAX_DISP2", "SC_CMOD", "N_SC",
           "ISC_STEP", "N_ISC",
           "PRM_DAMPING", "PRM_BAND_HALF", "PRM_CONTROL", "PRM_VELOCITY", "PRM_CMOD_RATE",
           "PRM_CMOD_GAIN", "PRM_V_MAX", "PRM_SKIN_HALF2", "PRM_YADE_COMPAT",
           "PRM_FIRST_ORDER", "PRM_CMOD0", "PRM_PARALLEL", "N_PRM",
           "ACC_FRICTION_BAND", "ACC_FRICTION_REST", "ACC_REMOVED_TENSILE_BAND",
           "ACC_REMOVED_TENSILE_REST", "ACC_REMOVED_SHEAR_BAND", "ACC_REMOVED_SHEAR_REST",
           "ACC_UNTRACKED_BAND", "ACC_UNTRACKED_REST", "N_ACC_LAW", "ACC_DAMPING_BAND",
           "ACC_DAMPING_REST", "ACC_KINETIC_BAND", "ACC_KINETIC_REST", "ACC_WORK", "ACC_P_TOP",
           "ACC_MAX_DISP2", "ACC_P_BOTTOM", "N_ACC",
           "CL_DAMPING_BAND", "CL_DAMPING_REST", "CL_KINETIC_BAND", "CL_KINETIC_REST", "N_CL"]

# -- sc: scalars of the run (float64) -------------------------------------------------------
SC_T = 0  # simulated time (s)
SC_DT = 1  # time step (s)
SC_V_TOP = 2  # the top body's downward speed this step (m/s)
SC_FRICTION_BAND = 3  # cumulative energies (J), band and rest ...
SC_FRICTION_REST = 4
SC_REMOVED_TENSILE_BAND = 5  # held by bonds broken in tension
SC_REMOVED_TENSILE_REST = 6
SC_REMOVED_SHEAR_BAND = 7  # held by bonds broken in shear
SC_REMOVED_SHEAR_REST = 8
SC_UNTRACKED_BAND = 9  # non-zero with yade_compat only
SC_UNTRACKED_REST = 10
SC_DAMPING_BAND = 11
SC_DAMPING_REST = 12
SC_W = 13  # external work of the loading bodies
SC_KINETIC_BAND = 14  # kinetic energy now (J)
SC_KINETIC_REST = 15
SC_P = 16  # force of the specimen on the top body, +y (N)
SC_P_BOTTOM = 17  # force of the specimen on the bottom body, -y (N)
SC_MAX_DISP2 = 18  # largest squared move since the neighbour list was built (m^2)
SC_CMOD = 19  # the gauge's CMOD (m)
N_SC = 24  # slots (the last ones spare)

# -- isc: integer scalars (int64) -----------------------------------------------------------
ISC_STEP = 0  # steps done
N_ISC = 2

# -- prm: parameters of the run (float64; flags 0.0 / 1.0) ----------------------------------
PRM_DAMPING = 0  # local damping lambda
PRM_BAND_HALF = 1  # half width of the energy band (m)
PRM_CONTROL = 2  # kernel id of the loading control (ctdem.dem.controls)
PRM_VELOCITY = 3  # top speed under velocity control (m/s)
PRM_CMOD_RATE = 4  # CMOD rate under CMOD control (m/s)
PRM_CMOD_GAIN = 5  # servo gain (1/s)
PRM_V_MAX = 6  # servo speed limit (m/s)
PRM_SKIN_HALF2 = 7  # (skin / 2)^2: a larger move rebuilds the neighbour list (m^2)
PRM_YADE_COMPAT = 8  # flag: YADE's energy bookkeeping
PRM_FIRST_ORDER = 9  # flag: pre-2018 YADE torque damping of clusters
PRM_CMOD0 = 10  # the gauge's reading at the start (m)
PRM_PARALLEL = 11  # flag: the parallel step kernel may run (SimState.kernel_choice picks)
N_PRM = 16  # slots (the last ones spare)

# -- acc[row, col]: a block's sums of one step --------------------------------------------
ACC_FRICTION_BAND = 0  # the law's columns, in the order of sc[SC_FRICTION_BAND ..]
ACC_FRICTION_REST = 1
ACC_REMOVED_TENSILE_BAND = 2
ACC_REMOVED_TENSILE_REST = 3
ACC_REMOVED_SHEAR_BAND = 4
ACC_REMOVED_SHEAR_REST = 5
ACC_UNTRACKED_BAND = 6
ACC_UNTRACKED_REST = 7
N_ACC_LAW = 8  # the law's columns: they add to sc[SC_FRICTION_BAND + col]
ACC_DAMPING_BAND = 8  # the integration's columns
ACC_DAMPING_REST = 9
ACC_KINETIC_BAND = 10
ACC_KINETIC_REST = 11
ACC_WORK = 12  # external work
ACC_P_TOP = 13  # force of the specimen on the top body, +y
ACC_MAX_DISP2 = 14  # largest squared move since the neighbour-list build
ACC_P_BOTTOM = 15  # force of the specimen on the bottom body, -y
N_ACC = 16

# -- cl_out: the rigid clusters' sums of one step -------------------------------------------
CL_DAMPING_BAND = 0
CL_DAMPING_REST = 1
CL_KINETIC_BAND = 2
CL_KINETIC_REST = 3
N_CL = 4
