"""Synthetic CT slices of concrete with a known truth, to measure the segmentation.

A phantom is drawn on a grid ``supersample`` times finer than its pixels and averaged down,
so phase boundaries have true partial-volume grey values.  It holds:

- irregular angular aggregates (random star-shaped polygons, 6-11 vertices) of equivalent
  diameter 2-14 mm, sizes drawn from a power law (many fine, the area in the coarse), placed
  without overlap; some touch (truth: one label each);
- bright sand grains of 0.3-1.8 mm (truth: matrix; the size filter must send them there);
- round macro-voids of 1.3-6 mm (truth: void) and micro-pores of 0.2-0.8 mm (truth: matrix);
- a textured matrix, then a Gaussian blur (the scanner's point spread), a brightness bias
  (radial cupping or a planar trend), ring artefacts about the rotation centre and Gaussian
  noise.

``disc=True`` makes a cylinder's slice: a disc of material with air around it (truth 255).

``aggregates="textured"`` makes the slice that defeats grey-level thresholds, as many real
scans do: the aggregates have the paste's mean grey level and differ from it in texture
only, with a thin dark rim around each grain.  The paste keeps its smooth +-0.02 field; each
grain gets a fine-grained field instead (white noise blurred with a sigma of ``texture_px``
pixels, scaled so that its pixel averages have a standard deviation of
``texture_amplitude``, 0.15 by default, before the scanner's blur), and the paste within
``rim_mm`` (0.2 mm) of a grain is set to the rim's grey level 0.30 (the porous interfacial
zone, or a debonding gap; truth: matrix).  Sand grains (truth: matrix) take the paste's grey
level and texture: at this contrast they are part of the mortar.  The histogram of the solid
then has one peak.  The scanner's blur, bias, rings and noise follow as for the bright
variant.

The truth is stored like ``phases.h5`` (``/phase``, ``/aggregate_label``) so that the same
reader and IoU code serve both.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from ctdem.codes import PHASE_AGGREGATE, PHASE_MATRIX, PHASE_OUTSIDE, PHASE_VOID
from ctdem.errors import InputError

__all__ = ["Phantom", "make_phantom", "write_phantom", "GREY", "AGGREGATE_KINDS"]

logger = logging.getLogger(__name__)

GREY = {"air": 0.08, "matrix": 0.50, "aggregate": 0.80, "sand": 0.80, "rim": 0.30}

AGGREGATE_KINDS = ("bright", "textured")
"""The phantom's aggregates: brighter than the paste, or of its grey level with a texture."""

# material codes of the fine drawing grid (the truth maps them to the PHASE_* codes: sand and
# micro-pores are matrix)
_CODE_MATRIX = 1
_CODE_AGGREGATE = 2
_CODE_SAND = 3
_CODE_MACRO_VOID = 4
_CODE_PORE = 5
_CODE_OUTSIDE = 255


@dataclass
class Phantom:
    """A synthetic slice and its truth.

    Attributes
    ----------
    image : (M, N) ndarray of float32
        Grey values, about 0 (air) to 1.
    phase : (M, N) ndarray of uint8
        Truth: 0 void, 1 matrix, 2 aggregate, 255 outside.
    aggregate_label : (M, N) ndarray of int32
        Truth grain labels, 1..N.
    pixel_size_mm : float
    n_aggregates : int
    parameters : dict
    """

    image: np.ndarray
    phase: np.ndarray
    aggregate_label: np.ndarray
    pixel_size_mm: float
    n_aggregates: int
    parameters: dict


def _polygon(rng, radius, n_min=6, n_max=11):
    """Vertices (k, 2) of a random angular star-shaped polygon of mean radius ``radius``."""
    n = int(rng.integers(n_min, n_max + 1))
    angles = np.sort(rng.uniform(0, 2 * np.pi, n))
    angles += np.linspace(0, 2 * np.pi, n, endpoint=False) - angles  # spread them ...
    angles += rng.uniform(-0.35, 0.35, n) * (2 * np.pi / n)           # ... with jitter
    radii = radius * rng.uniform(0.7, 1.25, n)
    aspect = rng.uniform(1.0, 1.8)
    tilt = rng.uniform(0, np.pi)
    x = radii * np.cos(angles) * aspect ** 0.5
    y = radii * np.sin(angles) / aspect ** 0.5
    c, s = np.cos(tilt), np.sin(tilt)
    return np.stack([c * x - s * y, s * x + c * y], axis=1)


def _disc(radius_px):
    return cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * radius_px + 1, 2 * radius_px + 1))


def _fill(shape, vertices, value, target):
    pts = np.round(vertices * 16).astype(np.int32)  # 4 fractional bits
    cv2.fillPoly(target, [pts], value, lineType=cv2.LINE_8, shift=4)


def make_phantom(size_mm=(60.0, 60.0), pixel_size_mm=0.1, seed=0, aggregate_fraction=0.38,
                 sand_fraction=0.08, void_fraction=0.03, pore_fraction=0.01,
                 blur_px=0.8, noise=0.035, bias=0.12, bias_kind="radial", rings=0.03,
                 disc=False, supersample=3, dmin_mm=2.0, dmax_mm=14.0,
                 grading_exponent=2.5, aggregates="bright", texture_amplitude=0.15,
                 texture_px=1.0, rim_mm=0.2) -> Phantom:
    """Draw a phantom slice.

    Parameters
    ----------
    size_mm : (height, width) in mm
    pixel_size_mm : float
    seed : int
    aggregate_fraction, sand_fraction, void_fraction, pore_fraction : float
        Target area fractions of the specimen (reached as far as random placement allows).
    blur_px : float
        Gaussian point-spread sigma in pixels.
    noise : float
        Gaussian noise sigma (grey values: air 0.08, matrix 0.5, aggregate 0.8).
    bias : float
        Amplitude of the brightness trend (radial: centre darker by this fraction;
        planar: the difference across the slice).
    bias_kind : {"radial", "planar"}
    rings : float
        Amplitude of the ring artefacts.
    disc : bool
        A cylinder's slice: a disc of material (diameter 0.92 of the smaller side) in air.
    supersample : int
        Drawing grid refinement per pixel (odd).
    dmin_mm, dmax_mm : float
        Aggregate equivalent diameter range.
    grading_exponent : float
        Number density of aggregate diameters ~ d^-grading_exponent (2.5: many fine grains,
        most of the area in the coarse ones, as a Fuller grading gives).
    aggregates : {"bright", "textured"}
        Aggregates brighter than the paste, or of its mean grey level with a fine texture and
        dark rims (the module notes say how it is built).
    texture_amplitude : float
        Standard deviation of the grains' texture on the pixel grid (``textured``).
    texture_px : float
        Correlation length (Gaussian sigma) of the grains' texture in pixels (``textured``).
    rim_mm : float
        Width of the dark rim around each grain (``textured``).

    Returns
    -------
    Phantom
    """
    if aggregates not in AGGREGATE_KINDS:
        raise InputError(None, "aggregates", f"unknown kind {aggregates!r}",
                         f"use one of {', '.join(AGGREGATE_KINDS)}")
    if not pixel_size_mm > 0:
        raise InputError(None, "pixel_size_mm", f"must be positive, got {pixel_size_mm}",
                         "give --pixel-size-mm P")
    rng = np.random.default_rng(seed)
    rows = int(round(size_mm[0] / pixel_size_mm))
    cols = int(round(size_mm[1] / pixel_size_mm))
    if min(rows, cols) < 16:
        raise InputError(None, "size_mm", f"{rows} x {cols} px is too small", "give a larger size")
    s = int(supersample) | 1
    canvas = _Canvas((rows * s, cols * s), s / pixel_size_mm, disc)
    n_agg = _place_aggregates(canvas, rng, aggregate_fraction, dmin_mm, dmax_mm,
                              grading_exponent)
    _place_inclusions(canvas, rng, void_fraction, sand_fraction, pore_fraction)
    grey = _grey_values(canvas, rng, n_agg, s)
    if aggregates == "textured":
        grey = _textured(canvas, grey, rng, s, texture_amplitude, texture_px,
                         rim_mm * canvas.fine)
    image = _scan(grey.reshape(rows, s, cols, s).mean(axis=(1, 3)), rng, blur_px, bias,
                  bias_kind, rings, noise)
    phase, truth_label = _truth(canvas, s, n_agg)
    params = dict(size_mm=list(size_mm), pixel_size_mm=pixel_size_mm, seed=seed,
                  aggregate_fraction=aggregate_fraction, sand_fraction=sand_fraction,
                  void_fraction=void_fraction, pore_fraction=pore_fraction, blur_px=blur_px,
                  noise=noise, bias=bias, bias_kind=bias_kind, rings=rings, disc=disc,
                  supersample=s, dmin_mm=dmin_mm, dmax_mm=dmax_mm,
                  grading_exponent=grading_exponent, aggregates=aggregates)
    if aggregates == "textured":
        params.update(texture_amplitude=texture_amplitude, texture_px=texture_px, rim_mm=rim_mm)
    n_truth = int(truth_label.max())
    inside = max(int((phase != PHASE_OUTSIDE).sum()), 1)
    logger.info("phantom %d x %d px: %d aggregates; fractions of the specimen: void %.3f, "
                "aggregate %.3f", rows, cols, n_truth, (phase == PHASE_VOID).sum() / inside,
                (phase == PHASE_AGGREGATE).sum() / inside)
    return Phantom(image=image.astype(np.float32), phase=phase, aggregate_label=truth_label,
                   pixel_size_mm=float(pixel_size_mm), n_aggregates=n_truth,
                   parameters=params)


class _Canvas:
    """The fine drawing grid: material codes (``_CODE_*``), grain labels, and where objects
    may still go.

    Attributes
    ----------
    code : (H, W) uint8 ndarray
        Material of each fine pixel, ``_CODE_MATRIX`` to start with.
    label : (H, W) int32 ndarray
        Aggregate label, 0 elsewhere.
    fine : float
        Fine pixels per mm.
    area_mm2 : float
        The specimen's area.
    """

    def __init__(self, shape, fine, disc):
        self.shape = shape
        self.fine = fine
        self.code = np.full(shape, _CODE_MATRIX, np.uint8)
        self.label = np.zeros(shape, np.int32)
        self.occupied = np.zeros(shape, np.uint8)  # anything placed, for the no-overlap test
        self.specimen = np.ones(shape, bool)
        if disc:
            rr, cc = np.ogrid[0:shape[0], 0:shape[1]]
            radius = 0.46 * min(shape)
            self.specimen = (rr - shape[0] / 2) ** 2 + (cc - shape[1] / 2) ** 2 <= radius ** 2
            self.code[~self.specimen] = _CODE_OUTSIDE
        self.area_mm2 = self.specimen.sum() / fine ** 2
        self.margin = int(np.ceil(0.5 * fine)) + 1  # the largest gap used, in fine pixels
        self.blocked = {}  # gap (fine px) -> pixels where a new object's interior may not go

    def blocked_by(self, gap):
        """Where a new object's interior may not go to keep ``gap`` fine pixels clear."""
        if gap not in self.blocked:
            taken = ((self.occupied > 0) | ~self.specimen).astype(np.uint8)
            self.blocked[gap] = (cv2.dilate(taken, _disc(gap)) if gap else taken) > 0
        return self.blocked[gap]

    def place(self, rng, diameter_mm, gap_mm, draw_code, lab=0, polygon=True, tries=60):
        """Draw one object of ``diameter_mm`` at a random free place; False when none was found.

        A random angular polygon (or, ``polygon`` False, a round ellipse) of that equivalent
        diameter, at least ``gap_mm`` from every object placed before, in ``tries`` attempts.
        """
        shape, fine, margin = self.shape, self.fine, self.margin
        for _ in range(tries):
            r_fine = 0.5 * diameter_mm * fine
            if polygon:
                verts = _polygon(rng, r_fine)
                # polygon area to equivalent diameter: rescale to the wanted size
                area = 0.5 * abs(np.dot(verts[:, 0], np.roll(verts[:, 1], 1))
                                 - np.dot(verts[:, 1], np.roll(verts[:, 0], 1)))
                verts *= np.sqrt(np.pi * r_fine ** 2 / area)
            else:
                t = np.linspace(0, 2 * np.pi, 48, endpoint=False)
                e = rng.uniform(1.0, 1.25)
                verts = np.stack([r_fine * e ** 0.5 * np.cos(t), r_fine / e ** 0.5 * np.sin(t)], 1)
            ext = np.abs(verts).max(axis=0)
            cy = rng.uniform(ext[1], shape[0] - ext[1]) if shape[0] > 2 * ext[1] else None
            cx = rng.uniform(ext[0], shape[1] - ext[0]) if shape[1] > 2 * ext[0] else None
            if cy is None or cx is None:
                return False
            verts_abs = verts + [cx, cy]
            r0, r1 = int(cy - ext[1]) - 2, int(cy + ext[1]) + 3
            c0, c1 = int(cx - ext[0]) - 2, int(cx + ext[0]) + 3
            gap = int(np.ceil(gap_mm * fine))
            box = (slice(max(r0 - margin, 0), r1 + margin), slice(max(c0 - margin, 0), c1 + margin))
            local = np.zeros((box[0].stop - box[0].start, box[1].stop - box[1].start), np.uint8)
            _fill(local.shape, verts_abs - [box[1].start, box[0].start], 1, local)
            if local.shape != self.occupied[box].shape:
                continue
            if self.blocked_by(gap)[box][local > 0].any():
                continue
            for g, mask in self.blocked.items():  # keep every gap's no-go map up to date
                mask[box] |= (cv2.dilate(local, _disc(g)) if g else local) > 0
            inside = local > 0
            self.occupied[box][inside] = 1
            self.code[box][inside] = draw_code
            if lab:
                self.label[box][inside] = lab
            return True
        return False


def _place_aggregates(canvas, rng, aggregate_fraction, dmin_mm, dmax_mm, grading_exponent):
    """Aggregates of a Fuller-like grading, largest first, up to their area fraction.

    Returns the number placed (labels 1..n)."""
    n_agg = 0
    placed_area = 0.0
    target = aggregate_fraction * canvas.area_mm2
    candidates = []
    a = 1.0 - grading_exponent  # number density of diameters ~ d^-grading_exponent
    while sum(np.pi / 4 * d ** 2 for d in candidates) < 1.3 * target:
        u = rng.uniform()
        candidates.append((dmin_mm ** a + u * (dmax_mm ** a - dmin_mm ** a)) ** (1.0 / a))
    for d in sorted(candidates, reverse=True):
        if placed_area >= target:
            break
        gap = 0.0 if rng.uniform() < 0.3 else 0.4  # about a third may touch a neighbour
        if canvas.place(rng, d, gap, _CODE_AGGREGATE, lab=n_agg + 1):
            n_agg += 1
            placed_area += np.pi / 4 * d ** 2
    return n_agg


def _place_inclusions(canvas, rng, void_fraction, sand_fraction, pore_fraction):
    """Macro-voids, sand grains and micro-pores in the matrix, kept apart from the grains."""
    for fraction, lo, hi, draw_code, polygon, gap in (
            (void_fraction, 1.3, 6.0, _CODE_MACRO_VOID, False, 0.5),
            (sand_fraction, 0.3, 1.8, _CODE_SAND, True, 0.5),
            (pore_fraction, 0.2, 0.8, _CODE_PORE, False, 0.4)):
        target = fraction * canvas.area_mm2
        placed = 0.0
        misses = 0
        while placed < target and misses < 200:
            d = rng.uniform(lo, hi)
            if canvas.place(rng, d, gap, draw_code, polygon=polygon, tries=20):
                placed += np.pi / 4 * d ** 2
            else:
                misses += 1


def _grey_values(canvas, rng, n_agg, s):
    """Grey values on the fine grid: the phases' levels, the matrix texture, grain scatter."""
    code, label = canvas.code, canvas.label
    grey = np.full(code.shape, GREY["matrix"], np.float32)
    grey[code == _CODE_AGGREGATE] = GREY["aggregate"]
    grey[code == _CODE_SAND] = GREY["sand"]
    grey[(code == _CODE_MACRO_VOID) | (code == _CODE_PORE) | (code == _CODE_OUTSIDE)] = \
        GREY["air"]
    # matrix texture: smooth random field of +-0.02
    texture = cv2.GaussianBlur(rng.normal(0, 1, code.shape).astype(np.float32), (0, 0), 2.0 * s)
    texture *= 0.02 / max(float(texture.std()), 1e-9)
    matrix = code == _CODE_MATRIX
    grey[matrix] += texture[matrix]
    # per-grain brightness scatter of aggregates: +-0.02
    scatter = rng.normal(0, 0.02, n_agg + 1).astype(np.float32)
    scatter[0] = 0
    grey += scatter[label]
    return grey


def _textured(canvas, grey, rng, s, amplitude, texture_px, rim_fine):
    """The textured variant: grains at the paste's mean with a fine texture, dark rims; sand
    like the paste."""
    code = canvas.code
    grain = code == _CODE_AGGREGATE
    sand = code == _CODE_SAND
    paste = cv2.GaussianBlur(rng.normal(0, 1, code.shape).astype(np.float32), (0, 0), 2.0 * s)
    grey[sand] = GREY["matrix"] + paste[sand] * (0.02 / max(float(paste.std()), 1e-9))
    texture = cv2.GaussianBlur(rng.normal(0, 1, code.shape).astype(np.float32), (0, 0),
                               max(texture_px * s, 0.5))
    rows, cols = code.shape[0] // s, code.shape[1] // s
    on_pixels = texture.reshape(rows, s, cols, s).mean(axis=(1, 3))  # what the pixels see
    texture *= amplitude / max(float(on_pixels.std()), 1e-9)
    grey[grain] = GREY["matrix"] + texture[grain]
    rim_px = max(int(round(rim_fine)), 1)
    near = cv2.dilate(grain.astype(np.uint8), _disc(rim_px)) > 0
    grey[near & (code == _CODE_MATRIX)] = GREY["rim"]
    return grey


def _scan(image, rng, blur_px, bias, bias_kind, rings, noise):
    """What the scanner adds to the pixels' grey values: blur, bias, rings and noise."""
    rows, cols = image.shape
    if blur_px > 0:
        image = cv2.GaussianBlur(image, (0, 0), blur_px)
    rr, cc = np.mgrid[0:rows, 0:cols].astype(np.float32)
    centre = (rows * rng.uniform(0.4, 0.6), cols * rng.uniform(0.4, 0.6))
    radius = np.hypot(rr - centre[0], cc - centre[1])
    rmax = float(radius.max())
    if bias_kind == "radial":
        factor = 1.0 - bias * (1.0 - (radius / rmax) ** 2)  # cupping: the centre is darker
    else:
        angle = rng.uniform(0, 2 * np.pi)
        ramp = ((cc - cols / 2) * np.cos(angle) + (rr - rows / 2) * np.sin(angle)) / max(rows, cols)
        factor = 1.0 + bias * ramp
    image = image * factor.astype(np.float32)
    if rings > 0:
        for r_ring in rng.uniform(0.05, 1.0, 12) * rmax:
            image += np.float32(rings * rng.choice([-1.0, 1.0])) * np.exp(
                -0.5 * ((radius - r_ring) / 0.7) ** 2).astype(np.float32)
    image += rng.normal(0, noise, image.shape).astype(np.float32)
    return image


def _truth(canvas, s, n_agg):
    """The truth phase map (``PHASE_*``) and grain labels renumbered 1..N of what is left,
    from the fine pixel at each pixel's centre."""
    c = s // 2
    fine_code = canvas.code[c::s, c::s]
    phase = np.full(fine_code.shape, PHASE_MATRIX, np.uint8)
    phase[fine_code == _CODE_AGGREGATE] = PHASE_AGGREGATE
    phase[fine_code == _CODE_MACRO_VOID] = PHASE_VOID
    phase[fine_code == _CODE_OUTSIDE] = PHASE_OUTSIDE
    truth_label = canvas.label[c::s, c::s].copy()
    present = np.unique(truth_label[truth_label > 0])
    lookup = np.zeros(n_agg + 1, np.int32)
    lookup[present] = np.arange(1, present.size + 1)
    return phase, lookup[truth_label]


def write_phantom(phantom: Phantom, image_path, truth_path, dtype: str = "uint16") -> None:
    """Write the image (TIFF with its pixel size in the resolution tags, or PNG/PGM) and the truth.

    Parameters
    ----------
    phantom : Phantom
    image_path : path-like
        ``.tif``/``.tiff`` (uint8, uint16 or float32; resolution in pixels per cm),
        ``.png`` or ``.pgm`` (uint8 or uint16).
    truth_path : path-like
        HDF5 with ``/phase``, ``/aggregate_label`` and ``pixel_size_m``, like phases.h5.
    dtype : {"uint8", "uint16", "float32"}
    """
    from ctdem.formats.hdf5 import atomic_path, write_h5

    image_path = Path(image_path)
    suffix = image_path.suffix.lower()
    data = np.clip(phantom.image, 0.0, 1.0)
    if dtype == "uint8":
        out = np.rint(data * 255).astype(np.uint8)
    elif dtype == "uint16":
        out = np.rint(data * 65535).astype(np.uint16)
    elif dtype == "float32":
        out = phantom.image.astype(np.float32)
    else:
        raise InputError(None, "dtype", f"unknown dtype {dtype!r}", "use uint8, uint16 or float32")
    with atomic_path(image_path) as tmp:
        if suffix in (".tif", ".tiff"):
            import tifffile

            per_cm = 10.0 / phantom.pixel_size_mm
            tifffile.imwrite(tmp, out, resolution=(per_cm, per_cm), resolutionunit="CENTIMETER")
        elif suffix == ".pgm":
            if out.dtype == np.float32:
                raise InputError(image_path, "dtype", "PGM holds integers only",
                                 "use uint8 or uint16, or a .tif")
            maxval = 255 if out.dtype == np.uint8 else 65535
            header = f"P5\n{out.shape[1]} {out.shape[0]}\n{maxval}\n".encode()
            body = out.astype(">u2").tobytes() if maxval > 255 else out.tobytes()
            tmp.write_bytes(header + body)
        elif suffix == ".png":
            if out.dtype == np.float32:
                raise InputError(image_path, "dtype", "PNG holds integers only",
                                 "use uint8 or uint16, or a .tif")
            if not cv2.imwrite(str(tmp), out):
                raise InputError(image_path, None, "could not write the PNG", "check the path")
        else:
            raise InputError(image_path, None, f"unknown image format {suffix!r}",
                             "use .tif, .png or .pgm")
    write_h5(truth_path,
             {"phase": (phantom.phase, "label"),
              "aggregate_label": (phantom.aggregate_label, "label")},
             attrs={"pixel_size_m": phantom.pixel_size_mm * 1e-3,
                    "n_aggregates": phantom.n_aggregates,
                    "source_image": str(image_path)},
             parameters=phantom.parameters)
