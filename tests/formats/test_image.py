"""ctdem.formats.image: 8/16-bit and float TIFF, PNG, PGM (also Pink 3-D), stacks, colour, pixel size."""

import warnings

import cv2
import numpy as np
import pytest
import tifffile

from ctdem.errors import InputError
from ctdem.formats.image import ColourImageWarning, read_image, read_stack
from shared_data import shared_file

RNG = np.random.default_rng(5)


def _pgm(path, array, pink3d=False, ascii_=False):
    maxval = 255 if array.dtype == np.uint8 else 65535
    if array.ndim == 3:
        size = f"{array.shape[2]} {array.shape[1]} {array.shape[0]}"
    else:
        size = f"{array.shape[1]} {array.shape[0]}"
    if ascii_:
        path.write_bytes(f"P2\n# a comment\n{size}\n{maxval}\n".encode()
                         + " ".join(map(str, array.ravel())).encode())
    else:
        body = array.astype(">u2").tobytes() if maxval > 255 else array.tobytes()
        path.write_bytes(f"P5\n{size}\n{maxval}\n".encode() + body)
    return path


def test_pgm_8_and_16_bit_and_ascii_round_trip(tmp_path):
    a8 = RNG.integers(0, 256, (7, 5), dtype=np.uint8)
    a16 = RNG.integers(0, 65536, (4, 9), dtype=np.uint16)
    img, info = read_image(_pgm(tmp_path / "a.pgm", a8))
    np.testing.assert_array_equal(img, a8)
    assert info.dtype == "uint8" and info.slice == -1 and info.pixel_size_mm is None
    img, info = read_image(_pgm(tmp_path / "b.pgm", a16))
    np.testing.assert_array_equal(img, a16)
    assert info.dtype == "uint16"
    img, _ = read_image(_pgm(tmp_path / "c.pgm", a8, ascii_=True))
    np.testing.assert_array_equal(img, a8)


def test_pink_3d_pgm_slices(tmp_path):
    vol = RNG.integers(0, 256, (4, 6, 5), dtype=np.uint8)
    path = _pgm(tmp_path / "v.pgm", vol)
    stack, info = read_stack(path)
    assert stack.shape == (4, 6, 5) and info.n_slices == 4
    img, info = read_image(path, 2)
    np.testing.assert_array_equal(img, vol[2])
    assert info.slice == 2
    with pytest.raises(InputError, match="needs a slice index"):
        read_image(path)
    with pytest.raises(InputError, match="slice 4 is out of range"):
        read_image(path, 4)


def test_real_pink_3d_file_reads_as_100_cube():
    path = shared_file("data/pink-mortar/mortier_3d.pgm")
    stack, _ = read_stack(path)
    assert stack.shape == (100, 100, 100)
    assert 100 < stack.mean() < 250  # mostly matrix and inclusions, not noise


def test_sample_pgm_matches_pillow():
    from PIL import Image

    img, info = read_image("data/sample/mortier_2d.pgm")
    assert img.shape == (300, 250)
    np.testing.assert_array_equal(img, np.asarray(Image.open("data/sample/mortier_2d.pgm")))


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.float32])
def test_tiff_dtypes_and_resolution_in_cm(tmp_path, dtype):
    a = (RNG.uniform(0, 200, (6, 8))).astype(dtype)
    path = tmp_path / "a.tif"
    tifffile.imwrite(path, a, resolution=(50.0, 50.0), resolutionunit="CENTIMETER")
    img, info = read_image(path)
    np.testing.assert_allclose(img, a.astype(np.float64))
    assert info.pixel_size_mm == pytest.approx(0.2)
    assert info.dtype == np.dtype(dtype).name


def test_tiff_inch_resolution_and_default_dpi_ignored(tmp_path):
    a = np.arange(12, dtype=np.uint8).reshape(3, 4)
    tifffile.imwrite(tmp_path / "a.tif", a, resolution=(254.0, 254.0), resolutionunit="INCH")
    assert read_image(tmp_path / "a.tif")[1].pixel_size_mm == pytest.approx(0.1)
    tifffile.imwrite(tmp_path / "b.tif", a, resolution=(72.0, 72.0), resolutionunit="INCH")
    assert read_image(tmp_path / "b.tif")[1].pixel_size_mm is None


def test_imagej_tiff_micron_unit_and_stack(tmp_path):
    vol = RNG.integers(0, 65536, (3, 5, 6), dtype=np.uint16)
    path = tmp_path / "s.tif"
    tifffile.imwrite(path, vol, imagej=True, resolution=(1 / 50.0, 1 / 50.0),
                     metadata={"unit": "um", "axes": "ZYX"})
    img, info = read_image(path, 1)
    np.testing.assert_array_equal(img, vol[1])
    assert info.n_slices == 3
    assert info.pixel_size_mm == pytest.approx(0.05)


def test_png_8_16_bit_and_phys_chunk(tmp_path):
    from PIL import Image

    a16 = RNG.integers(0, 65536, (5, 7), dtype=np.uint16)
    cv2.imwrite(str(tmp_path / "a.png"), a16)
    img, info = read_image(tmp_path / "a.png")
    np.testing.assert_array_equal(img, a16)
    a8 = RNG.integers(0, 256, (5, 7), dtype=np.uint8)
    Image.fromarray(a8).save(tmp_path / "b.png", dpi=(127.0, 127.0))
    img, info = read_image(tmp_path / "b.png")
    np.testing.assert_array_equal(img, a8)
    assert info.pixel_size_mm == pytest.approx(0.2, rel=1e-3)


def test_colour_converted_to_grey_with_warning(tmp_path):
    rgb = np.zeros((4, 4, 3), np.uint8)
    rgb[..., 0] = 100
    rgb[..., 1] = 200
    rgb[..., 2] = 50
    tifffile.imwrite(tmp_path / "c.tif", rgb, photometric="rgb")
    cv2.imwrite(str(tmp_path / "c.png"), rgb[..., ::-1])  # OpenCV writes BGR
    for name in ("c.tif", "c.png"):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            img, info = read_image(tmp_path / name)
        assert any(issubclass(w.category, ColourImageWarning) for w in caught)
        assert info.was_colour
        np.testing.assert_allclose(img, 0.299 * 100 + 0.587 * 200 + 0.114 * 50, atol=1e-9)


def test_bad_files_raise_input_error(tmp_path):
    (tmp_path / "x.png").write_text("not an image at all")
    with pytest.raises(InputError, match=r"x\.png: not a readable image"):
        read_image(tmp_path / "x.png")
    with pytest.raises(InputError, match="image file not found"):
        read_image(tmp_path / "missing.tif")
    (tmp_path / "t.pgm").write_bytes(b"P5\n10 10\n255\n" + bytes(20))
    with pytest.raises(InputError, match="truncated"):
        read_image(tmp_path / "t.pgm")
    (tmp_path / "e.pgm").write_bytes(b"P5\n0 0\n255\n")
    with pytest.raises(InputError, match="empty"):
        read_image(tmp_path / "e.pgm")
    a = np.ones((4, 4), np.float32)
    a[1, 2] = np.nan
    tifffile.imwrite(tmp_path / "n.tif", a)
    with pytest.raises(InputError, match="1 pixels are NaN or infinite"):
        read_image(tmp_path / "n.tif")
    with pytest.raises(InputError, match="2-D and has no slice 3"):
        read_image("data/sample/mortier_2d.pgm", 3)


def test_pgm_header_variants_comments_one_line_and_digit_pixels(tmp_path):
    # pixel bytes that look like digits and '#' must not be taken for header tokens
    a = np.array([[49, 50, 51], [35, 10, 32]], np.uint8)
    (tmp_path / "c1.pgm").write_bytes(b"P5\n# made by hand\n3 2\n255\n" + a.tobytes())
    (tmp_path / "c2.pgm").write_bytes(b"P5 3 2 255\n" + a.tobytes())
    vol = (np.arange(24, dtype=np.uint8) + 48).reshape(2, 3, 4)
    (tmp_path / "c3.pgm").write_bytes(b"P5\n#pink\n4 3 2\n255\n" + vol.tobytes())
    for name in ("c1.pgm", "c2.pgm"):
        np.testing.assert_array_equal(read_image(tmp_path / name)[0], a)
    np.testing.assert_array_equal(read_stack(tmp_path / "c3.pgm")[0], vol)
