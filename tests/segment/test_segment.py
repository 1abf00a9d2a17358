"""ctdem.segment: phantom accuracy, the phases.h5 contract, side outputs, bad input via the CLI."""

import numpy as np
import pandas as pd
import pytest
import tifffile

from ctdem.cli import main
from ctdem.formats.hdf5 import read_attrs, read_datasets
from ctdem.segment.classify import thresholds
from ctdem.segment.filters import fit_bias
from ctdem.segment.phantom import make_phantom, write_phantom
from ctdem.segment.segmentation import segment_image
from ctdem.segment.split import split_grains

SAMPLE = "data/sample/mortier_2d.pgm"


def iou(a, b):
    return (a & b).sum() / max((a | b).sum(), 1)


@pytest.fixture(scope="module", params=[0.1, 0.2], ids=["0.1mm", "0.2mm"])
def phantom_and_seg(request):
    ph = make_phantom(size_mm=(50.0, 50.0), pixel_size_mm=request.param, seed=7)
    return ph, segment_image(ph.image, ph.pixel_size_mm)


def test_phantom_iou_with_default_settings(phantom_and_seg):
    ph, seg = phantom_and_seg
    assert iou(seg.phase == 1, ph.phase == 1) >= 0.95
    assert iou(seg.phase == 2, ph.phase == 2) >= 0.95
    assert iou(seg.phase == 0, ph.phase == 0) >= 0.85


def test_phantom_aggregate_count_within_5_percent(phantom_and_seg):
    ph, seg = phantom_and_seg
    assert ph.n_aggregates >= 20
    assert abs(seg.n_aggregates - ph.n_aggregates) <= 0.05 * ph.n_aggregates


def test_each_truth_grain_gets_one_label(phantom_and_seg):
    ph, seg = phantom_and_seg
    both = (seg.aggregate_label > 0) & (ph.aggregate_label > 0)
    pairs, counts = np.unique(np.stack([ph.aggregate_label[both], seg.aggregate_label[both]]),
                              axis=1, return_counts=True)
    major = pairs[:, counts > 25]  # overlaps of more than 25 px
    _, per_truth = np.unique(major[0], return_counts=True)
    assert (per_truth > 1).sum() <= 0.05 * ph.n_aggregates  # oversplit grains


def test_disc_phantom_outside_is_255_and_planar_bias_is_corrected():
    ph = make_phantom(size_mm=(40.0, 40.0), pixel_size_mm=0.2, seed=2, disc=True,
                      bias_kind="planar", bias=0.2)
    seg = segment_image(ph.image, 0.2)
    assert iou(seg.phase == 255, ph.phase == 255) >= 0.99
    assert iou(seg.phase == 2, ph.phase == 2) >= 0.95
    assert iou(seg.phase == 0, ph.phase == 0) >= 0.85
    assert (seg.aggregate_label[seg.phase == 255] == 0).all()


def test_thresholds_sit_at_mode_midpoints_for_unequal_classes():
    rng = np.random.default_rng(0)
    values = np.concatenate([rng.normal(0.1, 0.03, 2_000), rng.normal(0.5, 0.03, 60_000),
                             rng.normal(0.8, 0.03, 25_000)])
    (t1, t2), counts, edges = thresholds(values)
    assert t1 == pytest.approx(0.30, abs=0.02)
    assert t2 == pytest.approx(0.65, abs=0.02)
    assert counts.sum() == pytest.approx(values.size, rel=0.002)


def test_fit_bias_recovers_a_radial_trend():
    rows, cols = 200, 240
    rr, cc = np.mgrid[0:rows, 0:cols]
    r = np.hypot(rr - 90, cc - 130) / 150
    trend = 20 * r ** 2 - 8 * r ** 4
    rng = np.random.default_rng(1)
    image = 100 + trend + rng.normal(0, 2, (rows, cols))
    mask = rng.uniform(size=(rows, cols)) < 0.6
    fitted = fit_bias(image, mask, "radial", degree=4)
    truth = trend - trend[mask].mean()
    assert np.abs(fitted - truth).max() < 1.0  # of a 12-unit trend under noise 2


def test_watershed_splits_two_touching_discs_but_not_one_ellipse():
    yy, xx = np.mgrid[0:80, 0:120]
    two = (np.hypot(yy - 40, xx - 35) < 22) | (np.hypot(yy - 40, xx - 78) < 22)
    labels = split_grains(two, split_depth_px=3, min_area_px=100)
    assert labels.max() == 2
    left, right = labels[40, 20], labels[40, 95]
    assert left != right and left > 0 and right > 0
    ellipse = ((yy - 40) / 15.0) ** 2 + ((xx - 60) / 50.0) ** 2 < 1
    assert split_grains(ellipse, split_depth_px=3, min_area_px=100).max() == 1


def test_given_thresholds_are_used():
    ph = make_phantom(size_mm=(20.0, 20.0), pixel_size_mm=0.2, seed=1)
    seg = segment_image(ph.image, 0.2, {"thresholds": [0.3, 0.66]})
    assert seg.thresholds == (0.3, 0.66)
    assert seg.n_aggregates > 0


@pytest.mark.parametrize("given", [[0.3, 0.65], None])
def test_air_at_exactly_0_around_a_disc_and_in_a_central_hole_is_outside(given):
    # a cylinder's slice normalised so that the air is exactly 0, with a 20 mm central hole
    # (a rebar's): outside with given thresholds as with computed ones (issue 15)
    ph = make_phantom(size_mm=(60.0, 60.0), pixel_size_mm=0.2, seed=4, disc=True)
    rr, cc = np.mgrid[0:300, 0:300]
    hole = (rr - 149.5) ** 2 + (cc - 149.5) ** 2 <= (10.0 / 0.2) ** 2
    air = (ph.phase == 255) | hole
    image = np.where(air, 0.0, np.clip(ph.image, 0.0, None))
    seg = segment_image(image, 0.2, {"thresholds": given})
    assert iou(seg.phase == 255, air) >= 0.99
    assert (seg.aggregate_label[seg.phase == 255] == 0).all()


def test_sample_segmentation_sees_aggregate_void_and_no_outside():
    from ctdem.formats.image import read_image

    image, _ = read_image(SAMPLE)
    seg = segment_image(image, 0.2)
    inside = seg.phase != 255
    assert inside.all()  # a crop of material: the ROI detector must not eat it
    fractions = [(seg.phase == k).mean() for k in (0, 1, 2)]
    assert 0.01 < fractions[0] < 0.04  # black round voids
    assert 0.15 < fractions[2] < 0.30  # bright angular grains >= 2 mm
    assert 35 <= seg.n_aggregates <= 80
    # the big void at x ~ 38 mm, y ~ 14 mm (row 230, col 190), the big grain at x ~ 31 mm,
    # y ~ 32.6 mm (row 137, col 157), matrix between grains at row 150, col 60
    assert seg.phase[230, 190] == 0
    assert seg.phase[137, 157] == 2
    assert seg.phase[150, 60] == 1


def test_cli_writes_the_phases_contract_and_side_outputs(tmp_path):
    out = tmp_path / "res" / "phases.h5"
    assert main(["segment", SAMPLE, "--pixel-size-mm", "0.2", "--pixel-size-assumed",
                 "-o", str(out)]) == 0
    data = read_datasets(out, ["phase", "aggregate_label", "image"],
                         units={"phase": "label", "aggregate_label": "label", "image": "1"})
    assert data["phase"].dtype == np.uint8 and data["aggregate_label"].dtype == np.int32
    assert data["image"].dtype == np.float32 and data["phase"].shape == (300, 250)
    assert set(np.unique(data["phase"])) <= {0, 1, 2, 255}
    assert ((data["aggregate_label"] > 0) == (data["phase"] == 2)).all()
    attrs = read_attrs(out)
    assert attrs["pixel_size_m"] == pytest.approx(2e-4)
    assert bool(attrs["pixel_size_is_assumption"]) is True
    assert attrs["slice"] == -1 and attrs["source_image"] == SAMPLE
    assert attrs["threshold_void_matrix"] < attrs["threshold_matrix_aggregate"]
    side = tmp_path / "res" / "segment"
    fractions = pd.read_csv(side / "phase_fractions.csv")
    assert list(fractions["phase"]) == ["void", "matrix", "aggregate"]
    assert fractions["area_fraction"].sum() == pytest.approx(1.0)
    aggregates = pd.read_csv(side / "aggregates.csv")
    assert len(aggregates) == data["aggregate_label"].max()
    assert aggregates["equivalent_diameter_mm"].min() >= 2.0
    assert (aggregates["elongation"] >= 1.0).all()
    assert aggregates["centroid_x_mm"].between(0, 50).all()
    assert aggregates["centroid_y_mm"].between(0, 60).all()
    assert (side / "overlay.png").read_bytes()[:4] == b"\x89PNG"


def test_pixel_size_from_tiff_metadata_and_slice_of_a_stack(tmp_path):
    ph = make_phantom(size_mm=(20.0, 20.0), pixel_size_mm=0.2, seed=5)
    write_phantom(ph, tmp_path / "p.tif", tmp_path / "t.h5")
    out = tmp_path / "a.h5"
    assert main(["segment", str(tmp_path / "p.tif"), "-o", str(out)]) == 0
    assert read_attrs(out)["pixel_size_m"] == pytest.approx(2e-4)
    stack = np.stack([np.zeros_like(ph.image), ph.image]).astype(np.float32)
    tifffile.imwrite(tmp_path / "s.tif", stack)
    out = tmp_path / "b.h5"
    assert main(["segment", str(tmp_path / "s.tif"), "--slice", "1", "--pixel-size-mm", "0.2",
                 "-o", str(out)]) == 0
    assert read_attrs(out)["slice"] == 1


# --- bad input: one line naming the file, exit code 2, no output file -------------------

def _write_tif(path, array):
    tifffile.imwrite(path, array, photometric="minisblack")
    return str(path)


def _bad_cases(tmp):
    (tmp / "text.png").write_text("hello, not an image")
    (tmp / "empty.pgm").write_bytes(b"P5\n0 0\n255\n")
    nan = np.full((50, 50), 0.5, np.float32)
    nan[3, 4] = np.nan
    inf = np.full((50, 50), 0.5, np.float32)
    inf[7, 7] = np.inf
    stack = np.zeros((3, 40, 40), np.uint8)
    stack[:, ::2] = 200
    noise = np.random.default_rng(0).normal(100, 10, (200, 200)).astype(np.float32)
    return {
        "unreadable": ([str(tmp / "text.png"), "--pixel-size-mm", "0.2"], "not a readable image"),
        "missing file": ([str(tmp / "nope.tif"), "--pixel-size-mm", "0.2"], "not found"),
        "empty": ([str(tmp / "empty.pgm"), "--pixel-size-mm", "0.2"], "empty"),
        "constant": ([_write_tif(tmp / "const.tif", np.full((50, 50), 7, np.uint16)),
                      "--pixel-size-mm", "0.2"], "constant"),
        "nan": ([_write_tif(tmp / "nan.tif", nan), "--pixel-size-mm", "0.2"], "NaN or infinite"),
        "inf": ([_write_tif(tmp / "inf.tif", inf), "--pixel-size-mm", "0.2"], "NaN or infinite"),
        "no pixel size": ([SAMPLE], "no pixel size"),
        "zero pixel size": ([SAMPLE, "--pixel-size-mm", "0"], "must be positive"),
        "negative pixel size": ([SAMPLE, "--pixel-size-mm", "-0.2"], "must be positive"),
        "3-D without slice": ([_write_tif(tmp / "stack.tif", stack), "--pixel-size-mm", "0.2"],
                              "needs a slice index"),
        "slice out of range": ([str(tmp / "stack.tif"), "--slice", "3", "--pixel-size-mm", "0.2"],
                               "out of range"),
        "smaller than an aggregate": ([SAMPLE, "--pixel-size-mm", "0.005"],
                                      "smaller than the smallest aggregate"),
        "no aggregate": ([_write_tif(tmp / "noise.tif", noise), "--pixel-size-mm", "0.2"],
                         "no aggregate found"),
    }


CASES = ["unreadable", "missing file", "empty", "constant", "nan", "inf", "no pixel size",
         "zero pixel size", "negative pixel size", "3-D without slice", "slice out of range",
         "smaller than an aggregate", "no aggregate"]


@pytest.mark.parametrize("case", CASES)
def test_bad_input_exits_2_with_one_line_and_no_output(tmp_path, capsys, case):
    args, message = _bad_cases(tmp_path)[case]
    out = tmp_path / "out" / "phases.h5"
    assert main(["segment", *args, "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    last = err[-1]
    assert last.startswith("ctdem segment: error: ")
    assert message in last
    image = args[0]
    assert image in last  # names the file
    assert not out.exists()
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").rglob("*.*"))


def test_void_free_slice_gets_no_spurious_voids():
    ph = make_phantom(size_mm=(30.0, 30.0), pixel_size_mm=0.2, seed=4, void_fraction=0.0,
                      pore_fraction=0.0)
    seg = segment_image(ph.image, 0.2)
    assert (ph.phase == 0).sum() == 0
    assert (seg.phase == 0).mean() < 0.002
    assert iou(seg.phase == 2, ph.phase == 2) >= 0.95


def test_roi_from_a_circle_or_a_mask_file(tmp_path):
    ph = make_phantom(size_mm=(30.0, 30.0), pixel_size_mm=0.2, seed=6, disc=True)
    # the disc: centre of the image, radius 0.46 of the side (phantom's rule), in mm
    circle = [15.0, 15.0, 0.46 * 30.0]
    seg = segment_image(ph.image, 0.2, {"roi": "circle", "roi_circle_mm": circle})
    assert iou(seg.phase == 255, ph.phase == 255) >= 0.98
    mask = tmp_path / "mask.png"
    import cv2

    cv2.imwrite(str(mask), np.where(ph.phase == 255, 0, 255).astype(np.uint8))
    seg = segment_image(ph.image, 0.2, {"roi": "mask", "roi_mask": str(mask)})
    assert (seg.phase == 255).sum() == (ph.phase == 255).sum()
    seg = segment_image(ph.image, 0.2, {"roi": "none"})
    assert (seg.phase == 255).sum() == 0


def test_config_file_sets_the_size_filters(tmp_path):
    config = tmp_path / "c.yaml"
    config.write_text("segment:\n  min_aggregate_diameter_mm: 5.0\n  min_void_diameter_mm: 2.0\n")
    out = tmp_path / "phases.h5"
    assert main(["segment", SAMPLE, "--pixel-size-mm", "0.2", "--config", str(config),
                 "-o", str(out)]) == 0
    aggregates = pd.read_csv(tmp_path / "segment" / "aggregates.csv")
    assert aggregates["equivalent_diameter_mm"].min() >= 5.0
    assert 5 <= len(aggregates) < 35  # fewer than the 2 mm default keeps
    bad = tmp_path / "bad.yaml"
    bad.write_text("segment:\n  min_void_diameter_mm: -1\n")
    assert main(["segment", SAMPLE, "--pixel-size-mm", "0.2", "--config", str(bad),
                 "-o", str(tmp_path / "x.h5")]) == 2
    assert not (tmp_path / "x.h5").exists()


def test_16_bit_narrow_range_with_outlier_pixels():
    # real 16-bit CT: the phases span a few thousand grey levels, with dead and hot pixels
    ph = make_phantom(size_mm=(30.0, 30.0), pixel_size_mm=0.2, seed=8)
    image = np.rint(20000 + 4000 * ph.image).astype(np.uint16)
    rng = np.random.default_rng(0)
    hot = rng.integers(0, image.size, 40)
    image.flat[hot[:20]] = 65535
    image.flat[hot[20:]] = 0
    seg = segment_image(image, 0.2)
    assert 20000 < seg.thresholds[0] < seg.thresholds[1] < 24000
    assert iou(seg.phase == 2, ph.phase == 2) >= 0.95
    assert iou(seg.phase == 0, ph.phase == 0) >= 0.85
