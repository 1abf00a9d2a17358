"""The integer codes that files and kernels share, defined once.

Phase codes label pixels of ``phases.h5`` and particles of ``assembly.h5`` and
``specimen_D*.h5``; particle kinds are the solver's roles of a particle; bond kinds and
break modes label the bonds of ``sim.h5`` (docs/file-formats.md).  Plain module-level ints:
Numba freezes them into a kernel at compile time at no cost.
"""

__all__ = ["PHASE_VOID", "PHASE_MATRIX", "PHASE_AGGREGATE", "PHASE_LOAD", "PHASE_OUTSIDE",
           "PHASE_NAMES", "KIND_FREE", "KIND_MEMBER", "KIND_TOP", "KIND_BOTTOM",
           "BOND_MATRIX", "BOND_ITZ", "BOND_KINDS", "BREAK_NONE", "BREAK_TENSION",
           "BREAK_SHEAR", "BREAK_MODES"]

# phases of pixels and particles
PHASE_VOID = 0
PHASE_MATRIX = 1
PHASE_AGGREGATE = 2
PHASE_LOAD = 3  # a loading body (particles only)
PHASE_OUTSIDE = 255  # outside the specimen: air around a cylinder, a rebar hole (pixels only)
PHASE_NAMES = {PHASE_VOID: "void", PHASE_MATRIX: "matrix", PHASE_AGGREGATE: "aggregate",
               PHASE_LOAD: "load", PHASE_OUTSIDE: "outside"}

# the solver's particle kinds
KIND_FREE = 0  # a free sphere
KIND_MEMBER = 1  # a member of a rigid cluster
KIND_TOP = 2  # the top loading body
KIND_BOTTOM = 3  # the bottom loading body

# bond kinds and break modes
BOND_MATRIX = 0  # matrix-matrix
BOND_ITZ = 1  # aggregate-matrix, the interfacial transition zone
BOND_KINDS = {BOND_MATRIX: "matrix", BOND_ITZ: "itz"}
BREAK_NONE = 0
BREAK_TENSION = 1
BREAK_SHEAR = 2
BREAK_MODES = {BREAK_TENSION: "tension", BREAK_SHEAR: "shear"}
