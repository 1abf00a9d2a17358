"""3-D stacks as sources of replicates: ``ctdem segment STACK --slices`` (issue 15, item 4)."""

import tracemalloc

import cv2
import numpy as np
import pytest
import tifffile

from ctdem.cli import main
from ctdem.formats.hdf5 import read_attrs, read_datasets
from ctdem.formats.image import open_stack
from ctdem.segment.phantom import make_phantom
from ctdem.segment.phantom_strokes import stroke_image, strokes_from_truth
from ctdem.segment.segmentation import segment_image
from ctdem.segment.stack import parse_slices

UNITS = {"phase": "label", "aggregate_label": "label"}


@pytest.fixture(scope="module")
def stack(tmp_path_factory):
    """A TIFF stack of six bright phantoms (30 mm, 0.2 mm pixels), one seed per slice."""
    phantoms = [make_phantom(size_mm=(30.0, 30.0), pixel_size_mm=0.2, seed=s) for s in range(6)]
    path = tmp_path_factory.mktemp("stack") / "stack.tif"
    tifffile.imwrite(path, np.stack([ph.image for ph in phantoms]).astype(np.float32))
    return path, phantoms


def test_a_tiff_stack_is_read_one_page_at_a_time(tmp_path):
    path = tmp_path / "big.tif"
    pages = np.random.default_rng(0).random((40, 256, 256), dtype=np.float32)
    tifffile.imwrite(path, pages)
    tracemalloc.start()
    try:
        with open_stack(path) as stack:
            image, info = stack.read(37)
        peak_bytes = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    print(f"stack {pages.nbytes / 1e6:.1f} MB, peak {peak_bytes / 1e6:.2f} MB reading one slice")
    assert np.array_equal(image, pages[37]) and info.slice == 37 and stack.n_slices == 40
    assert peak_bytes < pages.nbytes / 8  # one float32 page read, held as float64: 1/20


def test_slices_write_one_phase_map_per_slice_reading_only_those_pages(tmp_path, stack,
                                                                       monkeypatch):
    path, phantoms = stack
    read = []
    page = tifffile.TiffFile.asarray

    def counted(self, *args, **kwargs):
        read.append(kwargs.get("key"))
        return page(self, *args, **kwargs)

    monkeypatch.setattr(tifffile.TiffFile, "asarray", counted)
    out = tmp_path / "out"
    assert main(["segment", str(path), "--slices", "1:6:2", "--pixel-size-mm", "0.2",
                 "-o", str(out)]) == 0
    assert read == [1, 3, 5]
    assert sorted(p.name for p in out.iterdir()) == [
        "phases_z0001.h5", "phases_z0003.h5", "phases_z0005.h5",
        "segment_z0001", "segment_z0003", "segment_z0005"]
    for k in (1, 3, 5):
        assert read_attrs(out / f"phases_z{k:04d}.h5")["slice"] == k
        assert sorted(p.name for p in (out / f"segment_z{k:04d}").iterdir()) == [
            "aggregates.csv", "overlay.png", "phase_fractions.csv"]
        phase = read_datasets(out / f"phases_z{k:04d}.h5", ["phase"], units=UNITS)["phase"]
        assert np.array_equal(phase, segment_image(phantoms[k].image, 0.2).phase)


def test_trained_on_the_strokes_slice_once_and_applied_to_every_slice(tmp_path, stack):
    path, phantoms = stack
    strokes = tmp_path / "s.png"
    cv2.imwrite(str(strokes), stroke_image(strokes_from_truth(phantoms[2].phase, seed=0)))
    out = tmp_path / "out"
    assert main(["segment", str(path), "--slices", "0:6:3", "--pixel-size-mm", "0.2",
                 "--method", "trained", "--strokes", str(strokes), "--strokes-slice", "2",
                 "-o", str(out)]) == 0
    assert (out / "model.joblib").is_file()
    for k in (0, 3):
        phase = read_datasets(out / f"phases_z{k:04d}.h5", ["phase"], units=UNITS)["phase"]
        truth = phantoms[k].phase
        assert ((phase == 2) & (truth == 2)).sum() / ((phase == 2) | (truth == 2)).sum() > 0.8
    assert not any(out.glob("segment_z*/model.joblib"))


def test_slice_ranges_follow_python_and_refuse_what_lies_outside():
    assert list(parse_slices("20:400:40", 400)) == list(range(20, 400, 40))
    assert list(parse_slices("::2", 5)) == [0, 2, 4]
    assert list(parse_slices("-2:", 5)) == [3, 4]
    assert list(parse_slices("1:5", 5)) == [1, 2, 3, 4]  # stop exclusive


def _bad(tmp, stack_path):
    flat = tmp / "flat.tif"
    tifffile.imwrite(flat, np.ones((50, 50), np.uint8))
    colour = tmp / "colour.tif"
    tifffile.imwrite(colour, np.ones((2, 50, 50, 3), np.uint8), photometric="rgb")
    return {
        "a colour stack": ([str(colour), "--slices", "0:2"], "is a colour TIFF stack"),
        "a range beyond the stack": ([str(stack_path), "--slices", "2:9"], "stop 9 is beyond"),
        "a start beyond the stack": ([str(stack_path), "--slices", "6:"], "start 6 is outside"),
        "an empty range": ([str(stack_path), "--slices", "4:2"], "selects no slice"),
        "not a range": ([str(stack_path), "--slices", "1-3"], "is not start:stop"),
        "a zero step": ([str(stack_path), "--slices", "0:6:0"], "step 0 is not positive"),
        "a 2-D image": ([str(flat), "--slices", "0:1"], "is not a stack of slices"),
        "--slice too": ([str(stack_path), "--slices", "0:2", "--slice", "1"],
                        "--slice: given with --slices"),
        "an .h5 output": ([str(stack_path), "--slices", "0:2", "-o", str(tmp / "out" / "p.h5")],
                          "the output is a folder"),
        "a strokes slice outside": ([str(stack_path), "--slices", "0:2", "--method", "trained",
                                     "--strokes", str(flat), "--strokes-slice", "7"],
                                    "slice 7 is outside the stack"),
    }


@pytest.mark.parametrize("case", ["a colour stack", "a range beyond the stack", "a start beyond the stack",
                                  "an empty range", "not a range", "a zero step", "a 2-D image",
                                  "--slice too", "an .h5 output", "a strokes slice outside"])
def test_bad_slices_exit_2_with_one_line_naming_the_file_and_nothing_written(tmp_path, capsys,
                                                                             stack, case):
    args, message = _bad(tmp_path, stack[0])[case]
    if "-o" not in args:
        args = args + ["-o", str(tmp_path / "out")]
    assert main(["segment", *args, "--pixel-size-mm", "0.2"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert lines[-1].startswith("ctdem segment: error: ")
    assert (args[args.index("-o") + 1] if case == "an .h5 output" else args[0]) in lines[-1]
    assert message in lines[-1], lines[-1]
    assert "; " in lines[-1]  # the fix
    assert not (tmp_path / "out").exists()
