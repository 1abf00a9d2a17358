"""Graded resolution (``pack.graded``): the fine grading only in a vertical band.

The crack of a Brazilian disc runs along the loading axis; :func:`graded_pack` keeps the
grading's fine classes in the band ``|x - x_c| < w/2`` and packs the rest with the grading
clipped at ``pack.graded.outside_d_min_mm``, so a specimen has fewer particles.  The quality
figures of such a packing are :func:`ctdem.pack.graded_report`.
"""

from __future__ import annotations

import logging

import numpy as np

from ctdem.pack.front import Domain, front_pack
from ctdem.pack.grading import Grading, clipped

__all__ = ["strip_domain", "graded_pack"]

log = logging.getLogger(__name__)


def strip_domain(domain: Domain, center_x, inner=-np.inf, outer=np.inf) -> Domain:
    """``domain`` cut to ``inner < |x - center_x| < outer`` (m), on the same grid."""
    ny, nx = domain.dist.shape
    offset = np.abs(domain.gx0 + domain.gh * np.arange(nx) - center_x)
    wall = np.minimum(offset - inner, outer - offset)
    return Domain(np.ascontiguousarray(np.minimum(domain.dist, wall[None, :])), domain.gx0,
                  domain.gy0, domain.gh, domain.box)


def graded_pack(domain: Domain, grading: Grading, rng, graded_cfg, default_center_x, source,
                *, fixed_x=(), fixed_y=(), fixed_r=(), domain_tol=0.0, keep_d_min=np.inf):
    """Fill a domain, with the fine part of the grading only in a central vertical band.

    Off (``band_width_mm`` null): one :func:`~ctdem.pack.front.front_pack` of ``grading``.
    On, for a band ``|x - x_c| < w/2``:

    1. the grading clipped at ``outside_d_min_mm`` (:func:`~ctdem.pack.grading.clipped`) fills
       the domain outside ``|x - x_c| = w/2 - e`` around the fixed discs, e the largest
       coarse diameter (the whole domain when e >= w/2 or with ``keep_d_min``); its
       spheres centred in the band are removed, but those of ``keep_d_min`` and more, so
       the coarse side ends in a random cut, not in a row along a wall;
    2. ``grading`` below ``keep_d_min`` fills the band, widened by its smallest diameter,
       around the fixed discs and the coarse ones, and into the pockets of that cut.

    The fine spheres thus reach at most their radius beyond the band edge, the coarse ones
    at most theirs into it, and the contacts across the band edge are about as dense as
    between the coarse spheres (a wall between the passes would leave a plane of missing
    contacts: a weak plane right where the crack runs).

    Parameters
    ----------
    domain : Domain
        The free region.
    grading : Grading
        The full (fine) grading.
    rng : numpy.random.Generator
        Source of the radii.
    graded_cfg : dict
        The validated ``pack.graded`` section.
    default_center_x : float
        Band centre x (m) when ``center_x_mm`` is null.
    source : str
        For error messages.
    fixed_x, fixed_y, fixed_r : (F,) array_like
        Discs already in place (cluster members).
    domain_tol : float
        How far (m) a disc may cross the domain boundary (and the strips' edges).
    keep_d_min : float
        Diameter (m) from which spheres are packed over the whole domain in pass 1 (the
        aggregates of the random mesostructure); default none.

    Returns
    -------
    x, y, r : (N,) ndarray
        The new discs (coarse ones first when on).
    attrs : dict
        ``graded_band_width_m``, ``graded_band_center_x_m``, ``graded_outside_d_min_m`` when
        on, else empty.
    """
    width_mm = graded_cfg.get("band_width_mm")
    if width_mm is None:
        x, y, r, _ = front_pack(domain, grading, rng, fixed_x=fixed_x, fixed_y=fixed_y,
                                fixed_r=fixed_r, domain_tol=domain_tol)
        return x, y, r, {}
    half = 0.5e-3 * width_mm
    center_mm = graded_cfg.get("center_x_mm")
    center_x = default_center_x if center_mm is None else 1e-3 * center_mm
    d_min = 1e-3 * graded_cfg.get("outside_d_min_mm", 0.7)
    coarse = clipped(grading, d_min=d_min, source=source, field="pack.graded.outside_d_min_mm")
    fine = clipped(grading, d_max=keep_d_min, source=source, field="pack.graded")
    fixed = [np.asarray(a, float) for a in (fixed_x, fixed_y, fixed_r)]
    reach = float(coarse.d_max.max())
    inner = half - reach if reach < half and not np.isfinite(keep_d_min) else -np.inf
    cx, cy, cr, _ = front_pack(strip_domain(domain, center_x, inner=inner), coarse, rng,
                               fixed_x=fixed[0], fixed_y=fixed[1], fixed_r=fixed[2],
                               domain_tol=domain_tol)
    keep = (np.abs(cx - center_x) >= half) | (2 * cr >= keep_d_min * (1 - 1e-12))
    cx, cy, cr = cx[keep], cy[keep], cr[keep]
    band = strip_domain(domain, center_x, outer=half + float(fine.d_min.min()))
    bx, by, br, _ = front_pack(band, fine, rng, fixed_x=np.concatenate([fixed[0], cx]),
                               fixed_y=np.concatenate([fixed[1], cy]),
                               fixed_r=np.concatenate([fixed[2], cr]), domain_tol=domain_tol)
    log.info("graded: %d spheres in the %.3g mm band at x = %.4g mm, %d outside (d >= %.3g mm)",
             bx.size, 2e3 * half, 1e3 * center_x, cx.size, 1e3 * d_min)
    attrs = {"graded_band_width_m": 2 * half, "graded_band_center_x_m": float(center_x),
             "graded_outside_d_min_m": d_min}
    return (np.concatenate([cx, bx]), np.concatenate([cy, by]), np.concatenate([cr, br]),
            attrs)
