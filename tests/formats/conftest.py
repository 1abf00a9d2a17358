"""Fixtures of the format tests: the sections of docs/file-formats.md, parsed."""

import re
from pathlib import Path

import numpy as np
import pytest

from ctdem.codes import PHASE_AGGREGATE, PHASE_MATRIX
from ctdem.formats.assembly import Assembly

DOC = Path(__file__).resolve().parents[2] / "docs" / "file-formats.md"
_DTYPE = re.compile(r"\b(u?int(?:8|16|32|64)|float(?:32|64)|bool)\b")
_UNITS = re.compile(r'units "([^"]*)"')
_NAME = re.compile(r"`(/[A-Za-z0-9_/]+)`")
_WORD = re.compile(r"`([A-Za-z0-9_]+)`")


class DocSection:
    """One ``## <file>`` section of docs/file-formats.md: its bullets, dataset names, words."""

    def __init__(self, text):
        self.text = text
        bullets, current = [], None
        for line in text.splitlines():
            if line.startswith("- "):
                current = [line[2:]]
                bullets.append(current)
            elif current is not None and line.startswith("  "):
                current.append(line.strip())
        self.bullets = [" ".join(b) for b in bullets]

    def dataset_names(self, until=None):
        """Dataset paths named in backticks (groups left out), up to the bullet ``until``."""
        text = self.text if until is None else self.text[:self.text.index(until)]
        names = {n.lstrip("/") for n in _NAME.findall(text)}
        return {n for n in names if not any(m.startswith(n + "/") for m in names)}

    def words(self):
        """Every plain name in backticks (attributes)."""
        return set(_WORD.findall(self.text))

    def stated(self):
        """``{name: (dtype, units)}`` where a bullet states one dtype (and one unit)."""
        out = {}
        for bullet in self.bullets:
            dtypes = set(_DTYPE.findall(bullet))
            units = set(_UNITS.findall(bullet))
            for name in _NAME.findall(bullet):
                out[name.lstrip("/")] = (dtypes.pop() if len(dtypes) == 1 else None,
                                         units.pop() if len(units) == 1 else None)
                dtypes = set(_DTYPE.findall(bullet))
                units = set(_UNITS.findall(bullet))
        return out


    def check_table(self, table, until=None):
        """Assert the table's datasets are the ones named here, with the stated dtypes and units."""
        assert {d.name for d in table} == self.dataset_names(until)
        stated = self.stated()
        for d in table:
            dtype, unit = stated.get(d.name, (None, None))
            if dtype is not None:
                assert d.dtype == dtype, d.name
            if unit is not None:
                assert d.unit == unit, d.name


@pytest.fixture(scope="session")
def doc_section():
    """``doc_section("phases.h5")``: the section of docs/file-formats.md of that file."""
    text = DOC.read_text()

    def section(title):
        parts = re.split(r"^## ", text, flags=re.M)
        for part in parts:
            if part.startswith(title):
                return DocSection(part)
        raise KeyError(f"no section {title!r} in {DOC}")

    return section




@pytest.fixture
def small_assembly():
    """A small assembly: two clusters of two spheres, eight free matrix spheres."""
    n, clusters = 12, 2
    rng = np.random.default_rng(0)
    cluster = np.full(n, -1, np.int32)
    cluster[:2 * clusters] = np.repeat(np.arange(clusters), 2)
    phase = np.where(cluster >= 0, PHASE_AGGREGATE, PHASE_MATRIX).astype(np.uint8)
    return Assembly(rng.random(n) * 1e-2, rng.random(n) * 1e-2, 1e-4 + rng.random(n) * 1e-4,
                    phase, cluster, rng.random(clusters) * 1e-3, rng.random(clusters) * 1e-9,
                    rng.random(clusters) * 1e-2, rng.random(clusters) * 1e-2, 2400.0, 0.05,
                    "union", {"mesostructure": "ct", "field_m": [0.0, 0.0, 0.01, 0.01],
                              "bond_tolerance": 0.1})
