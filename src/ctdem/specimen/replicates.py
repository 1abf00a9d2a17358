"""Replicates of each diameter: what makes each specimen, its name, and where its disc lies.

``specimen.replicates`` gives n specimens per diameter.  Each is made by a loading axis
(``angle_deg``, the axis turned through the slice), a disc centre (``center_index`` into
``specimen.replicate_centers_mm``, or None for the one centre of ``ctdem cut``) and the pack
seed of the assembly it is cut from (``specimen.replicate_seeds``, default ``pack.seed``:
another seed packs another matrix around the same grains).  Angles, centres and seeds come
from ``specimen.replicate_angles_deg``, ``specimen.replicate_centers_mm`` and
``specimen.replicate_seeds`` where the configuration gives them (one entry per replicate; a
centre or seed list alone keeps the angle 0), else from the rule: angles 0, 180/n,
2 180/n, ... degrees at the one centre, and seed ``pack.seed`` for every replicate, or
``pack.seed + k`` for replicate k with ``replicate_seeds: distinct`` (a matrix of its own
each).

A specimen is named by what made it, ``D45_a060_s0`` (D in mm, angle in degrees, seed),
with ``_c1`` before the seed when the centres vary; one replicate at angle 0 of the
configured centre and seed keeps the plain ``D45`` of a single specimen per diameter.
:func:`parse_name` reads a name back.

Only the standard library is imported here: the workflow calls :func:`specimen_names`
while Snakemake parses the DAG.
"""

from __future__ import annotations

import math
import re
from typing import NamedTuple

from ctdem.errors import InputError

__all__ = ["Replicate", "NAME_PATTERN", "specimen_name", "parse_name", "replicates_of",
           "specimen_names", "pack_seeds", "find_replicate", "auto_centers", "replicate_center"]

HALF_TURN_DEG = 180.0
"""A disc loaded along a diameter is the same test after half a turn: angles lie in [0, 180)."""
#: ``specimen.replicate_seeds`` for a matrix of its own for each replicate: pack.seed + k.
DISTINCT_SEEDS = "distinct"

ANGLE_DECIMALS = 2
"""Decimals of an angle in a name; the name carries the angle exactly (0.01 degree)."""

NAME_PATTERN = r"D\d+(\.\d+)?(_a\d{3}(\.\d{1,2})?(_c\d+)?_s\d+)?"
"""A specimen name, as a Snakemake wildcard constraint."""

_NAME = re.compile(r"D(?P<d>\d+(?:\.\d+)?)(?:_a(?P<a>\d{3}(?:\.\d{1,2})?)"
                   r"(?:_c(?P<c>\d+))?_s(?P<s>\d+))?")


class Replicate(NamedTuple):
    """What makes one specimen.

    Attributes
    ----------
    diameter_mm : float
    angle_deg : float
        The loading axis, counter-clockwise from the slice's vertical (degrees, [0, 180)).
    center_index : int or None
        Index into the replicate centres; None: the centre ``ctdem cut`` takes by default.
    seed : int or None
        Pack seed of the assembly; None for the plain name (the configured ``pack.seed``).
    replicate : int
        Its position among the replicates of its diameter (0 ...).
    """

    diameter_mm: float
    angle_deg: float = 0.0
    center_index: int | None = None
    seed: int | None = None
    replicate: int = 0


def _angle_text(angle_deg):
    """``060``, ``022.5``: three integer digits, then at most two decimals."""
    return f"{angle_deg:06.{ANGLE_DECIMALS}f}".rstrip("0").rstrip(".")


def specimen_name(rep: Replicate) -> str:
    """The name of a specimen (``D45``, ``D45_a060_s0``, ``D45_a000_c1_s0``)."""
    name = f"D{rep.diameter_mm:g}"
    if rep.seed is None:
        return name
    centre = "" if rep.center_index is None else f"_c{rep.center_index}"
    return f"{name}_a{_angle_text(rep.angle_deg)}{centre}_s{rep.seed}"


def parse_name(name, replicate=0) -> Replicate:
    """What made the specimen ``name`` (the inverse of :func:`specimen_name`).

    Raises
    ------
    InputError
        For a name that is not a specimen name.
    """
    match = _NAME.fullmatch(str(name))
    if match is None:
        raise InputError(None, "specimen name", f"cannot read {name!r}",
                         "give D<mm> or D<mm>_a<deg>[_c<k>]_s<seed>, e.g. D45_a060_s0")
    if match["a"] is None:
        return Replicate(float(match["d"]), replicate=replicate)
    return Replicate(float(match["d"]), float(match["a"]),
                     None if match["c"] is None else int(match["c"]), int(match["s"]), replicate)


def _count(spec_cfg, position):
    """``specimen.replicates`` of the diameter at ``position`` in ``diameters_mm``."""
    n = spec_cfg["replicates"]
    if isinstance(n, int):
        return n
    if len(n) != len(spec_cfg["diameters_mm"]):
        raise InputError(None, "specimen.replicates",
                         f"{len(n)} counts for {len(spec_cfg['diameters_mm'])} diameters",
                         "give one integer, or one per entry of specimen.diameters_mm")
    return int(n[position])


def _listed(spec_cfg, key, n):
    """The per-replicate list ``specimen.<key>`` (None when not given), checked to hold n."""
    values = spec_cfg[key]
    if values is None or isinstance(values, str):  # a rule: "auto" centres, "distinct" seeds
        return values
    if len(values) < n:
        raise InputError(None, f"specimen.{key}", f"{len(values)} entries for {n} replicates",
                         f"give at least {n} entries, or leave it out")
    return values[:n]


def replicates_of(spec_cfg, pack_seed, position) -> list[Replicate]:
    """The replicates of the diameter at ``position`` in ``specimen.diameters_mm``.

    Parameters
    ----------
    spec_cfg : dict
        The validated ``specimen`` section.
    pack_seed : int
        ``pack.seed``, the seed of the assembly a replicate is cut from when
        ``specimen.replicate_seeds`` does not name one.
    position : int

    Raises
    ------
    InputError
        For a list shorter than the replicates, or an angle outside [0, 180) or finer than
        0.01 degree.
    """
    diameter = float(spec_cfg["diameters_mm"][position])
    n = _count(spec_cfg, position)
    angles = _listed(spec_cfg, "replicate_angles_deg", n)
    centres = _listed(spec_cfg, "replicate_centers_mm", n)
    seeds = _listed(spec_cfg, "replicate_seeds", n)
    if angles is None and centres is None and seeds in (None, DISTINCT_SEEDS):
        angles = [round(k * HALF_TURN_DEG / n, ANGLE_DECIMALS) for k in range(n)]
    if seeds is None:
        seeds = [int(pack_seed)] * n
    elif seeds == DISTINCT_SEEDS:
        seeds = [int(pack_seed) + k for k in range(n)]
    else:
        seeds = [int(seed) for seed in seeds]
    if (n == 1 and centres is None and not (angles[0] if angles is not None else 0.0)
            and seeds[0] == int(pack_seed)):
        return [Replicate(diameter)]
    reps = []
    for k in range(n):
        angle = float(angles[k]) if angles is not None else 0.0
        if not 0.0 <= angle < HALF_TURN_DEG or round(angle, ANGLE_DECIMALS) != angle:
            raise InputError(None, "specimen.replicate_angles_deg", f"{angle:g} degrees",
                             "give angles in [0, 180) to 0.01 degree")
        reps.append(Replicate(diameter, angle, None if centres is None else k, seeds[k], k))
    return reps


def specimen_names(config) -> list[str]:
    """Every specimen name of a validated configuration, diameters in order."""
    spec_cfg = config["specimen"]
    return [specimen_name(rep) for position in range(len(spec_cfg["diameters_mm"]))
            for rep in replicates_of(spec_cfg, config["pack"]["seed"], position)]


def pack_seeds(config) -> list[int]:
    """The pack seeds other than ``pack.seed`` that some replicate is cut from, in order."""
    own = config["pack"]["seed"]
    seeds = []
    for position in range(len(config["specimen"]["diameters_mm"])):
        for rep in replicates_of(config["specimen"], own, position):
            if rep.seed is not None and rep.seed != own and rep.seed not in seeds:
                seeds.append(rep.seed)
    return seeds


def find_replicate(config, name) -> Replicate:
    """The replicate of a validated configuration named ``name``, with its position.

    Raises
    ------
    InputError
        When the configuration makes no specimen of that name.
    """
    spec_cfg = config["specimen"]
    for position in range(len(spec_cfg["diameters_mm"])):
        for rep in replicates_of(spec_cfg, config["pack"]["seed"], position):
            if specimen_name(rep) == name:
                return rep
    raise InputError(None, "specimen name", f"{name!r} is not a specimen of the configuration",
                     f"give one of {', '.join(specimen_names(config))}")


def auto_centers(field_m, diameter_m, spacing_m):
    """Disc centres on a square grid of ``spacing_m`` about the field's centre, inside it.

    Every disc of ``diameter_m`` centred at one of them lies in the field ``[x0, y0, x1, y1]``.
    The field's centre comes first, the others by their distance from it, then
    counter-clockwise from +x.

    Returns
    -------
    list of (float, float)
        The centres (m); empty when the disc does not fit at all.
    """
    x0, y0, x1, y1 = (float(v) for v in field_m)
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    half_x, half_y = (x1 - x0 - diameter_m) / 2, (y1 - y0 - diameter_m) / 2
    if half_x < 0 or half_y < 0:
        return []
    slack = 1e-9 * spacing_m  # a centre on the edge of the allowed box still fits
    nx, ny = int(math.floor(half_x / spacing_m + 1e-9)), int(math.floor(half_y / spacing_m + 1e-9))
    offsets = [(i * spacing_m, j * spacing_m) for i in range(-nx, nx + 1)
               for j in range(-ny, ny + 1)
               if abs(i * spacing_m) <= half_x + slack and abs(j * spacing_m) <= half_y + slack]
    offsets.sort(key=lambda o: (round(math.hypot(*o) / spacing_m, 9),
                                math.atan2(o[1], o[0]) % (2 * math.pi)))
    return [(cx + dx, cy + dy) for dx, dy in offsets]


def replicate_center(spec_cfg, index, field_m, diameter_m, d_max_m):
    """The centre (m) of the replicate with centre index ``index``.

    Parameters
    ----------
    spec_cfg : dict
        The ``specimen`` section: ``replicate_centers_mm`` is a list of [x, y] (mm) or
        ``"auto"`` (:func:`auto_centers`, ``replicate_center_spacing_mm`` apart, default
        ``d_max_m``).
    index : int
    field_m : sequence of 4 float
        The assembly's field [x0, y0, x1, y1] (m).
    diameter_m : float
    d_max_m : float
        The largest grain: centres at least that far apart cut discs that differ by a grain.

    Raises
    ------
    InputError
        When no list of centres is configured, or the index is beyond the centres that fit:
        one line saying how many fit and where.
    """
    centres = spec_cfg["replicate_centers_mm"]
    if centres is None:
        raise InputError(None, "specimen.replicate_centers_mm", "not set",
                         "give a list of [x, y] in mm, or auto")
    if centres != "auto":
        if index >= len(centres):
            raise InputError(None, "specimen.replicate_centers_mm",
                             f"no centre {index} among {len(centres)}",
                             f"give at least {index + 1} centres")
        return (1e-3 * float(centres[index][0]), 1e-3 * float(centres[index][1]))
    spacing = spec_cfg["replicate_center_spacing_mm"]
    spacing_m = 1e-3 * spacing if spacing else float(d_max_m)
    fit = auto_centers(field_m, diameter_m, spacing_m)
    if index < len(fit):
        return fit[index]
    where = ", ".join(f"({x * 1e3:g}, {y * 1e3:g})" for x, y in fit) or "nowhere"
    width, height = (field_m[2] - field_m[0]) * 1e3, (field_m[3] - field_m[1]) * 1e3
    raise InputError(None, "specimen.replicates",
                     f"{len(fit)} discs of D = {diameter_m * 1e3:g} mm fit in the {width:g} x "
                     f"{height:g} mm field at {where} mm, {spacing_m * 1e3:g} mm apart; "
                     f"{index + 1} asked",
                     "ask fewer replicates, a smaller specimen.replicate_center_spacing_mm, "
                     "or vary the angles")
