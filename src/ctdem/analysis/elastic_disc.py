"""The elastic Brazilian disc: stresses and strain energy under two opposed arc loads.

A disc of radius R carries a uniform radial pressure p over two arcs of half-angle alpha
centred on the loaded diameter, the load of a bearing strip or a flat jaw of width
b = D sin(alpha) (a rod or a point load in the limit alpha -> 0).  Michell's solution of the
plane problem gives the stresses as a Fourier series in the angle theta from the loaded
axis (only the even orders: the load is symmetric about both axes):

    sigma_rr = a_0 + sum_n (a_n / 2) (n rho^(n-2) - (n-2) rho^n) cos(n theta)
    sigma_tt = a_0 + sum_n (a_n / 2) ((n+2) rho^n - n rho^(n-2)) cos(n theta)
    sigma_rt =       sum_n (a_n / 2) n (rho^n - rho^(n-2)) sin(n theta)

with rho = r / R, a_0 = -2 p alpha / pi and a_n = -(4 p / pi) sin(n alpha) / n, tension
positive: sigma_rr = -p on the loaded arcs and zero elsewhere, sigma_rt = 0 on the rim.
Hondros's closed form along the loaded diameter (:func:`hondros_axis_stresses`) checks the
series.  Sums over theta are fast Fourier transforms; radial integrals Gauss-Legendre.

:func:`axis_shortening` integrates the strain along the loaded diameter: the elastic disc's
displacement between two points of it, the platens' included (benchmarks/disc_compliance.py).

Used to read the DEM's energy split (``ctdem.analysis.energy``): before the disc fractures,
the share of its elastic energy inside a band about the loaded diameter is set by the load's
spread b/D and the band's width alone (:func:`band_energy_split`), because the band holds the
highly stressed contact zones under the loaders.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["hondros_axis_stresses", "axis_shortening", "arc_load_stresses",
           "band_energy_split"]


def hondros_axis_stresses(rho, alpha, pressure=1.0):
    """Hondros's stresses along the loaded diameter, tension positive.

    Parameters
    ----------
    rho : array_like
        Position on the loaded diameter over the radius, in (-1, 1).
    alpha : float
        Half-angle of each loaded arc (rad), in (0, pi/2).
    pressure : float
        Radial pressure on the arcs (Pa).

    Returns
    -------
    sigma_x, sigma_y : ndarray
        Stress across the loaded diameter (tensile at the centre) and along it (Pa).
    """
    rho2 = np.asarray(rho, dtype=float) ** 2
    first = (1.0 - rho2) * math.sin(2.0 * alpha) / (1.0 - 2.0 * rho2 * math.cos(2.0 * alpha)
                                                      + rho2 ** 2)
    second = np.arctan((1.0 + rho2) / (1.0 - rho2) * math.tan(alpha))
    scale = 2.0 * pressure / math.pi
    return scale * (first - second), -scale * (first + second)


#: composite Gauss-Legendre along the diameter (node spacing 2e-4 R: arcs down to b/D ~ 1e-3)
_AXIS_ORDER, _AXIS_SEGMENTS = 32, 256


def axis_shortening(rho, load_width_over_d, nu, rho_low=None):
    """Elastic shortening of the loaded diameter between two points of it, over D, per
    sigma_s / E.

    g = -1/2 int_{rho_low}^{rho} (s_y - nu s_x) drho' with Hondros's axis stresses per unit
    sigma_s = 2 P / (pi D L) (plane stress, or the plane constants of a 2-D assembly), so that
    the shortening is g D sigma_s / E; rho = 1 and rho_low = -1 is the platens' approach.

    Parameters
    ----------
    rho : float
        Upper point over R, in (-1, 1].
    load_width_over_d : float
        Width b of each loaded arc's chord over D, in (0, 1).
    nu : float
        Poisson's ratio.
    rho_low : float, optional
        Lower point over R (default -rho).

    Returns
    -------
    float

    Examples
    --------
    Two point loads: 4 artanh(rho) - (1 - nu) rho between +-rho R.

    >>> round(axis_shortening(0.5, 1e-6, 0.2), 5), round(4 * math.atanh(0.5) - 0.4, 5)
    (1.79722, 1.79722)
    """
    alpha = math.asin(load_width_over_d)
    pressure = math.pi / (2.0 * math.sin(alpha))  # per unit sigma_s = P / (pi R L)
    low = -rho if rho_low is None else rho_low
    base, base_weights = np.polynomial.legendre.leggauss(_AXIS_ORDER)
    edges = np.linspace(low, rho, _AXIS_SEGMENTS + 1)
    half = 0.5 * np.diff(edges)[:, None]
    nodes = (0.5 * (edges[:-1] + edges[1:]))[:, None] + half * base
    sx, sy = hondros_axis_stresses(nodes.ravel(), alpha, pressure)
    return float(-0.5 * np.sum((half * base_weights).ravel() * (sy - nu * sx)))


def _coefficients(alpha, pressure, terms):
    orders = np.arange(2, terms + 1, 2)
    return orders, -(4.0 * pressure / math.pi) * np.sin(orders * alpha) / orders


def arc_load_stresses(rho, alpha, pressure=1.0, terms=1000, angles=4096):
    """Polar stresses of the arc-loaded disc on a grid of radii and equally spaced angles.

    Parameters
    ----------
    rho : array_like
        Radii over R, in [0, 1].
    alpha : float
        Half-angle of each loaded arc (rad).
    pressure : float
        Radial pressure on the arcs (Pa).
    terms : int
        Highest Fourier order kept (the series resolves the rim to about pi R / terms).
    angles : int
        Number of angles theta_j = 2 pi j / angles from the loaded axis (>= 2 terms).

    Returns
    -------
    theta : ndarray, shape (angles,)
        The angles (rad).
    sigma_rr, sigma_tt, sigma_rt : ndarray, shape (len(rho), angles)
        Radial, hoop and shear stress (Pa), tension positive.
    """
    if angles < 2 * terms:
        raise ValueError(f"angles ({angles}) must be at least 2 x terms ({terms})")
    rho = np.atleast_1d(np.asarray(rho, dtype=float))
    orders, a = _coefficients(alpha, pressure, terms)
    low = rho[:, None] ** (orders - 2)
    high = rho[:, None] ** orders
    half = 0.5 * a
    c_rr = half * (orders * low - (orders - 2) * high)
    c_tt = half * ((orders + 2) * high - orders * low)
    c_rt = half * orders * (high - low)
    a0 = -2.0 * pressure * alpha / math.pi

    def cosine_sum(coeff):
        spectrum = np.zeros((len(rho), angles), dtype=complex)
        spectrum[:, orders] = coeff
        return np.fft.fft(spectrum, axis=1)

    theta = 2.0 * math.pi * np.arange(angles) / angles
    sigma_rr = a0 + cosine_sum(c_rr).real
    sigma_tt = a0 + cosine_sum(c_tt).real
    sigma_rt = -cosine_sum(c_rt).imag
    return theta, sigma_rr, sigma_tt, sigma_rt


def band_energy_split(load_width_over_d, band_width_over_d, nu=0.2, terms=1000,
                      angles=4096, radii=800):
    """Strain energy of the elastic disc inside and outside a band about the loaded diameter.

    Parameters
    ----------
    load_width_over_d : float
        Width b of each loaded arc's chord over D (b = D sin(alpha)), in (0, 1).
    band_width_over_d : float
        Width of the band |x| < w / 2 about the loaded diameter over D.
    nu : float
        Poisson's ratio (plane stress).
    terms, angles, radii : int
        Fourier orders, angles and Gauss-Legendre radii of the quadrature.

    Returns
    -------
    dict
        ``band_share`` (energy in the band over the whole), ``ratio`` (band over rest: the
        energy split's absorbed over released of an unfractured disc) and ``band_area_share``.
    """
    alpha = math.asin(load_width_over_d)
    nodes, weights = np.polynomial.legendre.leggauss(radii)
    rho = 0.5 * (nodes + 1.0)
    weights = 0.5 * weights
    theta, s_rr, s_tt, s_rt = arc_load_stresses(rho, alpha, terms=terms, angles=angles)
    density = s_rr ** 2 + s_tt ** 2 - 2.0 * nu * s_rr * s_tt + 2.0 * (1.0 + nu) * s_rt ** 2
    area = (weights * rho)[:, None] * np.full(angles, 2.0 * math.pi / angles)
    inside = np.abs(rho[:, None] * np.sin(theta)[None, :]) < band_width_over_d
    energy = density * area
    band, whole = float(energy[inside].sum()), float(energy.sum())
    rest = whole - band
    return {"band_share": band / whole, "ratio": band / rest if rest > 0 else math.inf,
            "band_area_share": float(area[inside].sum() / area.sum())}
