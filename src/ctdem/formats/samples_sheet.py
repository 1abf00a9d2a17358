"""The samples sheet (``config/samples.tsv``): one row per CT slice, checked against its schema.

The sheet is tab-separated with one header row naming its columns; lines starting with ``#``
are comments.  ``samples.schema.yaml`` (in this package, linked from ``workflow/schemas/``)
says which columns there are, which are required, each column's type, bounds and default:
a cell is read as the type its column says, an empty cell of an optional column takes its
default, and every row is then validated against the schema.  The workflow reads the sheet
while Snakemake parses the DAG, so only the standard library, :mod:`yaml` and
:mod:`jsonschema` are imported here.

Bad input (a missing column, a duplicate sample name, a cell that is not of its column's
type, an image or a sample's config file that does not exist) raises
:class:`~ctdem.errors.InputError` naming the sheet, the column and the line.
"""

from __future__ import annotations

import copy
import csv
import math
from importlib import resources
from pathlib import Path

import jsonschema
import yaml

from ctdem.errors import InputError

__all__ = ["PER_IMAGE_KEYS", "RANDOM_IMAGE", "load_sheet_schema", "read_samples",
           "check_per_image_keys"]

#: The ``image`` of a sample without one: the random mesostructure of ``pack.random``.
RANDOM_IMAGE = "random"

#: ``segment`` keys that name a file drawn on one image (a label image, strokes): they cannot
#: serve several samples; a trained model (``segment.model``) can.
PER_IMAGE_KEYS = ("labels", "strokes")

#: Cell texts of a boolean column.
_BOOLEAN = {"true": True, "yes": True, "false": False, "no": False}
#: What to write instead, by the schema keyword a cell failed.
_FIXES = {"number": "write a number, e.g. 0.2",
          "integer": "write a whole number, e.g. 120",
          "boolean": "write true or false",
          "pattern": "use letters, digits, _ . and - only, starting with a letter or digit",
          "minimum": "give a value >= {minimum}",
          "exclusiveMinimum": "give a value > {exclusiveMinimum}",
          "minLength": "fill in the cell"}


def load_sheet_schema() -> dict:
    """The samples sheet's schema (one row) as a dict."""
    return yaml.safe_load(resources.files("ctdem").joinpath("samples.schema.yaml").read_text())


def _fix(keyword, spec) -> str:
    return _FIXES.get(keyword, "see workflow/schemas/samples.schema.yaml").format(**spec)


def _value(path, field, text, spec):
    """The cell ``text`` as the type of its column (``spec``); None for an empty cell."""
    text = text.strip()
    if not text:
        return None
    kinds = spec["type"] if isinstance(spec["type"], list) else [spec["type"]]
    if "number" in kinds:
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not math.isfinite(value):
            raise InputError(path, field, f"{text!r} is not a number", _fix("number", spec))
        return value
    if "integer" in kinds:
        try:
            return int(text)
        except ValueError:
            raise InputError(path, field, f"{text!r} is not a whole number",
                             _fix("integer", spec)) from None
    if "boolean" in kinds:
        if text.lower() not in _BOOLEAN:
            raise InputError(path, field, f"{text!r} is not true or false", _fix("boolean", spec))
        return _BOOLEAN[text.lower()]
    return text


def _rows(path):
    """``(line number, cells)`` of every line of the sheet that is not empty or a comment."""
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise InputError(path, None, "not a UTF-8 text file",
                         "save the sheet as tab-separated UTF-8 text") from None
    lines = [(number, line) for number, line in enumerate(text.splitlines(), start=1)
             if line.strip() and not line.lstrip().startswith("#")]
    cells = csv.reader([line for _, line in lines], delimiter="\t")
    return [(number, [cell.strip() for cell in row]) for (number, _), row in zip(lines, cells)]


def _check_header(path, header, schema):
    columns = schema["properties"]
    if len(header) == 1 and (" " in header[0] or "," in header[0]):
        raise InputError(path, "header", "one column only: the columns are not tab-separated",
                         "separate the columns (and the cells) with tabs")
    for name in header:
        if name not in columns:
            raise InputError(path, name, "unknown column", "allowed columns: " + ", ".join(columns))
        if header.count(name) > 1:
            raise InputError(path, name, "column given twice", "keep one column of each name")
    missing = [name for name in schema["required"] if name not in header]
    if missing:
        raise InputError(path, ", ".join(missing), "column missing",
                         "add it to the header row (tab-separated); required columns: "
                         + ", ".join(schema["required"]))


def _sample(path, number, header, cells, schema, validator):
    """One row as a sample description, every column at its value or default."""
    if len(cells) > len(header):
        raise InputError(path, f"line {number}", f"{len(cells)} cells for {len(header)} columns",
                         "separate the cells with tabs, one per column of the header")
    row = {}
    for name, text in zip(header, cells):
        value = _value(path, f"{name} (line {number})", text, schema["properties"][name])
        if value is not None:
            row[name] = value
    random = row.get("image") == RANDOM_IMAGE
    for name in schema["required"]:
        if name not in row and not (random and name == "pixel_size_mm"):
            raise InputError(path, f"{name} (line {number})", "empty",
                             "fill in every required column: " + ", ".join(schema["required"]))
    if random and "pixel_size_mm" in row:
        raise InputError(path, f"pixel_size_mm (line {number})",
                         f"given for image {RANDOM_IMAGE} (a packing, no pixels)",
                         "leave the cell empty")
    for name, spec in schema["properties"].items():
        row.setdefault(name, copy.deepcopy(spec.get("default")))
    errors = sorted(validator.iter_errors(row), key=lambda e: list(e.absolute_path))
    if errors:
        error = errors[0]
        name = error.absolute_path[0] if error.absolute_path else "row"
        raise InputError(path, f"{name} (line {number})", error.message,
                         _fix(error.validator, error.schema))
    return row


def read_samples(path, root=".") -> dict:
    """Read and check a samples sheet.

    Parameters
    ----------
    path : path-like
        The TSV sheet (``config/samples.tsv``).
    root : path-like
        The folder relative image paths start from: the workflow's working directory.

    Returns
    -------
    dict of str to dict
        Per sample name, in the sheet's order, its description: ``name``, ``image`` (as
        written), ``slice``, ``series`` (the sample's name when the cell is empty),
        ``pixel_size_mm`` (None for a random mesostructure), ``pixel_size_is_assumption``,
        ``source``, ``licence``, ``random`` (whether ``image`` is :data:`RANDOM_IMAGE`),
        ``config`` (the sample's own configuration file, or None) and, where the row has
        one, ``note``.

    Raises
    ------
    InputError
        For a sheet that is missing or has no rows, a missing or unknown column, a cell that
        is not of its column's type or out of its bounds, a duplicate sample name, or an
        image that does not exist.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(path, None, "samples sheet not found",
                         "set `samples:` in the config to a tab-separated sheet "
                         "(config/samples.tsv)")
    schema = load_sheet_schema()
    validator = jsonschema.Draft202012Validator(schema)
    rows = _rows(path)
    if not rows:
        raise InputError(path, None, "empty", "write a header row, then one row per CT slice")
    (_, header), rows = rows[0], rows[1:]
    _check_header(path, header, schema)
    if not rows:
        raise InputError(path, None, "no sample rows", "add one row per CT slice under the header")
    samples, lines = {}, {}
    for number, cells in rows:
        row = _sample(path, number, header, cells, schema, validator)
        name = row["sample"]
        if name in samples:
            raise InputError(path, f"sample (line {number})",
                             f"{name!r} already names the sample of line {lines[name]}",
                             "give every row its own sample name")
        for column in ("image", "config"):
            given = row[column]
            if given is None or (column == "image" and given == RANDOM_IMAGE):
                continue
            if not (Path(root) / given).is_file():
                raise InputError(path, f"{column} (line {number})",
                                 f"{given} not found (relative to {Path(root).resolve()})",
                                 f"give the path of an existing {column} file, relative to "
                                 "the workflow's working directory")
        samples[name], lines[name] = _description(row), number
    return samples


def _description(row) -> dict:
    """A row as the sample description the workflow and the report use (``note`` only when
    the row has one)."""
    description = {"name": row["sample"], "image": row["image"], "slice": row["slice"],
                   "series": row["series"] or row["sample"],
                   "pixel_size_mm": row["pixel_size_mm"],
                   "pixel_size_is_assumption": row["pixel_size_is_assumption"],
                   "source": row["source"], "licence": row["licence"],
                   "random": row["image"] == RANDOM_IMAGE, "config": row["config"]}
    if row["note"] is not None:
        description["note"] = row["note"]
    return description


def check_per_image_keys(samples, segment_cfg, source="config"):
    """Refuse a label image or strokes (:data:`PER_IMAGE_KEYS`) given for several samples.

    Parameters
    ----------
    samples : dict
        :func:`read_samples`.
    segment_cfg : dict
        The validated ``segment`` section.
    source : str
        Where the configuration came from, for the error message.

    Raises
    ------
    InputError
        When ``segment.labels`` or ``segment.strokes`` is set and the sheet has more than
        one sample: each is drawn on one image.
    """
    for key in PER_IMAGE_KEYS:
        if segment_cfg.get(key) and len(samples) > 1:
            raise InputError(source, f"segment.{key}",
                             f"one file drawn on one image for the {len(samples)} samples "
                             f"{', '.join(samples)}",
                             "run it with a samples sheet of that one image, then segment the "
                             "others with the model it trained (segment.model)")
