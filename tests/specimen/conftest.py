"""The specimen tests' one test assembly (a 22 x 24 mm field of 7 grains and a void), its
file, and the 18 mm disc cut from it, packed once per session."""

import pytest

from ctdem.config import defaults
from ctdem.formats.assembly import write_assembly
from ctdem.pack.phasemap import pack_phase_map
from ctdem.specimen.cut import cut_disc
from pack_helpers import ellipse_map

#: The test disc's diameter (m): the largest the 22 x 24 mm field holds with a margin.
DISC_D = 18e-3


@pytest.fixture(scope="session")
def assembly():
    phase, label, p = ellipse_map(rows=120, cols=110, n_grains=7, n_voids=1, seed=5)
    return pack_phase_map(phase, label, p, defaults()["pack"])


@pytest.fixture(scope="session")
def assembly_file(tmp_path_factory, assembly):
    return write_assembly(tmp_path_factory.mktemp("asm") / "assembly.h5", assembly)


@pytest.fixture(scope="session")
def disc(assembly):
    return cut_disc(assembly, DISC_D)
