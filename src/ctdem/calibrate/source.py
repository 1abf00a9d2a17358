"""The rectangle a calibration tests: cut from an assembly, packed at random, or a lattice.

``calibrate.source`` picks it: ``assembly`` cuts ``calibrate.width_mm`` x
``calibrate.height_mm`` from the user's ``assembly.h5`` (``ctdem pack``; centred on
``calibrate.center_mm`` or on the field), so the tests see the meso-structure, the matrix
grading and the out-of-plane length L of the discs cut from it; ``random`` packs that
rectangle with the random mesostructure of ``pack.random`` (its grading and bond tolerance,
seed ``pack.seed``); ``lattice`` is a regular triangular lattice of spheres of
``calibrate.lattice_diameter_mm`` (L = that diameter), whose constants have closed forms
(:mod:`ctdem.calibrate.closedform`).
"""

from __future__ import annotations

import copy

from ctdem.calibrate.rectangle import cut_rectangle, lattice_rectangle
from ctdem.dem.scene import materials_from_config
from ctdem.errors import InputError

__all__ = ["specimen_rectangle", "SOURCES"]

#: the sources of ``calibrate.source``
SOURCES = ("assembly", "random", "lattice")


def specimen_rectangle(config, assembly=None, *, seed=None, source_name="config"):
    """The rectangle of the virtual tests.

    Parameters
    ----------
    config : dict
        Validated configuration (``calibrate``, ``material``, ``pack`` for ``random``).
    assembly : path-like, optional
        ``assembly.h5``; required for ``calibrate.source: assembly``, refused otherwise.
    seed : int, optional
        Overrides ``pack.seed`` for the random source.
    source_name : str
        The configuration's name, for messages.

    Returns
    -------
    Rectangle

    Raises
    ------
    InputError
        A missing or superfluous assembly, a rectangle that does not fit in the assembly, or
        one too small for a virtual test (:data:`ctdem.calibrate.rectangle.MIN_ACROSS`).
    """
    cal = config["calibrate"]
    kind = cal["source"]
    width, height = 1e-3 * cal["width_mm"], 1e-3 * cal["height_mm"]
    materials = materials_from_config(config["material"])
    if kind == "assembly":
        if assembly is None:
            raise InputError(source_name, "calibrate.source", "assembly, but no ASSEMBLY.h5 "
                             "given", "give the assembly (ctdem pack), or --random / "
                             "--lattice")
        from ctdem.formats.assembly import read_assembly

        asm = read_assembly(assembly)
        center = None if cal["center_mm"] is None else tuple(1e-3 * c for c in cal["center_mm"])
        return cut_rectangle(asm, width, height, materials, center=center,
                             source=str(assembly))
    if assembly is not None:
        raise InputError(assembly, "calibrate.source", f"{kind}, yet an assembly was given",
                         "leave out the assembly, or set calibrate.source: assembly")
    if kind == "lattice":
        return lattice_rectangle(width, height, 0.5e-3 * cal["lattice_diameter_mm"], materials)
    from ctdem.pack.footprint import check_random
    from ctdem.pack.random import pack_random

    pack_cfg = copy.deepcopy(config["pack"])
    pack_cfg["random"].update(shape="rectangle", height_mm=cal["height_mm"])
    check_random(width, pack_cfg, source_name)
    asm = pack_random(width, pack_cfg, seed=seed, source=source_name)
    return cut_rectangle(asm, width, height, materials, center=(0.0, 0.0),
                         source=f"random mesostructure ({source_name})")
