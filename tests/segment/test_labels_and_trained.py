"""ctdem.segment with labels made elsewhere, method trained, phases void_matrix; their bad input."""

import cv2
import numpy as np
import pytest
import tifffile

from ctdem.cli import main
from ctdem.errors import InputError
from ctdem.formats.hdf5 import read_attrs, read_datasets
from ctdem.formats.labels import UNLABELLED, parse_label_map
from ctdem.segment.classmap import segment_class_map
from ctdem.segment.phantom import make_phantom, write_phantom
from ctdem.segment.phantom_strokes import stroke_image, strokes_from_truth
from ctdem.segment.segmentation import default_parameters, segment_image
from ctdem.segment.trained import predict, train

SAMPLE = "data/sample/mortier_2d.pgm"
UNITS = {"phase": "label", "aggregate_label": "label"}


def iou(a, b):
    return (a & b).sum() / max((a | b).sum(), 1)


@pytest.fixture(scope="module")
def sample_phases(tmp_path_factory):
    out = tmp_path_factory.mktemp("sample") / "phases.h5"
    assert main(["segment", SAMPLE, "--pixel-size-mm", "0.2", "-o", str(out)]) == 0
    return out, read_datasets(out, ["phase", "aggregate_label"], units=UNITS)


@pytest.mark.parametrize("suffix, dtype", [(".png", np.uint8), (".tif", np.uint16)])
def test_label_import_reproduces_a_phase_map_exactly(tmp_path, sample_phases, suffix, dtype):
    _, known = sample_phases
    values = {0: 3, 1: 7, 2: 1, 255: 0} if dtype == np.uint8 else {0: 300, 1: 7, 2: 1000, 255: 0}
    label_image = np.zeros(known["phase"].shape, dtype)
    for code, value in values.items():
        label_image[known["phase"] == code] = value
    path = tmp_path / f"labels{suffix}"
    if suffix == ".png":
        cv2.imwrite(str(path), label_image)
    else:
        tifffile.imwrite(path, label_image)
    mapping = ",".join(f"{v}:{n}" for v, n in zip(values.values(),
                                                     ("void", "matrix", "aggregate", "outside")))
    out = tmp_path / "res" / "phases.h5"
    assert main(["segment", SAMPLE, "--pixel-size-mm", "0.2", "--labels", str(path),
                 "--label-map", mapping, "-o", str(out)]) == 0
    got = read_datasets(out, ["phase", "aggregate_label"], units=UNITS)
    assert np.array_equal(got["phase"], known["phase"])
    assert np.array_equal(got["aggregate_label"], known["aggregate_label"])
    assert read_attrs(out)["segment_method"] == "labels"
    for side in ("overlay.png", "phase_fractions.csv", "aggregates.csv"):
        assert (tmp_path / "res" / "segment" / side).is_file()


def test_label_import_cleans_and_splits_and_maps_outside(tmp_path):
    classes = np.ones((200, 200), np.uint8)
    yy, xx = np.mgrid[0:200, 0:200]
    classes[(np.hypot(yy - 100, xx - 70) < 25) | (np.hypot(yy - 100, xx - 118) < 25)] = 2
    classes[10:13, 10:13] = 2  # a grain below 2 mm: matrix
    classes[170:174, 20:24] = 0  # a void below 1 mm: matrix
    classes[:, 190:] = 255
    seg = segment_class_map(np.zeros(classes.shape), classes, 0.1)
    assert seg.n_aggregates == 2  # the touching pair is split
    assert (seg.phase[10:13, 10:13] == 1).all() and (seg.phase[170:174, 20:24] == 1).all()
    assert (seg.phase[:, 190:] == 255).all()


def test_label_map_parsing():
    assert parse_label_map("0:outside,1:void,2:matrix,3:aggregate") == {0: 255, 1: 0, 2: 1,
                                                                         3: 2}


@pytest.fixture(scope="module")
def textured():
    ph = make_phantom(size_mm=(50.0, 50.0), pixel_size_mm=0.1, seed=3, aggregates="textured")
    strokes = strokes_from_truth(ph.phase, seed=0)
    params = default_parameters()
    model = train(ph.image, strokes, 0.1, params["trained"])
    return ph, strokes, model


def test_textured_phantom_defeats_thresholds(textured):
    ph, _, _ = textured
    assert abs(ph.image[ph.phase == 2].mean() - ph.image[ph.phase == 1].mean()) < 0.05
    with pytest.raises(InputError) as info:
        segment_image(ph.image, 0.1)
    assert "one peak" in str(info.value) and "--method trained" in str(info.value)
    given = dict(default_parameters(), thresholds=[0.3, float(np.median(ph.image[ph.phase == 1]))])
    seg = segment_image(ph.image, 0.1, given)
    assert iou(seg.phase == 2, ph.phase == 2) < 0.7  # thresholds cannot tell texture apart


def test_one_peak_error_names_the_other_methods():
    rng = np.random.default_rng(0)
    solid = rng.normal(100, 10, (200, 200)).astype(np.float32)
    with pytest.raises(InputError) as info:
        segment_image(solid, 0.2)
    message = str(info.value)
    assert "one peak" in message and "--labels" in message and "--method trained" in message


def test_trained_method_reaches_the_acceptance_ious_from_few_strokes(textured):
    ph, strokes, model = textured
    share = (strokes != UNLABELLED).mean()
    assert share < 0.02
    seg = segment_class_map(ph.image, predict(model, ph.image, 0.1), 0.1, method="trained")
    aggregate = iou(seg.phase == 2, ph.phase == 2)
    void = iou(seg.phase == 0, ph.phase == 0)
    print(f"stroke share {share:.4f}, aggregate IoU {aggregate:.3f}, void IoU {void:.3f}")
    assert aggregate >= 0.85
    assert void >= 0.90


def test_trained_cli_is_deterministic_and_its_model_segments_another_slice(tmp_path, textured):
    ph, strokes, _ = textured
    write_phantom(ph, tmp_path / "p.tif", tmp_path / "t.h5", dtype="float32")
    cv2.imwrite(str(tmp_path / "s.png"), stroke_image(strokes))
    phases = []
    for run in ("a", "b"):
        out = tmp_path / run / "phases.h5"
        assert main(["segment", str(tmp_path / "p.tif"), "--method", "trained", "--strokes",
                     str(tmp_path / "s.png"), "-o", str(out)]) == 0
        phases.append(read_datasets(out, ["phase"], units=UNITS)["phase"])
    assert np.array_equal(*phases)
    model = tmp_path / "a" / "segment" / "model.joblib"
    assert model.is_file()
    other = make_phantom(size_mm=(30.0, 30.0), pixel_size_mm=0.1, seed=11, aggregates="textured")
    write_phantom(other, tmp_path / "o.tif", tmp_path / "ot.h5", dtype="float32")
    out = tmp_path / "c" / "phases.h5"
    assert main(["segment", str(tmp_path / "o.tif"), "--method", "trained", "--model",
                 str(model), "-o", str(out)]) == 0
    phase = read_datasets(out, ["phase"], units=UNITS)["phase"]
    assert iou(phase == 2, other.phase == 2) >= 0.8
    assert not (tmp_path / "c" / "segment" / "model.joblib").exists()


def test_void_matrix_gives_two_phases():
    ph = make_phantom(size_mm=(30.0, 30.0), pixel_size_mm=0.2, seed=1)
    seg = segment_image(ph.image, 0.2, {"phases": "void_matrix"})
    assert set(np.unique(seg.phase)) <= {0, 1} and seg.n_aggregates == 0
    assert iou(seg.phase == 0, ph.phase == 0) >= 0.85
    classes = np.where(ph.phase == 2, 2, ph.phase).astype(np.uint8)
    seg = segment_class_map(ph.image, classes, 0.2, {"phases": "void_matrix"})
    assert seg.n_aggregates == 0 and not (seg.phase == 2).any()


# --- bad input: one line naming the file, exit code 2, nothing written ------------------

def _bad(tmp):
    shape = (300, 250)  # the sample's
    small = tmp / "small.png"
    cv2.imwrite(str(small), np.ones((100, 100), np.uint8))
    unmapped = tmp / "unmapped.png"
    cv2.imwrite(str(unmapped), np.full(shape, 9, np.uint8))
    one = np.zeros(shape, np.uint8)
    one[100:110, 100:110] = 2
    one_phase = tmp / "one.png"
    cv2.imwrite(str(one_phase), one)
    from ctdem.formats.image import read_image

    grey = tmp / "grey.tif"
    tifffile.imwrite(grey, np.stack([read_image(SAMPLE)[0].astype(np.uint8)] * 3),
                     photometric="minisblack")
    stack = tmp / "stack.tif"
    tifffile.imwrite(stack, np.ones((2,) + shape, np.uint8), photometric="minisblack")
    return {
        "label image of another size": (["--labels", str(small)], str(small), "differs"),
        "values without a mapping": (["--labels", str(unmapped)], str(unmapped),
                                     "values 9 have no phase"),
        "strokes of one phase": (["--method", "trained", "--strokes", str(one_phase)],
                                 str(one_phase), "only one phase is drawn"),
        "slice outside the stack": (["--labels", str(stack), "--slice", "2"], str(stack),
                                    "slice 2 is out of range"),
        "trained without strokes": (["--method", "trained"], "segment.strokes",
                                    "needs strokes or a model"),
        "a model that is not one": (["--method", "trained", "--model", str(unmapped)],
                                    str(unmapped), "not a readable model"),
    }


@pytest.mark.parametrize("case", ["label image of another size", "values without a mapping",
                                  "strokes of one phase", "slice outside the stack",
                                  "trained without strokes", "a model that is not one"])
def test_bad_labels_and_strokes_exit_2_with_one_line_and_nothing_written(tmp_path, capsys,
                                                                          case):
    args, named, message = _bad(tmp_path)[case]
    image = str(tmp_path / "grey.tif") if "--slice" in args else SAMPLE
    out = tmp_path / "out" / "phases.h5"
    assert main(["segment", image, "--pixel-size-mm", "0.2", *args, "-o", str(out)]) == 2
    last = capsys.readouterr().err.strip().splitlines()[-1]
    assert last.startswith("ctdem segment: error: ")
    assert named in last and message in last
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").rglob("*.*"))
