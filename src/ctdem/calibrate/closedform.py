"""Closed-form macroscopic constants of a regular triangular lattice of equal bonded spheres.

The lattice has centre spacing ``d``, columns along y (bond directions 90 and +-30 degrees),
out-of-plane length ``L`` (the 2-D model's thickness), contact stiffnesses ``kn`` (normal)
and ``ks`` (tangential) in N/m and bond capacities ``An`` (tensile) in N.

Elastic constants (derived from the lattice's strain energy)
-----------------------------------------------------------
Under a uniform strain ``eps`` the lattice deforms affinely: every sphere is a centre of
inversion symmetry, so the forces of opposite bonds cancel, and the torque on a sphere,
``r ks sum_b d (n_b . eps . t_b)``, vanishes because ``sum_b sin(2 phi_b) = sum_b cos(2
phi_b) = 0`` over the three directions: no sphere rotates (beyond the rigid rotation).  A
bond of direction ``n`` (tangent ``t``) then stretches by ``d (n.eps.n)`` and slides by
``d (n.eps.t)``; with three bonds per sphere and the area ``(sqrt(3)/2) d^2`` per sphere the
strain energy per unit volume is::

    w = (sqrt(3) / L) < kn (n.eps.n)^2 + ks (n.eps.t)^2 >

where ``< >`` averages over the three directions.  Their fourth moments are isotropic,
``<n_i n_j n_k n_l> = (d_ij d_kl + d_ik d_jl + d_il d_jk) / 8``, hence
``<(n.eps.n)^2> = ((tr eps)^2 + 2 eps:eps) / 8`` and, since ``<|eps.n|^2> = eps:eps / 2``,
``<(n.eps.t)^2> = eps:eps / 4 - (tr eps)^2 / 8``.  So ``w = lam/2 (tr eps)^2 + mu eps:eps``
with the plane Lame constants::

    lam = sqrt(3) (kn - ks) / (4 L),    mu = sqrt(3) (kn + ks) / (4 L)

and the plane (in-plane uniaxial stress) constants ``E = 4 mu (lam + mu) / (lam + 2 mu)``,
``nu = lam / (lam + 2 mu)``::

    E  = (2 / sqrt(3)) (kn / L) * 3 (kn + ks) / (3 kn + ks)
    nu = (kn - ks) / (3 kn + ks)

For ``ks = 0`` this is the central-force triangular network, ``E = 2 kn / (sqrt(3) L)``,
``nu = 1/3``.  (The form ``(2/sqrt(3)) (kn/L) (kn + 3 ks)/(3 kn + ks)`` quoted in issue 14's
brief is not what the energy gives: it misses a factor ``3 (kn + ks)/(kn + 3 ks)``, i.e. 3
at ``ks = 0``.)

Strengths of the perfect lattice (first bond failure, uniaxial stress along y)
-----------------------------------------------------------------------------
With ``eps_yy = sigma / E`` and ``eps_xx = -nu sigma / E`` the vertical bonds carry
``Fn = kn d sigma / E`` and no shear; the +-30-degree bonds carry
``Fn = kn d (1 - 3 nu) sigma / (4 E)`` and ``|Fs| = ks d sqrt(3) (1 + nu) sigma / (4 E)``
(``n.eps.n = (3 eps_xx + eps_yy)/4``, ``n.eps.t = sqrt(3) (eps_yy - eps_xx)/4``).

- Tension: the vertical bonds break when their force reaches the capacity ``An``::

      f_t = An E / (kn d) = An 2 sqrt(3) (kn + ks) / (d L (3 kn + ks))

  provided the inclined bonds, which carry less normal force, do not slip first
  (``|Fs| <= As - Fn tan(phi)``, signed Fn, physics-spec 2.2): checked.
- Compression: no bond is in tension (``1 - 3 nu > 0`` for ``ks > 0``), so the first failure
  is the slip of the inclined bonds, ``|Fs| - Fn tan(phi) = As`` with Fn now compressive::

      f_c = 4 As E / (d (ks sqrt(3) (1 + nu) - kn tan(phi) (1 - 3 nu)))

  (infinite when the bracket is not positive: friction alone holds them).  This is the
  stress of the first bond failure; the lattice goes on carrying load through its frictional
  contacts, so the virtual test's peak need not be it.
"""

from __future__ import annotations

import math

__all__ = ["triangular_elastic_constants", "triangular_strengths"]


def triangular_elastic_constants(kn_N_m, ks_N_m, thickness_m) -> dict:
    """Plane Young's modulus and Poisson's ratio of a triangular lattice of equal spheres.

    Parameters
    ----------
    kn_N_m, ks_N_m : float
        Normal and tangential contact stiffness (N/m).
    thickness_m : float
        Out-of-plane length L (m).

    Returns
    -------
    dict
        ``E_Pa`` = ``(2/sqrt(3)) (kn/L) 3 (kn + ks)/(3 kn + ks)`` and ``nu`` =
        ``(kn - ks)/(3 kn + ks)``; the derivation is in the module docstring.  Neither depends
        on the spacing d.

    Examples
    --------
    >>> c = triangular_elastic_constants(1.0, 0.0, 1.0)
    >>> round(c["E_Pa"], 6), round(c["nu"], 6)
    (1.154701, 0.333333)
    """
    kn, ks, L = float(kn_N_m), float(ks_N_m), float(thickness_m)
    e = 2.0 / math.sqrt(3.0) * kn / L * 3.0 * (kn + ks) / (3.0 * kn + ks)
    return {"E_Pa": e, "nu": (kn - ks) / (3.0 * kn + ks)}


def triangular_strengths(kn_N_m, ks_N_m, an_N, as_N, tanphi, spacing_m, thickness_m) -> dict:
    """Uniaxial tensile strength and first-failure compressive stress of a perfect lattice.

    Loading along y, the lattice's columns along y (bonds at 90 and +-30 degrees); the module
    docstring derives both.

    Parameters
    ----------
    kn_N_m, ks_N_m : float
        Contact stiffnesses (N/m).
    an_N, as_N : float
        Tensile capacity ``T min(r)^2`` and shear cohesion ``C min(r)^2`` of a bond (N).
    tanphi : float
        Friction coefficient of the bonds.
    spacing_m : float
        Centre spacing d (m).
    thickness_m : float
        Out-of-plane length L (m).

    Returns
    -------
    dict
        ``f_t_Pa`` (the vertical bonds break in tension), ``f_c_first_Pa`` (the inclined bonds
        slip; ``inf`` if they cannot) and ``tension_mode``: ``"tension"`` when the inclined
        bonds hold up to ``f_t`` as assumed, ``"shear"`` when they would slip first (then
        ``f_t`` is not the strength).
    """
    kn, ks, d = float(kn_N_m), float(ks_N_m), float(spacing_m)
    c = triangular_elastic_constants(kn, ks, thickness_m)
    e, nu = c["E_Pa"], c["nu"]
    f_t = an_N * e / (kn * d)
    strain = f_t / e  # the inclined bonds at sigma = f_t
    fn_incl = kn * d * (1.0 - 3.0 * nu) * strain / 4.0
    fs_incl = ks * d * math.sqrt(3.0) * (1.0 + nu) * strain / 4.0
    tension_mode = "tension" if fs_incl <= as_N - fn_incl * tanphi else "shear"
    bracket = ks * math.sqrt(3.0) * (1.0 + nu) - kn * tanphi * (1.0 - 3.0 * nu)
    f_c = 4.0 * as_N * e / (d * bracket) if bracket > 0 else math.inf
    return {"f_t_Pa": f_t, "f_c_first_Pa": f_c, "tension_mode": tension_mode}
