"""The energy ledger (physics-spec 8.9), whole specimen and band / rest regions.

Cumulative terms come from the step kernel (``SimState.sc``): friction (YADE's slip
formula), removed-bond energy (the elastic energy a contact held at the end of the
step before it broke, tensile or shear; at a shear break the whole elastic drop),
damping (the work of the damping force at the step-average velocity; with
``yade_compat`` YADE's estimate ``lambda dt |v| |F|`` on every body, driven ones
included), external work ``W = sum (force of loader on specimen) . v_avg dt``.  State
terms are evaluated at output: elastic ``sum Fn^2/2kn`` and ``|Fs|^2/(2 ks alpha)`` from
the stored post-law forces (``alpha = (ri + rj)/|d|``: with YADE's shear kinematics and
torque arms ``r - un/2`` this is the energy the bodies put into the shear spring, exactly
for equal radii; ``|Fs|^2/2ks`` misses ``(1/alpha - 1)`` of it at bonds with a gap, and
the removed, shear-break and slip energies carry the same factor; ``yade_compat`` keeps
YADE's ``|Fs|^2/2ks``), kinetic ``sum m v^{n-1/2} . v^{n+1/2} / 2`` (the on-step
estimate, with which an undamped linear lattice conserves energy to round-off).
With unequal radii the shear kinematics is not conservative: the bodies do the extra
work ``(ri - rj) un / (2 (ri + rj)) (wi - wj) Fs.t dt`` on a contact, which no term
books, so the residual shows it (small before the peak; after it, when the crack's
neighbours spin, about -1 % of W on a CT disc with gapped cluster bonds).
The band is ``|x| < band_width/2`` (contact point for contact terms, centre for
particle terms); the regional residual is not a balance (energy crosses the band
boundary) and W is booked to the band (the loaders sit on the centre line).
"""

from __future__ import annotations

import numpy as np

from ctdem.dem.layout import (
    PRM_BAND_HALF,
    PRM_YADE_COMPAT,
    SC_DAMPING_BAND,
    SC_FRICTION_BAND,
    SC_KINETIC_BAND,
    SC_REMOVED_SHEAR_BAND,
    SC_REMOVED_TENSILE_BAND,
    SC_UNTRACKED_BAND,
    SC_W,
)

__all__ = ["TERMS", "ledger"]

#: the ledger's terms in sim.h5 order (``untracked`` is non-zero only with yade_compat)
TERMS = ("W", "elastic_normal", "elastic_shear", "friction", "kinetic", "damping",
         "removed_tensile", "removed_shear", "untracked", "residual")


def _elastic(state):
    it = state.inter
    yade_compat = state.prm[PRM_YADE_COMPAT] != 0.0
    real = it["state"] == 1
    x, y, r = state.p["x"], state.p["y"], state.scene.r
    i, j = it["i"][real], it["j"][real]
    kn, ks = it["kn"][real], it["ks"][real]
    fn = it["fn"][real]
    en = 0.5 * fn * fn / kn
    dx = x[j] - x[i]
    dy = y[j] - y[i]
    d = np.hypot(dx, dy)
    # the shear spring holds |Fs|^2 / (2 ks alpha), alpha = (ri + rj) / |d| (YADE's shear
    # kinematics with torque arms r - un/2; _kernels_law._shear_energy_factor)
    factor = 1.0 if yade_compat else d / (r[i] + r[j])
    with np.errstate(divide="ignore", invalid="ignore"):
        es = np.where(ks > 0, 0.5 * (it["fsx"][real] ** 2 + it["fsy"][real] ** 2) / ks * factor,
                      0.0)
    un = r[i] + r[j] - d
    xc = x[i] + (r[i] - 0.5 * un) * dx / d
    return en, es, xc


def ledger(state) -> dict:
    """Energy terms now, in J.

    Returns
    -------
    dict
        ``{"whole": {...}, "band": {...}, "rest": {...}}``, each with the keys of :data:`TERMS`.
    """
    sc = state.sc
    band_half = state.prm[PRM_BAND_HALF]
    en, es, xc = _elastic(state)
    inband = np.abs(xc) < band_half
    out = {}
    # a region's slot is the band's plus the region (0 band, 1 rest: ctdem.dem.layout)
    for region, sel, off in (("band", inband, 0), ("rest", ~inband, 1)):
        terms = {
            "W": float(sc[SC_W]) if region == "band" else 0.0,
            "elastic_normal": float(np.sum(en[sel])),
            "elastic_shear": float(np.sum(es[sel])),
            "friction": float(sc[SC_FRICTION_BAND + off]),
            "kinetic": float(sc[SC_KINETIC_BAND + off]),
            "damping": float(sc[SC_DAMPING_BAND + off]),
            "removed_tensile": float(sc[SC_REMOVED_TENSILE_BAND + off]),
            "removed_shear": float(sc[SC_REMOVED_SHEAR_BAND + off]),
            "untracked": float(sc[SC_UNTRACKED_BAND + off]),
        }
        out[region] = terms
    whole = {k: out["band"][k] + out["rest"][k] for k in out["band"]}
    whole["elastic_normal"] = float(np.sum(en))
    whole["elastic_shear"] = float(np.sum(es))
    for terms in (whole, out["band"], out["rest"]):
        terms["residual"] = terms["W"] - sum(v for k, v in terms.items() if k != "W")
    out["whole"] = whole
    return out
