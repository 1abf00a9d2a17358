"""A rectangle cut from an assembly: platens, clusters split at the platens, size check."""

import numpy as np
import pytest

from ctdem.calibrate import cut_rectangle
from ctdem.codes import KIND_MEMBER, KIND_TOP
from ctdem.config import defaults
from ctdem.dem.scene import materials_from_config
from ctdem.errors import InputError
from ctdem.formats.assembly import Assembly


def _assembly(r=0.5e-3, n=40):
    rows, cols = np.divmod(np.arange(n * n), n)
    x = 2 * r * cols + r * (rows % 2)
    y = np.sqrt(3) * r * rows
    cluster = np.full(x.size, -1, np.int32)
    cluster[(rows >= 33) & (rows <= 36) & (cols >= 15) & (cols < 19)] = 0  # crosses the top platen
    phase = np.where(cluster >= 0, 2, 1).astype(np.uint8)
    one = np.zeros(1)
    return Assembly(x, y, np.full(x.size, r), phase, cluster, one + 1e-6, one + 1e-12, one,
                    one, 2600.0, 1e-3, "yade_sum", {})


def test_cut_rectangle_has_bonded_platens_and_keeps_clusters_off_them():
    mats = materials_from_config(defaults()["material"])
    asm = _assembly()
    rect = cut_rectangle(asm, 0.012, 0.03, mats, center=(0.0195, 0.0165))
    s = rect.scene
    assert s.top.size > 0 and s.bottom.size > 0
    assert np.all(s.cluster[s.kind >= KIND_TOP] == -1)
    assert np.any(s.kind == KIND_MEMBER)
    assert s.materials.cohesive[s.mat[s.top]].all()
    assert rect.width_m == 0.012


def test_cut_rectangle_refuses_a_small_or_outside_rectangle():
    mats = materials_from_config(defaults()["material"])
    asm = _assembly()
    with pytest.raises(InputError, match="too small"):
        cut_rectangle(asm, 0.006, 0.03, mats, center=(0.02, 0.017))
    with pytest.raises(InputError, match="does not fit"):
        cut_rectangle(asm, 0.05, 0.03, mats)
