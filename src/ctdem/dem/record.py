"""Time series and named snapshots of a run (the ``/series`` and ``/snapshots`` of sim.h5).

Snapshots: ``peak`` (the state of the highest P so far), ``post80`` (the first output
after the current peak with P < 0.8 P_max), ``pre80`` (the first state on the way up with
P >= 0.8 P_max, taken from a ladder of states recorded each time P passed a new level
2 % above the last: its P is within 2 % of 0.8 P_max), ``end``.
"""

from __future__ import annotations

import numpy as np

from ctdem.codes import (
    BOND_ITZ,
    BOND_MATRIX,
    BREAK_NONE,
    BREAK_SHEAR,
    BREAK_TENSION,
    KIND_FREE,
    KIND_TOP,
)
from ctdem.dem.energy import TERMS, ledger
from ctdem.dem.layout import SC_P, SC_P_BOTTOM
from ctdem.dem.loading import cmod_now, top_displacement

__all__ = ["Recorder", "snapshot"]

SERIES = ("step", "t", "dt", "v_top", "P", "P_bottom", "cmod", "broken_bonds", "coordination",
          "matrix_tension", "matrix_shear", "itz_tension", "itz_shear")
LADDER_STEP = 1.02
LADDER_KEEP = 0.78


def snapshot(state) -> dict:
    """Positions, displacements, bond states and contact forces now."""
    p, it, s = state.p, state.inter, state.scene
    real = np.flatnonzero(it["state"] == 1)
    bond = it["bond"][real]
    bonded = np.zeros(real.size, bool)
    has = bond >= 0
    bonded[has] = state.bonds["break_mode"][bond[has]] == BREAK_NONE
    return {
        "x": p["x"].copy(), "y": p["y"].copy(), "theta": p["th"].copy(),
        "ux": p["x"] - s.x, "uy": p["y"] - s.y,
        "bond_state": state.bonds["break_mode"].copy(),
        "contact_i": it["i"][real].copy(), "contact_j": it["j"][real].copy(),
        "fn": it["fn"][real].copy(), "fs_x": it["fsx"][real].copy(),
        "fs_y": it["fsy"][real].copy(), "contact_bonded": bonded,
        "attrs": {"step": state.step, "t": state.t, "P": float(state.sc[SC_P]),
                  "v_top": top_displacement(state), "cmod": cmod_now(state)},
    }


def _count(mode, break_mode, kind, bond_kind) -> int:
    """Bonds broken in ``break_mode`` of ``bond_kind``."""
    return int(np.count_nonzero((mode == break_mode) & (kind == bond_kind)))


class Recorder:
    """Rows of the time series and the snapshot bookkeeping."""

    def __init__(self):
        self.rows = {name: [] for name in SERIES}
        self.energy = {region: {t: [] for t in TERMS} for region in ("whole", "band", "rest")}
        self.p_max = 0.0
        self.snaps = {}
        self.ladder = []  # (P, snapshot), P increasing
        self.ladder_level = 0.0
        self.below = 0  # consecutive rows below the stop fraction after the peak
        self.peak_cmod = 0.0
        self.peak_v = 0.0

    def record(self, state) -> dict:
        """Append a row for the current state; update snapshots; return the row."""
        s = state.scene
        bonds = state.bonds
        mode, kind = bonds["break_mode"], bonds["kind"]
        spec = s.kind < KIND_TOP  # specimen particles, not the loading bodies
        it = state.inter
        real = it["state"] == 1
        both = real & spec[it["i"]] & spec[it["j"]]
        row = {
            "step": state.step, "t": state.t, "dt": state.dt,
            "v_top": top_displacement(state), "P": float(state.sc[SC_P]),
            "P_bottom": float(state.sc[SC_P_BOTTOM]), "cmod": cmod_now(state),
            "broken_bonds": int(np.count_nonzero(mode != BREAK_NONE)),
            # per body (docs/file-formats.md): a rigid cluster is one particle
            "coordination": 2.0 * int(np.count_nonzero(both))
            / max(int(np.count_nonzero(s.kind == KIND_FREE)) + s.n_clusters, 1),
            "matrix_tension": _count(mode, BREAK_TENSION, kind, BOND_MATRIX),
            "matrix_shear": _count(mode, BREAK_SHEAR, kind, BOND_MATRIX),
            "itz_tension": _count(mode, BREAK_TENSION, kind, BOND_ITZ),
            "itz_shear": _count(mode, BREAK_SHEAR, kind, BOND_ITZ),
        }
        for name in SERIES:
            self.rows[name].append(row[name])
        led = ledger(state)
        for region, terms in led.items():
            for term in TERMS:
                self.energy[region][term].append(terms[term])
        row["energy"] = led["whole"]
        self._snapshots(state, row)
        return row

    def _snapshots(self, state, row):
        P = row["P"]
        if P > self.p_max:
            self.p_max = P
            self.peak_cmod = row["cmod"]
            self.peak_v = row["v_top"]
            self.snaps["peak"] = snapshot(state)
            self.snaps.pop("post80", None)
            if P >= self.ladder_level:
                self.ladder.append((P, self.snaps["peak"]))
                self.ladder_level = P * LADDER_STEP
            self.ladder = [(q, snap) for q, snap in self.ladder if q >= LADDER_KEEP * P]
        elif "post80" not in self.snaps and P < 0.8 * self.p_max:
            self.snaps["post80"] = snapshot(state)

    def finish(self, state) -> dict:
        """The named snapshots at the end of a run."""
        snaps = dict(self.snaps)
        snaps["end"] = snapshot(state)
        for P, snap in self.ladder:
            if P >= 0.8 * self.p_max:
                snaps["pre80"] = snap
                break
        return snaps
