"""ctdem.segment.phantom: a synthetic slice whose truth follows the issue's size rules."""

import numpy as np
import pytest
from scipy import ndimage

from ctdem.cli import main
from ctdem.formats.hdf5 import read_attrs, read_datasets
from ctdem.formats.image import read_image
from ctdem.segment.phantom import GREY, make_phantom


@pytest.fixture(scope="module")
def phantom():
    return make_phantom(size_mm=(40.0, 40.0), pixel_size_mm=0.2, seed=3)


def test_truth_aggregates_are_2_to_14_mm(phantom):
    labels = phantom.aggregate_label
    area = np.bincount(labels.ravel())[1:]
    d_mm = np.sqrt(4 * area / np.pi) * phantom.pixel_size_mm
    assert phantom.n_aggregates == labels.max() >= 10
    assert d_mm.min() >= 1.8 and d_mm.max() <= 15.0  # pixel rounding of 2 and 14 mm
    assert np.all((phantom.phase == 2) == (labels > 0))


def test_truth_voids_are_macro_and_sand_is_matrix(phantom):
    voids, n = ndimage.label(phantom.phase == 0)
    d_mm = np.sqrt(4 * np.bincount(voids.ravel())[1:] / np.pi) * phantom.pixel_size_mm
    assert n >= 3 and d_mm.min() >= 1.0
    # bright sand grains (aggregate grey) exist outside the truth aggregates
    bright = phantom.image > 0.5 * (GREY["matrix"] + GREY["aggregate"])
    assert (bright & (phantom.phase == 1)).sum() > 0.01 * bright.size
    fractions = [(phantom.phase == k).mean() for k in (0, 2)]
    assert 0.01 < fractions[0] < 0.06 and 0.25 < fractions[1] < 0.45


def test_same_seed_same_phantom_other_seed_differs():
    a = make_phantom(size_mm=(20, 20), pixel_size_mm=0.25, seed=1)
    b = make_phantom(size_mm=(20, 20), pixel_size_mm=0.25, seed=1)
    c = make_phantom(size_mm=(20, 20), pixel_size_mm=0.25, seed=2)
    np.testing.assert_array_equal(a.image, b.image)
    assert not np.array_equal(a.phase, c.phase)


def test_disc_phantom_has_outside_air():
    ph = make_phantom(size_mm=(30, 30), pixel_size_mm=0.25, seed=0, disc=True)
    outside = ph.phase == 255
    assert 0.25 < outside.mean() < 0.40  # 1 - pi 0.46^2
    assert ph.image[outside].mean() < 0.2


def test_cli_writes_tiff_with_pixel_size_and_truth(tmp_path):
    image, truth = tmp_path / "p.tif", tmp_path / "t.h5"
    assert main(["phantom", "-o", str(image), "--truth", str(truth), "--pixel-size-mm", "0.25",
                 "--size-mm", "20", "24", "--seed", "4"]) == 0
    data, info = read_image(image)
    assert data.shape == (80, 96) and info.dtype == "uint16"
    assert info.pixel_size_mm == pytest.approx(0.25)
    t = read_datasets(truth, ["phase", "aggregate_label"], units={"phase": "label"})
    assert t["phase"].shape == (80, 96)
    assert read_attrs(truth)["n_aggregates"] == t["aggregate_label"].max()
