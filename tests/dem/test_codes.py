"""The solver's use of the shared codes (ctdem.codes)."""

from ctdem import codes


def test_loading_bodies_have_the_largest_kind_codes():
    # the kernels and the driver tell a specimen particle by kind < KIND_TOP
    specimen = (codes.KIND_FREE, codes.KIND_MEMBER)
    loaders = (codes.KIND_TOP, codes.KIND_BOTTOM)
    assert max(specimen) < min(loaders) == codes.KIND_TOP
    assert len(set(specimen + loaders)) == 4


def test_an_intact_bond_has_the_mode_none():
    # the law breaks a bond only while its mode is BREAK_NONE; sim.h5 counts mode != 0
    assert codes.BREAK_NONE == 0
    assert codes.BREAK_NONE not in codes.BREAK_MODES
    assert {codes.BREAK_TENSION, codes.BREAK_SHEAR} == set(codes.BREAK_MODES)
