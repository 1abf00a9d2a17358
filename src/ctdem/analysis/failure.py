"""The failure mode of a Brazilian test: a central split, crushing under the loaders, or mixed.

A Brazilian test measures the tensile strength only when the disc splits along the loaded
diameter from the centre; local crushing under a loader is the classic invalid test
(EN 12390-6, ASTM C496, the ISRM suggested method).  :func:`classify` tells them apart from
where the bonds broke, with positions at each bond's midpoint from the initial centres
``x0, y0`` (disc centre at (0, 0), loading axis x = 0, R = D/2):

- the damage up to the peak (bonds broken at a step <= the peak's), as the shares of those
  bonds in the *central band* ``|x| < 0.25 R, |y| < 0.6 R`` and in the *loader zones*
  ``|y| > 0.8 R``, the contact zones within 0.2 R of the poles where the bearing body's
  compression concentrates;
- the final crack (bonds broken by the end): it runs *pole to pole* when each of
  :data:`CRACK_BINS` equal bins of y over ``|y| <= 0.8 R`` holds at least one broken bond
  within ``|x| < 0.25 R``;
- the crack that opens: the centre of the jump of ux across mid-height at the end of the run
  (:func:`ctdem.analysis.fpz.fpz_from_jump`, located when the jump is positive and explains
  the analysis threshold's share of the field).  Broken bonds along the loaded diameter do not
  make a split by themselves: on the sample's D30 disc at 60 deg they reach every bin while
  the disc opens along a chord at 0.64 R, around an aggregate (BENCHMARKS.md, failure mode).

Why the loader zones start at 0.8 R: along the loaded diameter the split's own tension
reaches far towards the poles.  In Hondros's elastic solution for a load spread over a strip
of width b, sigma_xx on the diameter at 0.6 R is still 0.95, 0.74 and 0.47 of its centre value
for b = D/15, D/6 and D/4 and turns compressive only at 0.87, 0.77 and 0.70 R (under a point
load it is tensile all along).  Damage at 0.6-0.8 R is therefore the split crack growing
towards the loaders, as on the sample's strip-loaded discs, where every bond broken before
the peak broke in tension and 0-7 % of them lie beyond 0.8 R (BENCHMARKS.md, failure mode);
an earlier rule that counted 0.6-0.8 R as the loaders' classified such splits as mixed
whenever their crack grew a little longer before the peak.

Rules: ``central_split`` when the crack runs pole to pole, opens within the same strip
``|x| < 0.25 R`` (or its opening is not located) and the loader zones do not dominate the
damage up to the peak (their share below :data:`LOADER_AREA_SHARE`, the share
of the disc's area they cover: no more damage there than a uniform spread would put);
``pole_crushing`` when at least :data:`POLE_CRUSHING_SHARE` of that damage sits in the loader
zones and no pole-to-pole crack forms; ``mixed`` otherwise.  ``unclassified`` when the
simulation has no bond table with break steps.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["CENTRAL_BAND_HALF_WIDTH", "CENTRAL_BAND_HALF_HEIGHT", "LOADER_ZONE_FROM",
           "CRACK_HALF_SPAN", "CRACK_BINS", "CRACK_STRIP_HALF_WIDTH", "LOADER_AREA_SHARE",
           "POLE_CRUSHING_SHARE", "MODES", "UNCLASSIFIED", "RULE", "classify",
           "crack_bins_broken"]

#: Half-width of the central band, in units of R (issue 13's count: |x| < 0.25 R).
CENTRAL_BAND_HALF_WIDTH = 0.25

#: Half-height of the central band, in units of R (issue 13: |y| < 0.6 R).
CENTRAL_BAND_HALF_HEIGHT = 0.6

#: The loader zones are |y| > this, in units of R: the last 0.2 R under each loader is its
#: contact zone, where the compressed wedge under a rod or strip breaks in every mode (see
#: the module's note on Hondros's solution for why the zones start no nearer the centre).
LOADER_ZONE_FROM = 0.8

#: The final crack is sought over |y| <= this, in units of R: up to the loader zones, since a
#: split crack ends beside the compressed wedge rather than through it.
CRACK_HALF_SPAN = LOADER_ZONE_FROM

#: Bins of y over the crack's span: each 0.2 R high, about three particle diameters on the
#: sample discs (R / r_mean = 31 at D = 25 mm), so a continuous crack puts several broken
#: bonds in each and an empty bin is a gap of a few particles, a real interruption.
CRACK_BINS = 8

#: Half-width of the strip the crack must stay in, in units of R: the central band's, so a
#: crack that meanders around an aggregate still counts while one along a chord off the loaded
#: diameter does not.
CRACK_STRIP_HALF_WIDTH = CENTRAL_BAND_HALF_WIDTH

#: The share of the disc's area in the loader zones, 2 (acos(h) - h sqrt(1 - h^2)) / pi with
#: h = LOADER_ZONE_FROM (two circular segments), 0.104: damage spread uniformly over the disc
#: would put this share there; the loader zones dominate when they hold at least as much.
LOADER_AREA_SHARE = 2.0 * (math.acos(LOADER_ZONE_FROM)
                           - LOADER_ZONE_FROM * math.sqrt(1.0 - LOADER_ZONE_FROM ** 2)) / math.pi

#: The damage up to the peak sits "mostly" in the loader zones from this share on (a majority).
POLE_CRUSHING_SHARE = 0.5

#: The failure modes :func:`classify` gives.
MODES = ("central_split", "pole_crushing", "mixed")

#: The mode of a simulation without a bond table to classify.
UNCLASSIFIED = "unclassified"

#: The rule in words (metrics.json's ``failure.rule``, the report's Methods).
RULE = (f"central_split: the bonds broken by the end reach every one of {CRACK_BINS} bins of y "
        f"over |y| <= {CRACK_HALF_SPAN:g} R within |x| < {CRACK_STRIP_HALF_WIDTH:g} R (a crack "
        f"from pole to pole), the jump of ux across mid-height at the end opens within the same "
        f"strip (when it is located) and the loader zones |y| > {LOADER_ZONE_FROM:g} R hold "
        f"less than {LOADER_AREA_SHARE:.3f} (their share of the disc's area) of the bonds broken up to "
        f"the peak; pole_crushing: at least {POLE_CRUSHING_SHARE:g} of those in the loader zones "
        "and no crack from pole to pole; mixed: otherwise")


def crack_bins_broken(mid_x_m, mid_y_m, radius_m) -> np.ndarray:
    """How many broken bonds each bin of y along the central strip holds.

    Parameters
    ----------
    mid_x_m, mid_y_m : array_like
        Midpoints of the broken bonds, m (disc centre at (0, 0)).
    radius_m : float
        R = D/2, m.

    Returns
    -------
    ndarray of int
        :data:`CRACK_BINS` counts, bottom to top, of the midpoints with
        ``|x| < CRACK_STRIP_HALF_WIDTH R`` in equal bins of y over
        ``|y| <= CRACK_HALF_SPAN R``.

    Examples
    --------
    >>> crack_bins_broken([0.0, 0.0], [-0.7, 0.05], 1.0).tolist()
    [1, 0, 0, 0, 1, 0, 0, 0]
    """
    x, y = np.asarray(mid_x_m, dtype=float), np.asarray(mid_y_m, dtype=float)
    span = CRACK_HALF_SPAN * radius_m
    in_strip = (np.abs(x) < CRACK_STRIP_HALF_WIDTH * radius_m) & (np.abs(y) <= span)
    counts, _ = np.histogram(y[in_strip], bins=CRACK_BINS, range=(-span, span))
    return counts


def classify(x0_m, y0_m, bond_i, bond_j, break_step, step_peak, diameter_m, *,
             opening_centre_m=None) -> dict:
    """The failure mode of one run from its broken bonds (see the module's rules).

    Parameters
    ----------
    x0_m, y0_m : array_like
        Initial particle centres, m (disc centre at (0, 0), loading along y).
    bond_i, bond_j : array_like of int
        The bonds' two particles.
    break_step : array_like of int
        Step of each bond's break, -1 for a bond intact at the end.
    step_peak : int
        Solver step of the peak.
    diameter_m : float
        D, m.
    opening_centre_m : float, optional
        x of the crack's opening at mid-height at the end (the centre of the jump of ux), m;
        None when no opening is located, and then the broken bonds decide alone.

    Returns
    -------
    dict
        ``failure_mode`` (one of :data:`MODES`) and ``failure``: ``broken_peak`` and
        ``broken_end`` (bonds), ``central_share_peak`` and ``loader_share_peak`` (fractions
        of the bonds broken up to the peak; NaN when none broke), ``crack_bins_broken`` (bins
        holding a broken bond), ``crack_bins``, ``crack_pole_to_pole`` (bool),
        ``crack_strip_half_width_mm``, ``opening_centre_mm`` (None when not located),
        ``opening_central`` (bool, None when not located) and ``rule``.
    """
    x0, y0 = np.asarray(x0_m, dtype=float), np.asarray(y0_m, dtype=float)
    i, j = np.asarray(bond_i, dtype=np.int64), np.asarray(bond_j, dtype=np.int64)
    step = np.asarray(break_step, dtype=np.int64)
    R = 0.5 * diameter_m
    mx, my = 0.5 * (x0[i] + x0[j]), 0.5 * (y0[i] + y0[j])
    broken_end = step >= 0
    broken_peak = broken_end & (step <= step_peak)
    n_peak = int(broken_peak.sum())
    central = ((np.abs(mx) < CENTRAL_BAND_HALF_WIDTH * R)
               & (np.abs(my) < CENTRAL_BAND_HALF_HEIGHT * R))
    loader = np.abs(my) > LOADER_ZONE_FROM * R
    central_share = float(np.sum(broken_peak & central)) / n_peak if n_peak else math.nan
    loader_share = float(np.sum(broken_peak & loader)) / n_peak if n_peak else math.nan
    bins = crack_bins_broken(mx[broken_end], my[broken_end], R)
    pole_to_pole = bool(np.all(bins > 0))
    loaders_dominate = n_peak > 0 and loader_share >= LOADER_AREA_SHARE
    opening_central = (None if opening_centre_m is None
                       else bool(abs(opening_centre_m) < CRACK_STRIP_HALF_WIDTH * R))
    if pole_to_pole and not loaders_dominate and opening_central is not False:
        mode = "central_split"
    elif not pole_to_pole and n_peak > 0 and loader_share >= POLE_CRUSHING_SHARE:
        mode = "pole_crushing"
    else:
        mode = "mixed"
    return {"failure_mode": mode,
            "failure": {"broken_peak": n_peak, "broken_end": int(broken_end.sum()),
                        "central_share_peak": central_share, "loader_share_peak": loader_share,
                        "crack_bins_broken": int(np.sum(bins > 0)), "crack_bins": CRACK_BINS,
                        "crack_pole_to_pole": pole_to_pole,
                        "crack_strip_half_width_mm": CRACK_STRIP_HALF_WIDTH * R * 1e3,
                        "opening_centre_mm": (None if opening_centre_m is None
                                              else 1e3 * float(opening_centre_m)),
                        "opening_central": opening_central, "rule": RULE}}
