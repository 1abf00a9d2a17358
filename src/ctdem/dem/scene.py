"""The scene of a simulation: particles, clusters, loading bodies, gauge, materials.

A :class:`Scene` is built from plain arrays (:func:`build_scene`) or read from a
specimen file of the contract in docs/file-formats.md (:func:`load_specimen`).
Masses and inertias follow YADE's ``utils.sphere`` (3D spheres,
``m = (4/3 pi r^3) rho``, ``I = (2/5 V r^2) rho``); clusters take mass and inertia
from the specimen file, scaled by material density / file density.
"""

from __future__ import annotations

import dataclasses
import logging
import math

import numpy as np

from ctdem.codes import KIND_BOTTOM, KIND_FREE, KIND_MEMBER, KIND_TOP, PHASE_AGGREGATE
from ctdem.errors import InputError
from ctdem.formats.specimen import MADE_BY, read_specimen

__all__ = ["Scene", "Materials", "build_scene", "load_specimen", "materials_from_config",
           "MAT_MATRIX", "MAT_AGGREGATE", "MAT_LOADER"]

log = logging.getLogger(__name__)

#: rows of the per-material tables of :class:`Materials` (``Scene.mat``)
MAT_MATRIX, MAT_AGGREGATE, MAT_LOADER = 0, 1, 2


@dataclasses.dataclass
class Materials:
    """Contact parameters as tables indexed by material (0 matrix, 1 aggregate, 2 loader).

    ``rule`` 0 = ``pair`` (paper), 1 = ``yade`` (harmonic per material).  Per-material
    arrays are used by the yade rule, ``*_pair`` (3, 3) tables by the pair rule.
    ``bond_capacity`` is ``material.bond_capacity``: ``radius_squared`` (bond strengths
    ``T min(R)^2``, ``C min(R)^2``), ``radius_length`` (``T min(R) L``, ``C min(R) L``) or
    ``radius_mean_squared`` (``T Rm^2``, ``C Rm^2``, Rm the mean radius;
    :func:`ctdem.dem.contacts.make_bonds`).
    """

    rule: int
    e_mat: np.ndarray
    nu_mat: np.ndarray
    t_mat: np.ndarray
    c_mat: np.ndarray
    e_pair: np.ndarray
    nu_pair: np.ndarray
    t_pair: np.ndarray
    c_pair: np.ndarray
    tanphi_pair: np.ndarray
    density: float
    cohesive: np.ndarray  # bool per material
    bond_capacity: str = "radius_squared"


def materials_from_config(material: dict, stiffness_factor: float = 10.0) -> Materials:
    """Tables of :class:`Materials` from the ``material`` config section.

    Parameters
    ----------
    material : dict
        The validated ``material`` section (moduli in GPa, strengths in MPa).
    stiffness_factor : float
        E of the loading bodies over the matrix E (from the specimen's ``/loading`` attrs,
        unless ``material.loading_stiffness_factor`` overrides it).
    """
    if material.get("loading_stiffness_factor") is not None:
        stiffness_factor = float(material["loading_stiffness_factor"])
    em = material["matrix_E_GPa"] * 1e9
    ei = material["itz_E_GPa"] * 1e9
    nu = material["nu"]
    tm = material["matrix_T_MPa"] * 1e6
    cm = material["matrix_C_MPa"] * 1e6
    ti = material["itz_T_MPa"] * 1e6
    cii = material["itz_C_MPa"] * 1e6
    el = stiffness_factor * em
    if 2.0 / ei - 1.0 / em <= 0:
        raise InputError(None, "material.itz_E_GPa", "must be below twice the matrix modulus",
                         "lower itz_E_GPa")
    e_agg = 1.0 / (2.0 / ei - 1.0 / em)  # harmonic rule gives E_itz for equal radii
    tanphi = math.tan(math.radians(material["friction_deg"]))
    e_pair = np.array([[em, ei, el], [ei, ei, el], [el, el, el]])
    t_pair = np.array([[tm, ti, 0.0], [ti, ti, 0.0], [0.0, 0.0, 0.0]])
    c_pair = np.array([[cm, cii, 0.0], [cii, cii, 0.0], [0.0, 0.0, 0.0]])
    return Materials(
        rule={"pair": 0, "yade": 1}[material["stiffness_rule"]],
        e_mat=np.array([em, e_agg, el]), nu_mat=np.full(3, nu),
        t_mat=np.array([tm, ti, 0.0]), c_mat=np.array([cm, cii, 0.0]),
        e_pair=e_pair, nu_pair=np.full((3, 3), nu), t_pair=t_pair, c_pair=c_pair,
        tanphi_pair=np.full((3, 3), tanphi), density=float(material["density_kg_m3"]),
        cohesive=np.array([True, True, False]),
        bond_capacity=material.get("bond_capacity", "radius_squared"))


@dataclasses.dataclass
class Scene:
    """Arrays of a scene (all float64 SI, ints int64).

    Attributes
    ----------
    x, y, r, m, inertia : (N,) ndarray
    kind : (N,) int8 ndarray, ``KIND_*`` of :mod:`ctdem.codes` (free, cluster member, top
        and bottom loading body).
    mat : (N,) int64 ndarray, material index (0 matrix, 1 aggregate, 2 loader).
    phase : (N,) uint8, as in the specimen file.
    cluster : (N,) int64, -1 free.
    cl_x, cl_y, cl_m, cl_inertia : (C,) ndarray, cluster centroid, mass, inertia.
    top, bottom, cmod_left, cmod_right : int64 ndarray of particle ids.
    """

    x: np.ndarray
    y: np.ndarray
    r: np.ndarray
    m: np.ndarray
    inertia: np.ndarray
    kind: np.ndarray
    mat: np.ndarray
    phase: np.ndarray
    cluster: np.ndarray
    cl_x: np.ndarray
    cl_y: np.ndarray
    cl_m: np.ndarray
    cl_inertia: np.ndarray
    top: np.ndarray
    bottom: np.ndarray
    cmod_left: np.ndarray
    cmod_right: np.ndarray
    materials: Materials
    diameter_m: float = 0.0
    thickness_m: float = 1e-3
    loading_kind: str = "rod"
    source: str = "arrays"
    bond_factor_hint: float = 1.0  # 1 + the specimen file's bond_tolerance attribute
    made_by: dict = dataclasses.field(default_factory=dict)  # formats.specimen.MADE_BY

    @property
    def n(self) -> int:
        """Number of particles (loading bodies included)."""
        return self.x.shape[0]

    @property
    def n_clusters(self) -> int:
        """Number of rigid clusters."""
        return self.cl_x.shape[0]


def _sphere_mass(r, rho):
    volume = 4.0 / 3.0 * math.pi * r ** 3
    return volume * rho, 2.0 / 5.0 * volume * r ** 2 * rho


def build_scene(x, y, r, phase=None, cluster=None, *, materials: Materials,
                cluster_mass=None, cluster_inertia=None, cluster_x=None, cluster_y=None,
                file_density_kg_m3=None, top=(), bottom=(), cmod_left=(), cmod_right=(),
                diameter_m=0.0, thickness_m=1e-3, loading_kind="rod", source="arrays") -> Scene:
    """A :class:`Scene` from arrays.

    Parameters
    ----------
    x, y, r : (N,) array_like
        Centres and radii in m.
    phase : (N,) array_like of int, optional
        1 matrix (default), 2 aggregate, 3 loading body.
    cluster : (N,) array_like of int, optional
        Cluster index, -1 free (default all free).
    materials : Materials
        From :func:`materials_from_config`.
    cluster_mass, cluster_inertia, cluster_x, cluster_y : (C,) array_like, optional
        Cluster mass (kg), inertia about z through the centroid (kg m^2) and centroid; when
        missing they are computed as YADE (sum of member spheres, parallel-axis terms).
    file_density_kg_m3 : float, optional
        Density the cluster masses were computed with; masses are scaled by
        ``materials.density / file_density_kg_m3``.
    top, bottom : sequence of int
        Particle ids of the top (moving) and bottom (fixed) loading bodies.
    cmod_left, cmod_right : sequence of int
        Particle ids of the CMOD gauge.

    Returns
    -------
    Scene
    """
    x = np.ascontiguousarray(x, dtype=np.float64)
    y = np.ascontiguousarray(y, dtype=np.float64)
    r = np.ascontiguousarray(r, dtype=np.float64)
    n = x.shape[0]
    if y.shape != (n,) or r.shape != (n,):
        raise InputError(source, "particles", "x, y, r differ in length", "give equal arrays")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y)) and np.all(r > 0)):
        raise InputError(source, "particles", "non-finite centre or radius <= 0",
                         "fix the packing")
    phase = np.ones(n, np.uint8) if phase is None else np.asarray(phase, dtype=np.uint8)
    cluster = np.full(n, -1, np.int64) if cluster is None else np.asarray(cluster, np.int64)
    top = np.asarray(top, dtype=np.int64)
    bottom = np.asarray(bottom, dtype=np.int64)
    kind = np.full(n, KIND_FREE, dtype=np.int8)
    kind[cluster >= 0] = KIND_MEMBER
    kind[top] = KIND_TOP
    kind[bottom] = KIND_BOTTOM
    loaders = (kind == KIND_TOP) | (kind == KIND_BOTTOM)
    if np.any(loaders & (cluster >= 0)):
        raise InputError(source, "particles/cluster", "a loading-body sphere is in a cluster",
                         "set cluster -1 for loading bodies")
    mat = np.where(phase == PHASE_AGGREGATE, MAT_AGGREGATE, MAT_MATRIX).astype(np.int64)
    mat[loaders] = MAT_LOADER
    rho = materials.density
    m, inertia = _sphere_mass(r, rho)
    ncl = int(cluster.max()) + 1 if n and cluster.max() >= 0 else 0
    if ncl:
        counts = np.bincount(cluster[cluster >= 0], minlength=ncl)
        if np.any(counts == 0):
            raise InputError(source, "particles/cluster", "a cluster index has no members",
                             "number clusters 0..C-1 without gaps")
        sel = cluster >= 0
        msum = np.bincount(cluster[sel], weights=m[sel], minlength=ncl)
        if cluster_x is None:
            cluster_x = np.bincount(cluster[sel], weights=(m * x)[sel], minlength=ncl) / msum
            cluster_y = np.bincount(cluster[sel], weights=(m * y)[sel], minlength=ncl) / msum
        cluster_x = np.asarray(cluster_x, np.float64)
        cluster_y = np.asarray(cluster_y, np.float64)
        if cluster_mass is None:
            rho2 = (x - cluster_x[np.maximum(cluster, 0)]) ** 2 \
                + (y - cluster_y[np.maximum(cluster, 0)]) ** 2
            cluster_mass = msum
            cluster_inertia = np.bincount(cluster[sel], weights=(inertia + m * rho2)[sel],
                                          minlength=ncl)
        else:
            scale = 1.0
            if file_density_kg_m3 and file_density_kg_m3 != rho:
                scale = rho / file_density_kg_m3
                log.info("cluster masses scaled by %.4g (material density / file density)",
                         scale)
            cluster_mass = np.asarray(cluster_mass, np.float64) * scale
            cluster_inertia = np.asarray(cluster_inertia, np.float64) * scale
        if cluster_mass.shape != (ncl,) or np.any(cluster_mass <= 0) or \
                np.any(cluster_inertia <= 0):
            raise InputError(source, "clusters/mass", "cluster mass or inertia missing or <= 0",
                             "regenerate the specimen")
    else:
        cluster_x = cluster_y = cluster_mass = cluster_inertia = np.zeros(0)
    return Scene(x=x, y=y, r=r, m=m, inertia=inertia, kind=kind, mat=mat, phase=phase,
                 cluster=cluster, cl_x=np.asarray(cluster_x, np.float64).copy(),
                 cl_y=np.asarray(cluster_y, np.float64).copy(),
                 cl_m=np.asarray(cluster_mass, np.float64),
                 cl_inertia=np.asarray(cluster_inertia, np.float64), top=top, bottom=bottom,
                 cmod_left=np.asarray(cmod_left, np.int64),
                 cmod_right=np.asarray(cmod_right, np.int64), materials=materials,
                 diameter_m=float(diameter_m), thickness_m=float(thickness_m),
                 loading_kind=str(loading_kind), source=str(source))


def load_specimen(path, material: dict) -> Scene:
    """Read a specimen file (docs/file-formats.md) into a :class:`Scene`.

    Parameters
    ----------
    path : path-like
        ``specimen_D{mm}.h5`` from ``ctdem cut`` or ``ctdem import``.
    material : dict
        The validated ``material`` config section.

    Raises
    ------
    InputError
        If a dataset or attribute of the contract is missing or has wrong units.
    """
    spec = read_specimen(path)
    asm = spec.asm
    clustered = asm.cluster.size > 0 and asm.cluster.max() >= 0
    file_rho = asm.density if clustered and np.isfinite(asm.density) else None
    mats = materials_from_config(material, spec.stiffness_factor)
    scene = build_scene(
        asm.x, asm.y, asm.r, asm.phase, asm.cluster.astype(np.int64), materials=mats,
        cluster_mass=asm.cluster_mass if clustered else None,
        cluster_inertia=asm.cluster_inertia if clustered else None,
        cluster_x=asm.cluster_x if clustered else None,
        cluster_y=asm.cluster_y if clustered else None, file_density_kg_m3=file_rho,
        top=spec.top, bottom=spec.bottom, cmod_left=spec.cmod_left, cmod_right=spec.cmod_right,
        diameter_m=spec.diameter, thickness_m=asm.thickness, loading_kind=spec.loading_kind,
        source=str(path))
    scene.bond_factor_hint = 1.0 + float(asm.attrs.get("bond_tolerance", 0.0))
    scene.made_by = {key: asm.attrs[key] for key in MADE_BY if key in asm.attrs}
    return scene
