"""Synthetic ``sim.h5`` files with known answers, following docs/file-formats.md.

:func:`make_sim` builds a small, plausible Brazilian test: a disc of a few hundred
particles on a jittered hexagonal grid with a few aggregate clusters, bonds between
neighbours, a prescribed load path (linear to the peak, linear softening in CMOD, an
optional snap-back), a vertical crack band of known width that opens at mid-height, the
energy ledger split into band and rest with known fractions, broken bonds of known
kinds, modes and break steps, and the four snapshots.  It returns the path and the
answers the analysis must find.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

from ctdem.formats.hdf5 import write_h5

#: The ``stop_reason`` the solver writes when the test ran past its peak (dem.stop_fraction 0.3).
STOP_CRITERION = "P below 0.30 P_max after the peak"

BAND_FRACTIONS = {"elastic_normal": 0.3, "elastic_shear": 0.3, "friction": 0.5,
                  "kinetic": 0.5, "damping": 0.8, "removed_tensile": 1.0,
                  "removed_shear": 1.0}


def _disc(D, rng, r):
    pts = []
    rows = int(D / (math.sqrt(3) * r)) + 2
    for k in range(-rows, rows + 1):
        y = k * math.sqrt(3) * r
        shift = r if k % 2 else 0.0
        for i in range(-rows, rows + 1):
            x = 2 * r * i + shift
            if math.hypot(x, y) < 0.5 * D - r:
                pts.append((x, y))
    xy = np.array(pts) + rng.normal(0.0, 0.03 * r, (len(pts), 2))
    radius = r * rng.uniform(0.92, 1.0, len(pts))
    return xy[:, 0], xy[:, 1], radius, r


def make_sim(path, *, D_mm=50.0, L_mm=1.0, P_max=400.0, cmod_peak_mm=0.01, soft_mm=0.02,
             snap_back=False, fpz_width_mm=3.9, crack_x_mm=0.0, crack_theta_deg=0.0,
             samples=300, seed=0,
             pre_peak_fraction=0.4, residual_share=0.002, stop_reason=STOP_CRITERION,
             breaks=None, r_mm=None):
    """Write a synthetic ``sim.h5`` and return the known answers.

    Parameters
    ----------
    path : path-like
        Output file.
    D_mm, L_mm : float
        Disc diameter and out-of-plane length.
    P_max : float
        Peak force (N).
    cmod_peak_mm, soft_mm : float
        CMOD at the peak; CMOD increase over which P falls linearly from P_max to 0
        (it stops at 0.2 P_max).
    snap_back : bool
        Whether v falls back after the peak (a CMOD-controlled snap-back).
    fpz_width_mm, crack_x_mm : float
        Width and x-position at mid-height of the linear displacement ramp across the crack.
    crack_theta_deg : float
        Inclination of the crack (and of its band of broken bonds) from the loaded diameter:
        it runs along x = crack_x + tan(theta) y.
    samples : int
        Series length; CMOD grows linearly in time.
    pre_peak_fraction : float
        Share of the band's bonds broken by the peak.
    residual_share : float
        Energy balance residual as a fraction of W.
    stop_reason : str or None
        The root attribute ``stop_reason`` (default: the stop criterion, a complete run);
        None leaves it out (an older file).
    breaks : callable, optional
        ``breaks(mid_x_m, mid_y_m, R_m)`` of the bonds' midpoints (from x0, y0) and the disc
        radius gives each bond's break: 0 intact, 1 broken up to the peak, 2 broken after it
        (break steps spread evenly over the second half of the loading, or over the softening);
        by default the crack band's bonds break from the centre outwards.
    r_mm : float, optional
        Lattice radius of the particles (default D / 50: about 500 particles; the count grows
        as (D / r)^2).

    Returns
    -------
    dict
        ``path``, ``sigma_max_MPa``, ``alpha_deg`` (permille unit), ``v_over_D_peak``,
        ``cmod_peak_mm``, ``fpz_width_mm``, ``snap_back``, ``broken`` (counts by key),
        ``band_fractions``, ``particles``, ``jump_end_mm``, ``D_mm``, ``bond_mid_m`` (the
        bonds' midpoints x, y) and ``break_class`` (0, 1 or 2 per bond, as for ``breaks``).
    """
    rng = np.random.default_rng(seed)
    D, L = D_mm / 1e3, L_mm / 1e3
    x0, y0, r, r_nom = _disc(D, rng, D / 50.0 if r_mm is None else r_mm / 1e3)
    n = x0.size
    phase = np.ones(n, dtype=np.uint8)
    cluster = np.full(n, -1, dtype=np.int32)
    for k, (cx, cy) in enumerate([(-0.25, 0.2), (0.22, -0.25), (0.25, 0.25), (-0.2, -0.22)]):
        inside = np.hypot(x0 - cx * D, y0 - cy * D) < 3.2 * r_nom
        phase[inside], cluster[inside] = 2, k
    # Loading bodies: one rod sphere on top, one below.
    R_load = D / 10.0
    x0 = np.concatenate([x0, [0.0, 0.0]])
    y0 = np.concatenate([y0, [0.5 * D + R_load, -0.5 * D - R_load]])
    r = np.concatenate([r, [R_load, R_load]])
    phase = np.concatenate([phase, [3, 3]]).astype(np.uint8)
    cluster = np.concatenate([cluster, [-1, -1]]).astype(np.int32)
    top, bottom = n, n + 1
    # Bonds between neighbours (not inside a cluster, not aggregate-aggregate).
    pairs = np.array(sorted(cKDTree(np.c_[x0[:n], y0[:n]]).query_pairs(2.25 * r_nom)))
    bi, bj = pairs[:, 0], pairs[:, 1]
    agg_i, agg_j = phase[bi] == 2, phase[bj] == 2
    keep = ~(agg_i & agg_j)
    bi, bj = bi[keep], bj[keep]
    kind = (phase[bi] == 2) ^ (phase[bj] == 2)
    kind = kind.astype(np.uint8)
    nb = bi.size

    # Load path in CMOD (linear in time).
    c_pk, c_soft = cmod_peak_mm / 1e3, soft_mm / 1e3
    t = np.linspace(0.0, 1e-3, samples)
    cmod = np.linspace(0.0, c_pk + 1.0 * c_soft, samples)
    ipk = int(np.argmin(np.abs(cmod - c_pk)))
    cmod = cmod + (c_pk - cmod[ipk])  # put one sample exactly at the peak
    cmod[0] = 0.0
    v_pk = 0.0036 * D
    P = np.where(cmod <= c_pk, P_max * cmod / c_pk,
                 P_max * np.maximum(1.0 - (cmod - c_pk) / c_soft, 0.2))
    beta = (0.3 if snap_back else 3.0) * v_pk / c_soft
    v = np.where(cmod <= c_pk, v_pk * cmod / c_pk,
                 v_pk * P / P_max + beta * (cmod - c_pk))
    step = np.arange(samples, dtype=np.int64) * 1000
    # Bonds that break: those in the crack band, from the centre outwards.
    mx = 0.5 * (x0[bi] + x0[bj])
    my = 0.5 * (y0[bi] + y0[bj])
    slope = math.tan(math.radians(crack_theta_deg))
    band = np.abs(mx - slope * my - crack_x_mm / 1e3) < 0.5 * fpz_width_mm / 1e3
    order = np.argsort(np.abs(my[band]))
    rank = np.empty(order.size)
    rank[order] = (np.arange(order.size) + 0.5) / order.size
    break_step = np.full(nb, -1, dtype=np.int64)
    pre = rank < pre_peak_fraction
    s_pk, s_end = int(step[ipk]), int(step[-1])
    band_steps = np.where(pre, 0.5 * s_pk + (s_pk - 0.5 * s_pk) * rank / pre_peak_fraction,
                          s_pk + 1 + (s_end - s_pk - 1) * (rank - pre_peak_fraction)
                          / (1 - pre_peak_fraction) * 0.9)
    break_step[band] = band_steps.astype(np.int64)
    if breaks is not None:
        break_class = np.asarray(breaks(mx, my, 0.5 * D), dtype=np.int64)
        break_step[:] = -1
        spans = ((1, 0.5 * s_pk, s_pk), (2, s_pk + 1, s_pk + 0.9 * (s_end - s_pk)))
        for cls, first, last in spans:
            chosen = np.flatnonzero(break_class == cls)
            break_step[chosen] = np.linspace(first, last, chosen.size).astype(np.int64)
    break_class = np.where(break_step < 0, 0, np.where(break_step <= s_pk, 1, 2))
    break_mode = np.zeros(nb, dtype=np.uint8)
    broken_ids = np.flatnonzero(break_step >= 0)
    break_mode[broken_ids] = np.where(np.arange(broken_ids.size) % 5 == 0, 2, 1)
    broken_by = {}
    for when, limit in (("peak", s_pk), ("end", s_end)):
        for kv, kname in ((0, "matrix"), (1, "itz")):
            for mv, mname in ((1, "tension"), (2, "shear")):
                broken_by[f"{kname}_{mname}_{when}"] = int(np.sum(
                    (break_step >= 0) & (break_step <= limit) & (kind == kv)
                    & (break_mode == mv)))
    broken_series = {}
    for kv, kname in ((0, "matrix"), (1, "itz")):
        for mv, mname in ((1, "tension"), (2, "shear")):
            sel = (kind == kv) & (break_mode == mv) & (break_step >= 0)
            broken_series[f"{kname}_{mname}"] = np.searchsorted(
                np.sort(break_step[sel]), step, side="right").astype(float)
    broken_total = sum(broken_series.values())
    coordination = 2.0 * (nb - broken_total) / n

    # Energy ledger.
    W = np.concatenate([[0.0], np.cumsum(0.5 * (P[1:] + P[:-1]) * np.diff(v))])
    elastic = 0.5 * P * v
    e = {"elastic_normal": 0.72 * elastic, "elastic_shear": 0.24 * elastic,
         "kinetic": 1e-4 * W, "friction": 1e-3 * W,
         "removed_tensile": 2e-3 * W * broken_total / max(broken_total[-1], 1),
         "removed_shear": 5e-4 * W * broken_total / max(broken_total[-1], 1)}
    e["residual"] = residual_share * W
    e["damping"] = np.maximum(W - sum(e.values()), 0.0)
    e["residual"] = W - sum(v_ for k, v_ in e.items() if k != "residual")
    e["W"] = W
    e_band = {k: BAND_FRACTIONS[k] * val for k, val in e.items() if k in BAND_FRACTIONS}
    e_rest = {k: (1.0 - BAND_FRACTIONS[k]) * val for k, val in e.items() if k in BAND_FRACTIONS}

    # Displacement field: elastic stretch + a ramp of width w across the crack.
    w = fpz_width_mm / 1e3
    xc = crack_x_mm / 1e3
    ramp = np.clip(2.0 * (x0 - slope * y0 - xc) / w, -1.0, 1.0)
    opening = np.maximum(cmod - c_pk, 0.0) + 0.02 * c_pk * (cmod / c_pk).clip(0, 1)
    datasets = {
        "series/step": (step, "1"), "series/t": (t, "s"), "series/v_top": (v, "m"),
        "series/P": (P, "N"), "series/cmod": (cmod, "m"),
        "series/broken_bonds": (broken_total, "1"), "series/coordination": (coordination, "1"),
        "particles/x0": (x0, "m"), "particles/y0": (y0, "m"), "particles/r": (r, "m"),
        "particles/phase": (phase, "label"), "particles/cluster": (cluster, "label"),
        "bonds/i": (bi.astype(np.int64), "label"), "bonds/j": (bj.astype(np.int64), "label"),
        "bonds/kind": (kind, "label"), "bonds/u0": (np.zeros(nb), "m"),
        "bonds/kn": (np.full(nb, 1e7), "N/m"), "bonds/ks": (np.full(nb, 2e6), "N/m"),
        "bonds/tensile_strength": (np.full(nb, 25.0), "N"),
        "bonds/shear_cohesion": (np.full(nb, 140.0), "N"),
        "bonds/break_step": (break_step, "1"), "bonds/break_mode": (break_mode, "label"),
    }
    for k, val in broken_series.items():
        datasets[f"series/broken/{k}"] = (val, "1")
    for group, ledger in (("energy", e), ("energy_band", e_band), ("energy_rest", e_rest)):
        for k, val in ledger.items():
            datasets[f"series/{group}/{k}"] = (val, "J")
    states = {"pre80": int(np.flatnonzero(P[:ipk] >= 0.8 * P_max)[0]), "peak": ipk,
              "post80": ipk + int(np.flatnonzero(P[ipk:] <= 0.8 * P_max)[0]),
              "end": samples - 1}
    attrs = {"dt": 1e-8, "particle_steps": float(n * s_end), "wall_s": 12.5,
             "diameter_m": D, "thickness_m": L, "loading_kind": "rod",
             "control": "cmod" if snap_back else "velocity",
             "series/energy_band/band_width_m": 0.004}
    if stop_reason is not None:
        attrs["stop_reason"] = stop_reason
    dn = np.hypot(x0[bj] - x0[bi], y0[bj] - y0[bi])
    ny2 = ((y0[bj] - y0[bi]) / dn) ** 2
    for name, k in states.items():
        eps = 0.3 * v[k] / D
        ux = eps * x0 + 0.5 * opening[k] * ramp
        uy = -v[k] * y0 / D + 0.5 * 0.15 * opening[k] * ramp
        ux[[top, bottom]] = 0.0
        uy[top], uy[bottom] = -v[k], 0.0
        state = np.where((break_step >= 0) & (break_step <= step[k]), break_mode, 0)
        intact = np.flatnonzero(state == 0)
        F0 = P[k] / 5.0
        bx = 0.5 * (x0[bi[intact]] + x0[bj[intact]])
        fn_b = F0 * (ny2[intact] - 0.35) * np.exp(-(bx / (0.25 * D)) ** 2) \
            * (1.0 + 0.3 * np.sin(7.0 * np.arange(intact.size)))
        ci = np.concatenate([bi[intact], [top, bottom]]).astype(np.int64)
        cj = np.concatenate([bj[intact], [int(np.argmax(y0[:n])), int(np.argmin(y0[:n]))]])
        fn = np.concatenate([fn_b, [P[k], P[k]]])
        g = f"snapshots/{name}"
        datasets.update({
            f"{g}/x": (x0 + ux, "m"), f"{g}/y": (y0 + uy, "m"), f"{g}/theta": (np.zeros_like(x0), "rad"),
            f"{g}/ux": (ux, "m"), f"{g}/uy": (uy, "m"), f"{g}/bond_state": (state.astype(np.uint8), "label"),
            f"{g}/contact_i": (ci, "label"), f"{g}/contact_j": (cj.astype(np.int64), "label"),
            f"{g}/fn": (fn, "N"), f"{g}/fs_x": (0.1 * fn, "N"), f"{g}/fs_y": (0.05 * fn, "N"),
            f"{g}/contact_bonded": (np.r_[np.ones(intact.size, bool), [False, False]], "1"),
        })
        attrs.update({f"{g}/step": int(step[k]), f"{g}/t": float(t[k]), f"{g}/P": float(P[k]),
                      f"{g}/v_top": float(v[k]), f"{g}/cmod": float(cmod[k])})
    write_h5(path, datasets, attrs, parameters={"synthetic": True, "seed": seed})
    sigma_max = 2 * P_max / (math.pi * D * L) / 1e6
    slope = -sigma_max / (c_soft / D * 1000.0)  # MPa per permille of CMOD/D
    return {"path": path, "D_mm": D_mm, "sigma_max_MPa": sigma_max,
            "alpha_deg": math.degrees(math.atan(-slope)), "v_over_D_peak": v[ipk] / D,
            "cmod_peak_mm": cmod_peak_mm, "fpz_width_mm": fpz_width_mm, "snap_back": snap_back,
            "broken": broken_by, "band_fractions": BAND_FRACTIONS, "particles": n,
            "jump_end_mm": opening[-1] * 1e3, "bonds": nb, "states": states,
            "bond_mid_m": (mx, my), "break_class": break_class}


# Bond maps for make_sim(breaks=...): 0 intact, 1 broken up to the peak, 2 after it.

#: Half-width of the constructed crack line, in R: inside the central band and the crack strip.
LINE = 0.1


def on_line(mx, my, R):
    """The bonds of a crack line along the loaded diameter, |x| < LINE R."""
    return np.abs(mx) < LINE * R


def central_line(mx, my, R):
    """A crack along the loaded diameter: its middle (|y| < 0.5 R) breaks up to the peak, the
    rest to the poles after it."""
    line = on_line(mx, my, R)
    return np.where(line & (np.abs(my) < 0.5 * R), 1, np.where(line, 2, 0))


def under_loaders(mx, my, R):
    """The bonds under the loaders: |y| > 0.85 R, |x| < 0.3 R (inside the loader zones)."""
    return (np.abs(my) > 0.85 * R) & (np.abs(mx) < 0.3 * R)


def loader_clusters(mx, my, R):
    """Breaks clustered under the loaders (|y| > 0.85 R) up to the peak, more beside them
    (|y| > 0.65 R) after it; none in the middle."""
    under = under_loaders(mx, my, R)
    return np.where(under, 1, np.where(np.abs(my) > 0.65 * R, 2, 0))


def both(mx, my, R):
    """The loader clusters and the middle of the line up to the peak, the line's ends after."""
    return np.where(under_loaders(mx, my, R), 1, central_line(mx, my, R))


def analysed_specimens(root, runs):
    """One synthetic sim and its metrics.json per ``(D_mm, P_max, make_sim options)``.

    Each goes in ``root/D<D>/``; returns the metrics.json paths in order.
    """
    import ctdem.analysis
    from ctdem.config import defaults

    metrics = []
    for D, P, options in runs:
        folder = root / f"D{D:g}"
        folder.mkdir()
        make_sim(folder / "sim.h5", D_mm=D, P_max=P, **options)
        ctdem.analysis.run(folder / "sim.h5", folder / "metrics.json", defaults())
        metrics.append(folder / "metrics.json")
    return metrics
