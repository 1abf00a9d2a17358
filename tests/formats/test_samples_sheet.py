"""The samples sheet: the bundled one, and every kind of bad sheet refused with one line."""

from pathlib import Path

import pytest
import yaml

from ctdem.config import load_sample
from ctdem.errors import InputError
from ctdem.formats.samples_sheet import check_per_image_keys, load_sheet_schema, read_samples

ROOT = Path(__file__).resolve().parents[2]
HEADER = "sample\timage\tpixel_size_mm\tsource\tlicence"


def _sheet(tmp_path, *lines, name="samples.tsv"):
    (tmp_path / "scan.tif").write_bytes(b"")  # read_samples only checks that it exists
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n")
    return path


def test_the_bundled_sheet_is_the_sample_description_of_data_sample():
    samples = read_samples(ROOT / "config/samples.tsv", root=ROOT)
    assert list(samples) == ["mortar"]
    row, description = samples["mortar"], load_sample(ROOT / "data/sample/sample.yaml")
    assert Path(ROOT / row["image"]).resolve() == Path(description["image"]).resolve()
    for key in ("name", "pixel_size_mm", "pixel_size_is_assumption", "slice"):
        assert row[key] == description[key], key
    assert row["series"] == "mortar"  # an empty series: the sample's own
    test_sheet = read_samples(ROOT / ".test/config/samples.tsv", root=ROOT / ".test")
    assert {k: v for k, v in test_sheet["mortar"].items() if k != "image"} == \
        {k: v for k, v in row.items() if k != "image"}


def test_cells_take_their_column_types_and_empty_optional_cells_their_defaults(tmp_path):
    path = _sheet(tmp_path, "# slices of one scan",
                  HEADER + "\tslice\tseries\tpixel_size_is_assumption",
                  "z020\tscan.tif\t0.1\tlab\tCC-BY-4.0\t20\tscan\tyes",
                  "",
                  "z060\tscan.tif\t0.1\tlab\tCC-BY-4.0\t60\tscan",
                  "single\tscan.tif\t0.25\tlab\tCC-BY-4.0")
    samples = read_samples(path, root=tmp_path)
    assert list(samples) == ["z020", "z060", "single"]
    assert (samples["z020"]["slice"], samples["z060"]["slice"], samples["single"]["slice"]) == \
        (20, 60, None)
    assert [s["series"] for s in samples.values()] == ["scan", "scan", "single"]
    assert [s["pixel_size_is_assumption"] for s in samples.values()] == [True, False, False]
    assert samples["single"]["pixel_size_mm"] == 0.25
    assert samples["single"]["image"] == "scan.tif"  # as written, relative to the root
    assert "note" not in samples["single"]


def test_every_column_of_the_schema_is_described_and_the_required_ones_have_no_default():
    schema = load_sheet_schema()
    for name, spec in schema["properties"].items():
        assert spec.get("description"), name
        assert ("default" in spec) == (name not in schema["required"]), name


@pytest.mark.parametrize("lines, field, words", [
    (["sample\timage\tsource\tlicence", "a\tscan.tif\tlab\tCC0"], "pixel_size_mm",
     "column missing"),
    ([HEADER, "a\tscan.tif\t0.1\tlab\tCC0", "a\tscan.tif\t0.2\tlab\tCC0"], "sample (line 3)",
     "'a' already names the sample of line 2"),
    ([HEADER, "a\tscan.tif\t0.1 mm\tlab\tCC0"], "pixel_size_mm (line 2)", "is not a number"),
    ([HEADER, "a\tscan.tif\tnan\tlab\tCC0"], "pixel_size_mm (line 2)", "is not a number"),
    ([HEADER, "a\tscan.tif\t-0.1\tlab\tCC0"], "pixel_size_mm (line 2)", "less than or equal"),
    ([HEADER, "a\tmissing.tif\t0.1\tlab\tCC0"], "image (line 2)", "missing.tif not found"),
    ([HEADER + "\tslice", "a\tscan.tif\t0.1\tlab\tCC0\t2.5"], "slice (line 2)",
     "not a whole number"),
    ([HEADER + "\tcolour", "a\tscan.tif\t0.1\tlab\tCC0\tred"], "colour", "unknown column"),
    ([HEADER, "a b\tscan.tif\t0.1\tlab\tCC0"], "sample (line 2)", "does not match"),
    ([HEADER, "a\tscan.tif\t0.1\t\tCC0"], "source (line 2)", "empty"),
    ([HEADER, "a\tscan.tif\t0.1\tlab\tCC0\textra"], "line 2", "6 cells for 5 columns"),
    (["sample image pixel_size_mm source licence"], "header", "not tab-separated"),
    ([HEADER], None, "no sample rows"),
])
def test_a_bad_sheet_is_refused_naming_the_sheet_the_column_and_the_fix(tmp_path, lines, field,
                                                                          words):
    path = _sheet(tmp_path, *lines)
    with pytest.raises(InputError) as caught:
        read_samples(path, root=tmp_path)
    error = caught.value
    assert error.path == str(path) and error.field == field and error.fix
    assert words in error.problem
    assert "\n" not in str(error)


def test_a_missing_sheet_says_which_config_key_names_it(tmp_path):
    with pytest.raises(InputError, match="set `samples:` in the config"):
        read_samples(tmp_path / "none.tsv")


def test_the_schema_file_is_yaml_beside_the_config_schema():
    linked = ROOT / "workflow/schemas/samples.schema.yaml"
    assert yaml.safe_load(linked.read_text()) == load_sheet_schema()


def test_a_label_image_or_strokes_serve_one_sample_only_a_trained_model_serves_many(tmp_path):
    path = _sheet(tmp_path, HEADER, "a\tscan.tif\t0.1\tlab\tCC0", "b\tscan.tif\t0.1\tlab\tCC0")
    samples = read_samples(path, root=tmp_path)
    check_per_image_keys(samples, {"labels": None, "strokes": None, "model": "m.joblib"})
    check_per_image_keys({"a": samples["a"]}, {"labels": "labels.tif"})
    for key in ("labels", "strokes"):
        with pytest.raises(InputError) as caught:
            check_per_image_keys(samples, {key: "drawn.png"}, source="c.yaml")
        assert (caught.value.path, caught.value.field) == ("c.yaml", f"segment.{key}")
        assert "segment.model" in caught.value.fix


def test_a_random_mesostructure_has_no_image_file_nor_pixel_size_and_may_name_its_config(
        tmp_path):
    (tmp_path / "random.yaml").write_text("specimen: {loading: plates}\n")
    path = _sheet(tmp_path, HEADER + "\tconfig",
                  "rnd\trandom\t\tctdem pack --random\tgenerated\trandom.yaml",
                  "ct\tscan.tif\t0.1\tlab\tCC0\t")
    samples = read_samples(path, root=tmp_path)
    assert samples["rnd"]["random"] is True and samples["rnd"]["pixel_size_mm"] is None
    assert samples["rnd"]["config"] == "random.yaml"
    assert samples["ct"]["random"] is False and samples["ct"]["config"] is None


@pytest.mark.parametrize("row, field, words", [
    ("rnd\trandom\t0.2\tpack\tgenerated\t", "pixel_size_mm (line 2)",
     "given for image random (a packing, no pixels)"),
    ("a\tscan.tif\t\tlab\tCC0\t", "pixel_size_mm (line 2)", "empty"),
    ("a\tscan.tif\t0.1\tlab\tCC0\tno/such.yaml", "config (line 2)", "no/such.yaml not found"),
])
def test_a_random_row_with_a_pixel_size_or_a_missing_config_file_is_refused(tmp_path, row,
                                                                             field, words):
    path = _sheet(tmp_path, HEADER + "\tconfig", row)
    with pytest.raises(InputError) as caught:
        read_samples(path, root=tmp_path)
    assert caught.value.field == field and words in caught.value.problem
