"""Stage 3, cut and import: a disc specimen with its loading bodies and CMOD gauge.

``cut``: a disc of diameter D is cut from an assembly (through the aggregate clusters, as
the paper cut 50 mm from 150 mm): spheres that are not wholly inside are dropped, each
cluster keeps what remains as one rigid body with its mass and inertia recomputed.
The disc is moved to centre (0, 0).

Loading bodies (phase 3, never overlapping the disc: each is placed just touching it):
``rod``, one large stiff sphere at the top and at the bottom (paper Sect. 4); ``plates``,
a row of touching stiff spheres of width b = D/6 (Sect. 8).  The CMOD gauge is two groups of
particles: ``areas`` (two 5 x 15 mm areas 40 mm apart at mid-height) or ``spheres`` (two
spheres 65 mm apart), scaled down where D is too small.

``import``: the same specimen file from a CSV of ``x_m, y_m, r_m[, phase, cluster]``.
"""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd

from ctdem import io
from ctdem.clusters import cluster_properties
from ctdem.errors import InputError
from ctdem.pack import (PHASE_AGGREGATE, PHASE_LOAD, PHASE_MATRIX, Assembly, assembly_attrs,
                        assembly_datasets, read_assembly)

__all__ = ["Specimen", "cut_disc", "add_loading", "cmod_gauge", "import_csv", "write_specimen",
           "run_cut", "run_import"]

log = logging.getLogger(__name__)

CSV_PHASES = {"matrix": PHASE_MATRIX, "aggregate": PHASE_AGGREGATE, "load_top": PHASE_LOAD,
              "load_bottom": PHASE_LOAD}


class Specimen:
    """A disc specimen: an :class:`Assembly` centred at (0, 0) plus loading and gauge ids."""

    def __init__(self, asm: Assembly, diameter, top, bottom, loading_kind, stiffness_factor,
                 cmod_left, cmod_right, cmod_kind, gauge_length):
        self.asm = asm
        self.diameter = float(diameter)
        self.top = np.asarray(top, np.int64)
        self.bottom = np.asarray(bottom, np.int64)
        self.loading_kind = loading_kind
        self.stiffness_factor = float(stiffness_factor)
        self.cmod_left = np.asarray(cmod_left, np.int64)
        self.cmod_right = np.asarray(cmod_right, np.int64)
        self.cmod_kind = cmod_kind
        self.gauge_length = float(gauge_length)


def _subset(asm: Assembly, keep, shift=(0.0, 0.0)) -> Assembly:
    """The spheres ``keep`` of an assembly, clusters renumbered and their bodies recomputed."""
    x = asm.x[keep] - shift[0]
    y = asm.y[keep] - shift[1]
    r = asm.r[keep]
    cl = asm.cluster[keep]
    old = np.unique(cl[cl >= 0])
    new_cl = np.full(cl.shape, -1, np.int32)
    new_cl[cl >= 0] = np.searchsorted(old, cl[cl >= 0]).astype(np.int32)
    table = np.zeros((4, old.size))
    for c in range(old.size):
        m = new_cl == c
        table[:, c] = cluster_properties(x[m], y[m], r[m], asm.density, asm.mass_rule)
    return Assembly(x, y, r, asm.phase[keep], new_cl, table[0], table[1], table[2], table[3],
                    asm.density, asm.thickness, asm.mass_rule, dict(asm.attrs))


def cut_disc(asm: Assembly, diameter, center=None, source="assembly.h5") -> Assembly:
    """Cut a disc of ``diameter`` m centred at ``center`` (m; default the field's centre).

    Raises
    ------
    InputError
        When the disc does not fit in the assembly's field.
    """
    field = np.asarray(asm.attrs.get("field_m", [asm.x.min() - asm.r.max(),
                                                 asm.y.min() - asm.r.max(),
                                                 asm.x.max() + asm.r.max(),
                                                 asm.y.max() + asm.r.max()]), float)
    width, height = field[2] - field[0], field[3] - field[1]
    if center is None:
        center = ((field[0] + field[2]) / 2, (field[1] + field[3]) / 2)
    cx, cy = float(center[0]), float(center[1])
    R = diameter / 2
    slack = 1e-9 + 1e-6 * diameter
    if (diameter > min(width, height) + slack or cx - R < field[0] - slack
            or cx + R > field[2] + slack or cy - R < field[1] - slack
            or cy + R > field[3] + slack):
        raise InputError(source, "--diameter-mm",
                         f"a {diameter * 1e3:g} mm disc at ({cx * 1e3:g}, {cy * 1e3:g}) mm does "
                         f"not fit the {width * 1e3:g} x {height * 1e3:g} mm field",
                         f"give a diameter of at most {min(width, height) * 1e3:g} mm or move "
                         "--center-mm")
    d_max = float(asm.attrs.get("d_max_m", 2 * asm.r.max()))
    if diameter < 3 * d_max:
        log.warning("%s: disc of %.3g mm is below 3 d_max = %.3g mm; the specimen is hardly "
                    "a continuum", source, diameter * 1e3, 3 * d_max * 1e3)
    keep = np.hypot(asm.x - cx, asm.y - cy) + asm.r <= R * (1 + 1e-12)
    if not keep.any():
        raise InputError(source, "--diameter-mm", "the disc holds no sphere",
                         "give a larger diameter")
    return _subset(asm, keep, (cx, cy))


def _touching_height(x, y, r, xs, rs, top=True):
    """Height of a row of spheres (centres xs, radii rs) that just touches the disc."""
    best = -np.inf
    sign = 1.0 if top else -1.0
    for xk, rk in zip(xs, rs):
        reach = r + rk
        dx = x - xk
        near = np.abs(dx) < reach
        if near.any():
            h = sign * y[near] + np.sqrt(reach[near] ** 2 - dx[near] ** 2)
            best = max(best, float(h.max()))
    return sign * best


def add_loading(asm: Assembly, diameter, kind="rod", rod_radius=None, plate_width=None,
                plate_sphere_radius=0.5e-3):
    """Append the loading bodies, each placed so that it just touches the disc.

    Returns
    -------
    asm : Assembly
        With the loading spheres appended (phase 3, cluster -1).
    top, bottom : (K,) int64 ndarray
        Their particle ids.
    """
    if kind == "rod":
        rk = np.array([rod_radius if rod_radius else 5.0 * diameter])
        xs = np.zeros(1)
    elif kind == "plates":
        b = plate_width if plate_width else diameter / 6
        rp = plate_sphere_radius
        count = max(int(np.ceil((b - 2 * rp) / (2 * rp))) + 1, 1)
        xs = np.linspace(-b / 2 + rp, b / 2 - rp, count) if count > 1 else np.zeros(1)
        rk = np.full(xs.size, rp)
    else:
        raise ValueError(f"unknown loading kind {kind!r}")
    y_top = _touching_height(asm.x, asm.y, asm.r, xs, rk, top=True)
    y_bot = _touching_height(asm.x, asm.y, asm.r, xs, rk, top=False)
    n = asm.n
    k = xs.size
    out = Assembly(np.concatenate([asm.x, xs, xs]),
                   np.concatenate([asm.y, np.full(k, y_top), np.full(k, y_bot)]),
                   np.concatenate([asm.r, rk, rk]),
                   np.concatenate([asm.phase, np.full(2 * k, PHASE_LOAD, np.uint8)]),
                   np.concatenate([asm.cluster, np.full(2 * k, -1, np.int32)]),
                   asm.cluster_mass, asm.cluster_inertia, asm.cluster_x, asm.cluster_y,
                   asm.density, asm.thickness, asm.mass_rule, dict(asm.attrs))
    return out, np.arange(n, n + k), np.arange(n + k, n + 2 * k)


def cmod_gauge(asm: Assembly, diameter, kind="areas", gauge_length=None, area=(5e-3, 15e-3),
               max_fraction=0.8):
    """Particle ids of the two CMOD gauge groups (left, right) and the gauge length used.

    The default gauge length is 40 mm (areas) or 65 mm (spheres), scaled down to
    ``max_fraction * D`` for small discs (the areas shrink by the same factor).
    """
    nominal = gauge_length if gauge_length else (40e-3 if kind == "areas" else 65e-3)
    length = min(nominal, max_fraction * diameter)
    scale = length / nominal
    body = asm.phase != PHASE_LOAD
    ids = np.flatnonzero(body)
    sides = []
    for sign in (-1.0, 1.0):
        gx = sign * length / 2
        if kind == "areas":
            w, h = area[0] * scale, area[1] * scale
            inside = (np.abs(asm.x[ids] - gx) <= w / 2) & (np.abs(asm.y[ids]) <= h / 2)
            if inside.any():
                sides.append(ids[inside])
                continue
        nearest = np.argmin(np.hypot(asm.x[ids] - gx, asm.y[ids]))
        sides.append(ids[[nearest]])
    return sides[0], sides[1], length


def make_specimen(asm: Assembly, diameter, spec_cfg) -> Specimen:
    """Loading bodies and gauge for a disc already centred at (0, 0)."""
    rod = spec_cfg.get("rod_radius_mm")
    asm, top, bottom = add_loading(
        asm, diameter, spec_cfg["loading"], rod_radius=1e-3 * rod if rod else None,
        plate_width=spec_cfg["plate_width_fraction"] * diameter,
        plate_sphere_radius=0.5e-3 * spec_cfg["plate_sphere_diameter_mm"])
    gauge = spec_cfg.get("cmod_gauge_mm")
    left, right, length = cmod_gauge(asm, diameter, spec_cfg["cmod_kind"],
                                     1e-3 * gauge if gauge else None,
                                     tuple(1e-3 * np.asarray(spec_cfg["cmod_area_mm"])),
                                     spec_cfg["cmod_max_fraction"])
    return Specimen(asm, diameter, top, bottom, spec_cfg["loading"],
                    spec_cfg["stiffness_factor"], left, right, spec_cfg["cmod_kind"], length)


def write_specimen(path, spec: Specimen, inputs=(), parameters=None):
    """Write ``specimen_D{mm}.h5`` atomically (docs/file-formats.md)."""
    datasets = assembly_datasets(spec.asm)
    datasets.update({"loading/top": (spec.top, "label"), "loading/bottom": (spec.bottom, "label"),
                     "cmod/left": (spec.cmod_left, "label"),
                     "cmod/right": (spec.cmod_right, "label")})
    attrs = assembly_attrs(spec.asm)
    attrs.update({"diameter_m": spec.diameter, "loading/kind": spec.loading_kind,
                  "loading/stiffness_factor": spec.stiffness_factor,
                  "cmod/kind": spec.cmod_kind, "cmod/gauge_length_m": spec.gauge_length})
    return io.write_h5(path, datasets, attrs, inputs=inputs, parameters=parameters)


def run_cut(assembly_path, out_path, diameter, config, center=None, figure_path=None):
    """``ctdem cut``: read an assembly, cut a disc, add loading and gauge, write it."""
    if not np.isfinite(diameter) or diameter <= 0:
        raise InputError(None, "--diameter-mm", f"must be positive, got {diameter * 1e3:g}",
                         "give the disc diameter in mm")
    spec_cfg = config["specimen"]
    asm = read_assembly(assembly_path)
    if center is None and spec_cfg.get("center_mm") is not None:
        center = tuple(1e-3 * np.asarray(spec_cfg["center_mm"], float))
    disc = cut_disc(asm, diameter, center, source=str(assembly_path))
    if spec_cfg.get("thickness_mm"):
        disc.thickness = 1e-3 * spec_cfg["thickness_mm"]
    spec = make_specimen(disc, diameter, spec_cfg)
    log.info("cut D = %.0f mm: %d spheres, %d clusters, %s loading, CMOD gauge %.1f mm",
             diameter * 1e3, int((spec.asm.phase != PHASE_LOAD).sum()),
             spec.asm.cluster_mass.size, spec.loading_kind, spec.gauge_length * 1e3)
    write_specimen(out_path, spec, inputs=[assembly_path],
                   parameters={"specimen": spec_cfg, "diameter_m": diameter,
                               "center_m": center})
    if figure_path is not None:
        from ctdem import pack_figures
        pack_figures.specimen_figure(spec, figure_path)
    return spec


# --- CSV import ----------------------------------------------------------------------------

def read_packing_csv(path):
    """Read and check a packing CSV (``x_m, y_m, r_m[, phase, cluster]``)."""
    path = io.require_file(path)
    try:
        table = pd.read_csv(path, skipinitialspace=True)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputError(path, None, f"not a readable CSV ({exc.__class__.__name__})",
                         "write a header line x_m,y_m,r_m[,phase,cluster] and one row per "
                         "sphere") from None
    table.columns = [str(c).strip() for c in table.columns]
    missing = [c for c in ("x_m", "y_m", "r_m") if c not in table.columns]
    if missing:
        raise InputError(path, ", ".join(missing), "column missing",
                         "give columns x_m, y_m, r_m (metres), optional phase and cluster")
    if table.empty:
        raise InputError(path, None, "no rows", "add one row per sphere")
    values = {}
    for c in ("x_m", "y_m", "r_m"):
        col = pd.to_numeric(table[c], errors="coerce").to_numpy(float)
        bad = ~np.isfinite(col)
        if bad.any():
            raise InputError(path, c, f"{int(bad.sum())} values not finite numbers (first in "
                             f"data row {int(np.argmax(bad)) + 1})", "give every value in metres")
        values[c] = col
    if np.any(values["r_m"] <= 0):
        row = int(np.argmax(values["r_m"] <= 0)) + 1
        raise InputError(path, "r_m", f"non-positive radius in data row {row}",
                         "give every radius > 0 in metres")
    if "phase" in table.columns:
        names = table["phase"].astype(str).str.strip().str.lower()
        unknown = sorted(set(names) - set(CSV_PHASES))
        if unknown:
            raise InputError(path, "phase", f"unknown value {unknown[0]!r}",
                             "use matrix, aggregate, load_top or load_bottom")
        phase_names = names.to_numpy()
    else:
        phase_names = np.full(len(table), "matrix", object)
    if "cluster" in table.columns:
        cl = pd.to_numeric(table["cluster"], errors="coerce").to_numpy(float)
        if not np.all(np.isfinite(cl)) or np.any(cl != np.round(cl)) or np.any(cl < -1):
            raise InputError(path, "cluster", "values must be integers >= -1",
                             "give -1 for a free sphere, else the cluster number")
        cluster = cl.astype(np.int64)
    else:
        cluster = np.full(len(table), -1, np.int64)
    loading = np.isin(phase_names, ["load_top", "load_bottom"])
    if np.any(cluster[loading] >= 0):
        raise InputError(path, "cluster", "a loading row belongs to a cluster",
                         "give loading rows cluster -1")
    return values["x_m"], values["y_m"], values["r_m"], phase_names, cluster


def import_csv(path, config, loading=None) -> Specimen:
    """A specimen from a packing CSV; rows ``load_top``/``load_bottom`` are the loaders.

    The disc is centred on (0, 0) by the middle of its bounding box when it is off by more
    than 1e-3 D; D is twice the largest ``|centre| + r``.  Without loading rows the
    loading bodies are generated (``loading``, default ``specimen.loading``).  The stored
    ``bond_tolerance`` hint is 0: bonds where spheres touch or overlap, as YADE makes them
    by default (the solver's ``material.bond_tolerance`` overrides it).
    """
    x, y, r, names, cluster = read_packing_csv(path)
    pack_cfg, spec_cfg = config["pack"], config["specimen"]
    is_top = names == "load_top"
    is_bottom = names == "load_bottom"
    body = ~(is_top | is_bottom)
    if not body.any():
        raise InputError(path, "phase", "only loading rows", "add the specimen's spheres")
    if is_top.any() != is_bottom.any():
        raise InputError(path, "phase", "load_top and load_bottom must come together",
                         "mark both loading bodies, or neither")
    x0 = (np.min(x[body] - r[body]) + np.max(x[body] + r[body])) / 2
    y0 = (np.min(y[body] - r[body]) + np.max(y[body] + r[body])) / 2
    diameter = 2 * np.max(np.hypot(x[body] - x0, y[body] - y0) + r[body])
    if np.hypot(x0, y0) > 1e-3 * diameter:
        x, y = x - x0, y - y0
        log.info("%s: moved the disc centre from (%.4g, %.4g) m to (0, 0)", path, x0, y0)
    diameter = float(2 * np.max(np.hypot(x[body], y[body]) + r[body]))
    phase = np.array([CSV_PHASES[n] for n in names], np.uint8)
    density = float(pack_cfg["density_kg_m3"])
    thickness = spec_cfg.get("thickness_mm") or pack_cfg.get("thickness_mm")
    thickness = 1e-3 * thickness if thickness else float(2 * r[body].mean())
    # body spheres first, loading rows after, as a cut specimen
    order = np.concatenate([np.flatnonzero(body), np.flatnonzero(is_top),
                            np.flatnonzero(is_bottom)])
    cl = cluster[order]
    asm = Assembly(x[order], y[order], r[order], phase[order], cl.astype(np.int32),
                   np.empty(0), np.empty(0), np.empty(0), np.empty(0), density, thickness,
                   pack_cfg["mass_rule"], {"mesostructure": "import", "bond_tolerance": 0.0})
    n_body = int(body.sum())
    if is_top.any():
        asm = _subset(asm, np.arange(asm.n))
        top = np.arange(n_body, n_body + int(is_top.sum()))
        bottom = np.arange(top[-1] + 1, asm.n)
        kind = "rod" if top.size == 1 and bottom.size == 1 else "plates"
        gauge = spec_cfg.get("cmod_gauge_mm")
        left, right, length = cmod_gauge(asm, diameter, spec_cfg["cmod_kind"],
                                         1e-3 * gauge if gauge else None,
                                         tuple(1e-3 * np.asarray(spec_cfg["cmod_area_mm"])),
                                         spec_cfg["cmod_max_fraction"])
        return Specimen(asm, diameter, top, bottom, kind, spec_cfg["stiffness_factor"], left,
                        right, spec_cfg["cmod_kind"], length)
    asm = _subset(asm, np.arange(asm.n))
    cfg = dict(spec_cfg, loading=loading or spec_cfg["loading"])
    return make_specimen(asm, diameter, cfg)


def run_import(csv_path, out_path, config, loading=None, figure_path=None):
    """``ctdem import``: a specimen file from a packing CSV."""
    spec = import_csv(csv_path, config, loading)
    log.info("imported %d spheres (%d clusters), D = %.1f mm, %s loading",
             int((spec.asm.phase != PHASE_LOAD).sum()), spec.asm.cluster_mass.size,
             spec.diameter * 1e3, spec.loading_kind)
    write_specimen(out_path, spec, inputs=[csv_path],
                   parameters={"specimen": config["specimen"], "pack": config["pack"],
                               "loading": loading})
    if figure_path is not None:
        from ctdem import pack_figures
        pack_figures.specimen_figure(spec, figure_path)
    return spec
