"""Checkpoints: everything a run needs to continue bit for bit (HDF5, written atomically).

A checkpoint holds the particle and cluster arrays, the interaction list with its
stored forces and normals, the bond table, the kernel scalars (time, dt, servo speed,
cumulative energies), the time series so far and the snapshots (and the ladder of
pre-peak states the ``pre80`` snapshot is picked from).  With the same thread count
(in fact any: the reductions do not depend on it) a resumed run writes the same bits
as one that was never interrupted.  The specimen hash and the parameters are stored
and checked on resume.
"""

from __future__ import annotations

import json
import logging
import os
from datetime import datetime, timezone
from pathlib import Path

import h5py
import numpy as np

from ctdem.dem.layout import PRM_PARALLEL
from ctdem.errors import InputError
from ctdem.formats.hdf5 import atomic_path, provenance

__all__ = ["write_checkpoint", "read_checkpoint", "read_checkpoint_extra", "set_aside"]

log = logging.getLogger(__name__)


def _put_snap(group, snap):
    for key, value in snap.items():
        if key == "attrs":
            for name, v in value.items():
                group.attrs[name] = v
        else:
            group.create_dataset(key, data=value)


def _get_snap(group):
    snap = {key: group[key][()] for key in group}
    snap["attrs"] = {k: (v.item() if hasattr(v, "item") else v) for k, v in group.attrs.items()}
    return snap


def write_checkpoint(path, state, recorder, extra: dict, inputs=(), parameters=None) -> None:
    """Write a checkpoint of ``state`` and ``recorder`` to ``path`` atomically."""
    with atomic_path(path) as tmp:
        with h5py.File(tmp, "w") as h5:
            for key, value in provenance(inputs, parameters).items():
                h5.attrs[key] = value
            for group, arrays in (("p", state.p), ("c", state.c), ("inter", state.inter),
                                  ("bonds", state.bonds)):
                g = h5.create_group(group)
                for name, arr in arrays.items():
                    g.create_dataset(name, data=arr)
            for name in ("sc", "isc", "prm"):
                h5.create_dataset(name, data=getattr(state, name))
            rec = h5.create_group("rec")
            rows = rec.create_group("rows")
            for name, values in recorder.rows.items():
                rows.create_dataset(name, data=np.asarray(values))
            for region, terms in recorder.energy.items():
                g = rec.create_group(f"energy/{region}")
                for term, values in terms.items():
                    g.create_dataset(term, data=np.asarray(values, dtype=np.float64))
            for name, snap in recorder.snaps.items():
                _put_snap(rec.create_group(f"snaps/{name}"), snap)
            lad = rec.create_group("ladder")
            for k, (P, snap) in enumerate(recorder.ladder):
                g = lad.create_group(f"{k:04d}")
                g.attrs["ladder_P"] = P
                _put_snap(g, snap)
            rec.attrs["p_max"] = recorder.p_max
            rec.attrs["ladder_level"] = recorder.ladder_level
            rec.attrs["below"] = recorder.below
            rec.attrs["peak_cmod"] = recorder.peak_cmod
            rec.attrs["peak_v"] = recorder.peak_v
            h5.attrs["extra"] = json.dumps(extra)
    log.info("checkpoint at step %d: %s", state.step, path)


def _open(path):
    try:
        return h5py.File(path, "r")
    except OSError:
        raise InputError(path, None, "not a readable checkpoint",
                         "delete it and run without --resume") from None


def read_checkpoint_extra(path) -> dict:
    """The ``extra`` dict of a checkpoint (parameters, specimen, stop reason), nothing loaded."""
    with _open(path) as h5:
        if "extra" not in h5.attrs:
            raise InputError(path, "extra", "not a ctdem checkpoint",
                             "delete it and run without --resume")
        return json.loads(h5.attrs["extra"])


def set_aside(path) -> Path:
    """Rename a checkpoint that no longer fits the run to ``<name>.set-aside-<UTC time>.h5``."""
    path = Path(path)
    stamp = datetime.now(timezone.utc).strftime("%Y%m%dT%H%M%SZ")
    aside = path.with_name(f"{path.stem}.set-aside-{stamp}{path.suffix}")
    os.replace(path, aside)
    return aside


def read_checkpoint(path, state, recorder) -> dict:
    """Load a checkpoint into ``state`` and ``recorder``; return its ``extra`` dict.

    Whether the parallel kernel may run (``prm[PRM_PARALLEL]``) stays this process's: it
    follows the threads of the run that resumes, not of the one that wrote the checkpoint
    (both kernels give the same bits).
    """
    parallel_allowed = state.prm[PRM_PARALLEL]
    h5 = _open(path)
    with h5:
        for group, target in (("p", state.p), ("c", state.c), ("inter", state.inter),
                              ("bonds", state.bonds)):
            target.clear()
            for name in h5[group]:
                target[name] = h5[group][name][()]
        for name in ("sc", "isc", "prm"):
            getattr(state, name)[:] = h5[name][()]
        rec = h5["rec"]
        for name in recorder.rows:
            recorder.rows[name] = list(rec["rows"][name][()])
        for region in recorder.energy:
            for term in recorder.energy[region]:
                recorder.energy[region][term] = list(rec[f"energy/{region}/{term}"][()])
        recorder.snaps = {name: _get_snap(rec["snaps"][name]) for name in rec.get("snaps", {})}
        recorder.ladder = []
        for key in sorted(rec["ladder"]):
            g = rec["ladder"][key]
            snap = _get_snap(g)
            snap["attrs"].pop("ladder_P", None)
            recorder.ladder.append((float(g.attrs["ladder_P"]), snap))
        recorder.p_max = float(rec.attrs["p_max"])
        recorder.ladder_level = float(rec.attrs["ladder_level"])
        recorder.below = int(rec.attrs["below"])
        recorder.peak_cmod = float(rec.attrs["peak_cmod"])
        recorder.peak_v = float(rec.attrs["peak_v"])
        extra = json.loads(h5.attrs["extra"])
    state.prm[PRM_PARALLEL] = parallel_allowed
    state.acc = np.zeros_like(state.acc)
    state.index_blocks()  # derived from the list: what a checkpoint of other code holds differs
    return extra
