"""The layout of the packed arrays: one slot per name, inside its array, kernels watched."""

from ctdem.dem import _kernel_cache, layout


def _slots(prefix):
    return {name: value for name, value in vars(layout).items()
            if name.startswith(prefix) and isinstance(value, int)}


def test_every_slot_is_unique_and_inside_its_array():
    for prefix, size in (("SC_", layout.N_SC), ("ISC_", layout.N_ISC), ("PRM_", layout.N_PRM),
                         ("ACC_", layout.N_ACC), ("CL_", layout.N_CL)):
        slots = _slots(prefix)
        assert slots and len(set(slots.values())) == len(slots), prefix
        assert all(0 <= v < size for v in slots.values()), prefix
    assert set(layout.__all__) == set(_slots("SC_")) | set(_slots("ISC_")) | set(
        _slots("PRM_")) | set(_slots("ACC_")) | set(_slots("CL_")) | {
        "N_SC", "N_ISC", "N_PRM", "N_ACC", "N_CL", "N_ACC_LAW"}


def test_regions_and_the_laws_columns_line_up_with_the_scalars():
    # a region's slot is <NAME>_BAND + region; the law's columns add to sc in order
    for prefix in ("SC_", "ACC_", "CL_"):
        slots = _slots(prefix)
        for name, value in slots.items():
            if name.endswith("_BAND"):
                assert slots[name[:-5] + "_REST"] == value + 1, name
    law = sorted((v, k) for k, v in _slots("ACC_").items() if v < layout.N_ACC_LAW)
    for col, (value, name) in enumerate(law):
        assert value == layout.ACC_FRICTION_BAND + col
        assert getattr(layout, "SC_" + name[4:]) == layout.SC_FRICTION_BAND + col


def test_the_layout_is_a_watched_kernel_source():
    assert "layout" in _kernel_cache.MODULES
