"""Reading greyscale CT images: TIFF, PNG, PGM (also Pink's 3-D PGM), 2-D or a slice of a stack.

:func:`read_image` returns one 2-D float64 slice and what the file says about itself
(pixel size from its metadata when it carries one, the original dtype, the number of
slices).  Colour images are converted to grey (ITU-R BT.601 luma) with a warning.

Pixel size from metadata
------------------------
- TIFF: ``XResolution``/``YResolution`` with ``ResolutionUnit`` centimetre or inch, or an
  ImageJ description with ``unit=mm|um|micron|cm|m`` (then the resolution is pixels per
  that unit).  72 and 96 pixels per inch are the defaults many programs write without
  meaning them, so they are ignored (with a log line).
- PNG: the ``pHYs`` chunk in pixels per metre (Pillow reports it as ``dpi``); 72 and 96 dpi
  are ignored for the same reason.
- PGM carries no pixel size.

Pink's 3-D PGM
--------------
A ``P5`` header whose size line has three numbers ``w h d``, then ``maxval``, then raw
samples in z, y, x order (one byte each for ``maxval < 256``, else big-endian 16-bit).

Stacks read one slice at a time
-------------------------------
:func:`open_stack` opens a stack for :meth:`Stack.read`, slice by slice (``ctdem segment
--slices``).  A TIFF stack is read lazily: its page table is parsed once, and each slice reads
only its own page (``tifffile.TiffFile.asarray(key=k)``), so a 10 GB scan is never in memory
whole.  Pink's 3-D PGM and multi-frame PNG are read whole (they are small formats); MHD/RAW
and NRRD are not read, nor colour TIFF stacks.
"""

from __future__ import annotations

import contextlib
import logging
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterator

import numpy as np

from ctdem.errors import InputError

__all__ = ["ImageInfo", "Stack", "read_image", "read_stack", "open_stack",
           "ColourImageWarning"]

logger = logging.getLogger(__name__)

_DEFAULT_DPI = (72.0, 96.0)
_UNIT_MM = {"mm": 1.0, "millimeter": 1.0, "millimetre": 1.0, "um": 1e-3, "micron": 1e-3,
            "microns": 1e-3, "\u00b5m": 1e-3, "\u03bcm": 1e-3, "cm": 10.0, "m": 1000.0,
            "nm": 1e-6}
_LUMA = np.array([0.299, 0.587, 0.114])


class ColourImageWarning(UserWarning):
    """A colour image was converted to grey."""


@dataclass
class ImageInfo:
    """What a file says about itself.

    Attributes
    ----------
    path : str
        The file.
    dtype : str
        The stored sample type (``"uint8"``, ``"uint16"``, ``"float32"``, ...).
    n_slices : int
        1 for a 2-D image, else the number of slices of the stack (axis 0).
    slice : int
        The slice returned, -1 for a 2-D image.
    pixel_size_mm : float or None
        Pixel size from the file's metadata, ``None`` when it has none.
    was_colour : bool
        True when the file held colour and was converted to grey.
    """

    path: str
    dtype: str
    n_slices: int
    slice: int
    pixel_size_mm: float | None
    was_colour: bool = False


def read_image(path, slice_index: int | None = None) -> tuple[np.ndarray, ImageInfo]:
    """Read one 2-D greyscale slice.

    Parameters
    ----------
    path : path-like
        A TIFF (8/16/32-bit integer or float, single page or stack), PNG, PGM/PNM
        (``P2``/``P5``, 8 or 16-bit, Pink's 3-D variant) or any other format Pillow reads.
    slice_index : int, optional
        Index along the first axis of a 3-D stack.  Required for a stack; for a 2-D image
        only ``None`` or 0 are accepted.

    Returns
    -------
    image : (M, N) ndarray of float64
        The grey values in the file's own scale.
    info : ImageInfo
        Metadata, including the pixel size when the file carries one.

    Raises
    ------
    InputError
        If the file is missing, not an image, empty, 3-D without a valid slice index, or
        holds NaN or infinite values.

    Examples
    --------
    >>> import tempfile, pathlib, numpy as np
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "a.pgm"
    >>> _ = p.write_bytes(b"P5\\n3 2\\n255\\n" + bytes(range(6)))
    >>> image, info = read_image(p)
    >>> image.shape, info.dtype, info.pixel_size_mm
    ((2, 3), 'uint8', None)
    """
    stack, info = read_stack(path)
    if stack.ndim == 2:
        if slice_index not in (None, 0, -1):
            raise InputError(path, "slice", f"the image is 2-D and has no slice {slice_index}",
                             "leave the slice index out for a 2-D image")
        image = stack
    else:
        n = stack.shape[0]
        if slice_index is None:
            raise InputError(path, "slice", f"a 3-D stack of {n} slices needs a slice index",
                             f"give --slice K with 0 <= K < {n}")
        if not 0 <= int(slice_index) < n:
            raise InputError(path, "slice", f"slice {slice_index} is out of range",
                             f"give 0 <= K < {n}")
        info.slice = int(slice_index)
        image = stack[int(slice_index)]
    return _checked(image, path), info


def read_stack(path) -> tuple[np.ndarray, ImageInfo]:
    """Read a whole file: a 2-D image ``(M, N)`` or a stack ``(K, M, N)``, grey.

    Parameters
    ----------
    path : path-like
        See :func:`read_image`.

    Returns
    -------
    array : ndarray
        2-D or 3-D, in the stored dtype (colour already converted to float64 grey).
    info : ImageInfo
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(path, None, "image file not found", "check the path")
    with open(path, "rb") as handle:
        head = handle.read(8)
    if head[:2] in (b"P2", b"P5"):
        array, size_mm = _read_pgm(path), None
        colour = False
    elif head[:4] in _TIFF_MAGIC:
        array, size_mm, colour = _read_tiff(path)
    else:
        array, size_mm, colour = _read_pillow(path)
    dtype = str(array.dtype) if not colour else "colour"
    if colour:
        warnings.warn(f"{path}: colour image converted to grey (luma 0.299 R + 0.587 G + "
                      "0.114 B)", ColourImageWarning, stacklevel=3)
        logger.warning("%s: colour image converted to grey", path)
    if array.ndim not in (2, 3):
        raise InputError(path, None, f"expected a 2-D image or a 3-D stack, got shape "
                         f"{array.shape}", "give a greyscale slice or a stack of slices")
    if array.ndim == 3 and array.shape[0] == 1:
        array = array[0]
    n_slices = 1 if array.ndim == 2 else array.shape[0]
    info = ImageInfo(path=str(path), dtype=dtype, n_slices=n_slices, slice=-1,
                     pixel_size_mm=size_mm, was_colour=colour)
    return array, info


@dataclass
class Stack:
    """A 3-D stack opened by :func:`open_stack`: its size, and one slice at a time.

    Attributes
    ----------
    path : str
    n_slices : int
        Slices along axis 0 (at least 2).
    shape : tuple of int
        ``(M, N)`` of one slice.
    dtype : str
        The stored sample type.
    pixel_size_mm : float or None
        From the file's metadata.
    """

    path: str
    n_slices: int
    shape: tuple
    dtype: str
    pixel_size_mm: float | None
    _page: Callable[[int], np.ndarray]

    def read(self, slice_index: int) -> tuple[np.ndarray, ImageInfo]:
        """Slice ``slice_index`` (``0 <= K < n_slices``) as :func:`read_image` returns it,
        reading only that slice from the file."""
        k = int(slice_index)
        if not 0 <= k < self.n_slices:
            raise InputError(self.path, "slice", f"slice {k} is out of range",
                             f"give 0 <= K < {self.n_slices}")
        info = ImageInfo(path=self.path, dtype=self.dtype, n_slices=self.n_slices, slice=k,
                         pixel_size_mm=self.pixel_size_mm, was_colour=self.dtype == "colour")
        return _checked(self._page(k), self.path), info


@contextlib.contextmanager
def open_stack(path) -> Iterator[Stack]:
    """Open a 3-D stack to read it slice by slice (see the module notes).

    Parameters
    ----------
    path : path-like
        A TIFF stack (read lazily), or a Pink 3-D PGM or multi-frame image (read whole).

    Yields
    ------
    Stack

    Raises
    ------
    InputError
        If the file is missing, unreadable, holds a single 2-D image or is a colour TIFF.

    Examples
    --------
    >>> import tempfile, pathlib, numpy as np, tifffile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "s.tif"
    >>> tifffile.imwrite(p, np.arange(150, dtype=np.uint8).reshape(5, 5, 6))
    >>> with open_stack(p) as stack:
    ...     image, info = stack.read(2)
    >>> stack.n_slices, float(image[0, 0]), info.slice
    (5, 60.0, 2)
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(path, None, "image file not found", "check the path")
    with open(path, "rb") as handle:
        head = handle.read(4)
    if head not in _TIFF_MAGIC:
        array, info = read_stack(path)
        _refuse_2d(path, array.shape)
        yield Stack(str(path), array.shape[0], array.shape[1:], info.dtype, info.pixel_size_mm,
                    array.__getitem__)
        return
    import tifffile

    try:
        tif = tifffile.TiffFile(path)
    except Exception as exc:  # tifffile raises many kinds on corrupt files
        raise InputError(path, None, f"not a readable TIFF ({exc.__class__.__name__}: {exc})",
                         "give an 8/16-bit or float greyscale TIFF stack") from None
    with tif:
        series, page = tif.series[0], tif.pages[0]
        if int(getattr(page, "photometric", 0) or 0) == 2 or page.samplesperpixel > 1:
            raise InputError(path, None, f"is a colour TIFF stack ({page.samplesperpixel} "
                             "samples per pixel)", "save the stack as greyscale, one sample "
                             "per pixel (tifffile: photometric='minisblack')")
        _refuse_2d(path, series.shape)
        yield Stack(str(path), series.shape[0], tuple(series.shape[1:]), str(series.dtype),
                    _tiff_pixel_size_mm(tif, page, path), lambda k: tif.asarray(key=k, series=0))


_TIFF_MAGIC = (b"II*\x00", b"MM\x00*", b"II+\x00", b"MM\x00+")


def _refuse_2d(path, shape):
    if len(shape) != 3 or shape[0] < 2:
        raise InputError(path, "--slices", f"is not a stack of slices (shape {tuple(shape)})",
                         "give a 3-D TIFF stack with --slices, or leave --slices out")


def _checked(image, path) -> np.ndarray:
    """``image`` as float64, refused when empty or not finite."""
    image = np.asarray(image, dtype=np.float64)
    if image.size == 0 or min(image.shape) == 0:
        raise InputError(path, None, f"the image is empty (shape {image.shape})",
                         "give a non-empty greyscale image")
    bad = ~np.isfinite(image)
    if bad.any():
        raise InputError(path, None, f"{int(bad.sum())} pixels are NaN or infinite",
                         "replace them (e.g. by the specimen's mean) or crop them away")
    return image


# --- PGM --------------------------------------------------------------------------------

def _read_pgm(path) -> np.ndarray:
    data = Path(path).read_bytes()
    magic = data[:2]
    tokens = _pgm_tokens(data, 2, limit=5)
    numbers = []
    for token, _, _ in tokens:
        try:
            numbers.append(int(token))
        except ValueError:
            break
    # Pink 3-D: "w h d" on one line, then maxval; standard: w h maxval (any line breaks).
    # The 3-D reading is taken when the size line holds three numbers and the byte count fits.
    depth = 1
    if len(numbers) >= 4 and tokens[0][1] == tokens[2][1] and tokens[3][1] != tokens[2][1]:
        width, height, depth, maxval = numbers[:4]
        pos = tokens[3][2] + 1
        itemsize = 1 if maxval < 256 else 2
        if magic == b"P5" and len(data) - pos != width * height * depth * itemsize:
            depth = 1
    if depth == 1:
        if len(numbers) < 3:
            raise InputError(path, "header", "truncated PGM header", "give a valid PGM file")
        width, height, maxval = numbers[:3]
        pos = tokens[2][2] + 1
    if min(width, height, depth) < 0 or not 0 < maxval < 65536:
        raise InputError(path, "header", f"bad PGM size {width}x{height}x{depth} or maxval "
                         f"{maxval}", "give a valid PGM file")
    count = width * height * depth
    out_dtype = np.uint8 if maxval < 256 else np.uint16
    if magic == b"P2":
        values = np.array(data[pos:].split(), dtype=np.int64)
        if values.size < count:
            raise InputError(path, "pixels", f"{values.size} samples, expected {count}",
                             "the file is truncated")
        array = values[:count].astype(out_dtype)
    else:
        dtype = np.dtype(np.uint8) if maxval < 256 else np.dtype(">u2")
        needed = count * dtype.itemsize
        if len(data) - pos < needed:
            raise InputError(path, "pixels", f"{len(data) - pos} bytes of pixels, expected "
                             f"{needed}", "the file is truncated")
        array = np.frombuffer(data, dtype=dtype, count=count, offset=pos).astype(out_dtype)
    shape = (height, width) if depth == 1 else (depth, height, width)
    return array.reshape(shape)


def _pgm_tokens(data: bytes, pos: int, limit: int):
    """Header tokens after the magic as (token, line number, end offset), comments skipped."""
    tokens = []
    line = 0
    n = len(data)
    while pos < n and len(tokens) < limit:
        c = data[pos:pos + 1]
        if c == b"#":
            end = data.find(b"\n", pos)
            pos = n if end < 0 else end
        elif c == b"\n":
            line += 1
            pos += 1
        elif c.isspace():
            pos += 1
        else:
            start = pos
            while pos < n and not data[pos:pos + 1].isspace() and data[pos:pos + 1] != b"#":
                pos += 1
            tokens.append((data[start:pos], line, pos))
            if not data[start:pos].isdigit():
                break
    return tokens


# --- TIFF -------------------------------------------------------------------------------

def _read_tiff(path):
    import tifffile

    try:
        with tifffile.TiffFile(path) as tif:
            series = tif.series[0]
            array = series.asarray()
            page = tif.pages[0]
            photometric = getattr(page, "photometric", None)
            is_rgb = photometric is not None and int(photometric) == 2  # RGB
            size_mm = _tiff_pixel_size_mm(tif, page, path)
    except InputError:
        raise
    except Exception as exc:  # tifffile raises many kinds on corrupt files
        raise InputError(path, None, f"not a readable TIFF ({exc.__class__.__name__}: {exc})",
                         "give an 8/16-bit or float greyscale TIFF") from None
    colour = False
    if is_rgb or (array.ndim >= 3 and array.shape[-1] in (3, 4) and page.samplesperpixel > 1):
        array = _to_grey(array)
        colour = True
    return array, size_mm, colour


def _tiff_pixel_size_mm(tif, page, path):
    tags = page.tags
    imagej = getattr(tif, "imagej_metadata", None) or {}
    unit = None
    if imagej.get("unit"):
        unit = str(imagej["unit"]).strip().lower()
    if "XResolution" not in tags:
        return None
    num, den = tags["XResolution"].value
    if not num or not den:
        return None
    per_unit = num / den  # pixels per unit
    if unit is not None:
        if unit not in _UNIT_MM:
            logger.info("%s: ImageJ unit %r not understood; pixel size not read", path, unit)
            return None
        return _UNIT_MM[unit] / per_unit
    res_unit = int(tags["ResolutionUnit"].value) if "ResolutionUnit" in tags else 2
    if res_unit == 3:  # centimetre
        return 10.0 / per_unit
    if res_unit == 2:  # inch
        if any(abs(per_unit - d) < 1e-6 for d in _DEFAULT_DPI):
            logger.info("%s: resolution %g dpi looks like a software default; ignored",
                        path, per_unit)
            return None
        return 25.4 / per_unit
    return None


# --- Pillow (PNG and the rest) ----------------------------------------------------------

def _read_pillow(path):
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(path) as im:
            im.load()
            mode = im.mode
            dpi = im.info.get("dpi")
            n_frames = getattr(im, "n_frames", 1)
            if mode in ("RGB", "RGBA", "P", "CMYK", "YCbCr", "LA", "PA", "HSV", "LAB"):
                if mode in ("LA",):
                    array, colour = np.asarray(im.getchannel(0)), False
                else:
                    array, colour = _to_grey(np.asarray(im.convert("RGB"))), True
                    if mode == "P" and _palette_is_grey(im):
                        colour = False
            elif mode in ("I;16", "I;16B", "I;16L"):
                array, colour = np.asarray(im).astype(np.uint16), False
            else:
                array, colour = np.asarray(im), False
            if n_frames > 1:
                frames = []
                for k in range(n_frames):
                    im.seek(k)
                    frames.append(np.asarray(im.convert("F") if colour else im))
                array = np.stack(frames)
    except (UnidentifiedImageError, OSError, SyntaxError, ValueError) as exc:
        raise InputError(path, None, f"not a readable image ({exc.__class__.__name__})",
                         "give a TIFF, PNG or PGM greyscale image") from None
    size_mm = None
    if dpi:
        value = float(dpi[0])
        if value > 0 and not any(abs(value - d) < 0.01 for d in _DEFAULT_DPI):
            size_mm = 25.4 / value
    return array, size_mm, colour


def _palette_is_grey(im) -> bool:
    rgb = np.asarray(im.convert("RGB"))
    return bool(np.all(rgb[..., 0] == rgb[..., 1]) and np.all(rgb[..., 1] == rgb[..., 2]))


def _to_grey(array) -> np.ndarray:
    array = np.asarray(array, dtype=np.float64)
    return array[..., :3] @ _LUMA

