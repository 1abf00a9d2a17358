"""sim.h5: the writer and the reader share one table, and docs/file-formats.md lists it."""

import re
from pathlib import Path

import h5py
import numpy as np
import pytest

from ctdem.formats.sim import (
    BONDS,
    BROKEN,
    ENERGY_TERMS,
    PARTICLES,
    SERIES,
    SNAPSHOT_FIELDS,
    SNAPSHOT_STATES,
    Sim,
    Snapshot,
    layout,
    load_sim,
    write_sim,
)

DOCS = Path(__file__).resolve().parents[2] / "docs" / "file-formats.md"


def _values(fields, n, rng):
    out = {}
    for f in fields:
        if np.dtype(f.dtype) == np.bool_:
            out[f.name] = rng.random(n) > 0.5
        else:
            out[f.name] = (rng.random(n) * 100).astype(f.dtype)
    return out


def _small_sim(tmp_path):
    rng = np.random.default_rng(0)
    snapshots = {name: Snapshot(name, {"step": 10 * k, "t": 1e-6 * k, "P": 5.0 * k,
                                       "v_top": 1e-6 * k, "cmod": 1e-7 * k},
                                _values(SNAPSHOT_FIELDS, 7, rng))
                 for k, name in enumerate(SNAPSHOT_STATES)}
    energy = [{t: rng.random(6) for t in ENERGY_TERMS} for _ in range(3)]
    return Sim(tmp_path / "unused.h5", {"diameter_m": 0.05, "thickness_m": 1e-3, "dt": 1e-8,
                                        "control": "velocity", "quasi_static": True},
               _values(SERIES, 6, rng), _values(BROKEN, 6, rng), *energy, 0.004,
               _values(BONDS, 9, rng), _values(PARTICLES, 8, rng), snapshots)


def test_round_trip_keeps_every_dataset_and_unit(tmp_path):
    sim = _small_sim(tmp_path)
    path = write_sim(tmp_path / "sim.h5", sim, parameters={"dem": {"control": "velocity"}})
    back = load_sim(path)
    for group in ("series", "broken", "energy", "energy_band", "energy_rest", "bonds",
                  "particles"):
        want, got = getattr(sim, group), getattr(back, group)
        assert set(got) == set(want), group
        for key in want:
            assert np.array_equal(got[key], want[key]), (group, key)
    assert back.band_width_m == sim.band_width_m
    assert set(back.snapshots) == set(SNAPSHOT_STATES)
    for name, snap in sim.snapshots.items():
        assert back.snapshots[name].attrs == snap.attrs
        for key, value in snap.data.items():
            got = back.snapshots[name].data[key]
            assert got.dtype == value.dtype and np.array_equal(got, value), (name, key)
    for key, value in sim.attrs.items():
        assert back.attrs[key] == value
    with h5py.File(path) as h5:
        names = set()
        h5.visititems(lambda n, o: names.add(n) if isinstance(o, h5py.Dataset) else None)
        table = layout()
        for name in names:
            key = re.sub(r"^snapshots/[^/]+/", "snapshots/<state>/", name)
            assert h5[name].attrs["units"] == table[key].units, name
            assert h5[name].dtype == np.dtype(table[key].dtype), name
        expected = {n for n in table if not n.startswith("snapshots/")}
        expected |= {n.replace("<state>", s) for n in table if n.startswith("snapshots/")
                     for s in SNAPSHOT_STATES}
        assert names == expected


def _expand(name):
    """``/a/{b, c}/{d, e}`` -> a/b/d, a/b/e, a/c/d, a/c/e."""
    match = re.search(r"\{([^}]*)\}", name)
    if not match:
        return [name.lstrip("/")]
    return [n for part in match.group(1).split(",")
            for n in _expand(name[:match.start()] + part.strip() + name[match.end():])]


def test_the_docs_table_is_the_table():
    text = DOCS.read_text()
    section = text[text.index("## sim.h5"):]
    section = section[:section.index("\n## ", 1)]
    rows = re.findall(r"^\| `(/[^`]+)` \| (\w+) \| ([^|]+) \|", section, re.MULTILINE)
    assert rows, "no dataset table in the sim.h5 section"
    documented = {}
    for name, dtype, units in rows:
        for path in _expand(name):
            documented[path] = (dtype, units.strip())
    table = {k: (np.dtype(f.dtype).name, f.units) for k, f in layout().items()}
    assert documented == table


@pytest.mark.parametrize("missing", ["series/dt", "series/P_bottom"])
def test_optional_series_may_be_absent(tmp_path, missing):
    sim = _small_sim(tmp_path)
    del sim.series[missing.split("/")[1]]
    back = load_sim(write_sim(tmp_path / "sim.h5", sim))
    assert missing.split("/")[1] not in back.series
