"""metrics.json and metrics.csv: a round trip, and the keys docs/file-formats.md promises."""

import math
import re
from pathlib import Path

import numpy as np
import pytest

import ctdem.analysis
from ctdem.config import defaults
from ctdem.errors import InputError
from ctdem.formats.metrics import flatten, load_metrics, load_metrics_row, write_metrics
from simfactory import make_sim

DOCS = Path(__file__).resolve().parents[2] / "docs" / "file-formats.md"


def test_json_and_csv_round_trip(tmp_path):
    metrics = {"D_mm": 50.0, "particles": np.int64(812), "sigma_max_MPa": np.float64(3.25),
               "snap_back": False, "alpha_deg": math.nan, "control": "cmod",
               "alpha": {"window": (0.1, 0.4), "slope": -math.inf, "method": "fit"},
               "curves": {"P_N": [0.0, 1.5, 0.25]}}
    json_path, csv_path = write_metrics(metrics, tmp_path / "metrics.json")
    assert csv_path == tmp_path / "metrics.csv"
    back = load_metrics(json_path)
    assert back.pop("_path") == str(json_path)
    assert back == {"D_mm": 50.0, "particles": 812, "sigma_max_MPa": 3.25, "snap_back": False,
                    "alpha_deg": None, "control": "cmod",
                    "alpha": {"window": [0.1, 0.4], "slope": None, "method": "fit"},
                    "curves": {"P_N": [0.0, 1.5, 0.25]}}
    row = load_metrics_row(csv_path)
    assert row == {k: "" if v is None else str(v) for k, v in flatten(back).items()}
    assert list(row) == ["D_mm", "particles", "sigma_max_MPa", "snap_back", "alpha_deg",
                         "control", "alpha_slope", "alpha_method"]


def test_a_malformed_metrics_file_is_an_input_error(tmp_path):
    bad = tmp_path / "metrics.json"
    bad.write_text("{")
    with pytest.raises(InputError, match="not valid JSON"):
        load_metrics(bad)
    with pytest.raises(InputError, match="not found"):
        load_metrics(tmp_path / "gone.json")


def _split(text):
    """Split at the commas outside braces."""
    parts, depth, start = [], 0, 0
    for k, ch in enumerate(text):
        depth += {"{": 1, "}": -1}.get(ch, 0)
        if ch == "," and depth == 0:
            parts.append(text[start:k])
            start = k + 1
    parts.append(text[start:])
    return [p.strip() for p in parts if p.strip()]


def _expand(name):
    """``a_{b,c}`` and ``<b|c>`` to every name they stand for; ``<state>`` stays a wildcard."""
    match = re.search(r"_\{([^{}]*)\}|<([^<>]*\|[^<>]*)>", name)
    if match is None:
        return [name]
    options = (match.group(1) or match.group(2)).replace("|", ",").split(",")
    head = name[:match.start()] + ("_" if match.group(1) is not None else "")
    return [n for o in options for n in _expand(head + o.strip() + name[match.end():])]


def _parse(text):
    """The documented keys: a list of (name, children or None); a name may be a wildcard."""
    keys = []
    for item in _split(text):
        if item == "...":
            continue
        children = None
        brace = re.search(r"(?<!_)\{", item)
        if brace is not None:
            inner = item[brace.start() + 1:-1]
            item = item[:brace.start()]
            children = None if inner.strip() == "..." else _parse(inner)
        keys.extend((name, children) for name in _expand(item))
    return keys


def _documented_keys():
    section = DOCS.read_text().split("## metrics.json")[1].split("\n## ")[0]
    bullets = re.findall(r"^- .*(?:\n  .*)*", section, flags=re.M)
    spans = re.findall(r"`([^`]*)`", " ".join(" ".join(b.split()) for b in bullets))
    return [key for span in spans for key in _parse(span)]


def _missing(keys, produced, where=""):
    missing = []
    for name, children in keys:
        values = list(produced.values()) if name.startswith("<") else (
            [produced[name]] if name in produced else [])
        if not values:
            missing.append(where + name)
        for value in values if children else ():
            missing += _missing(children, value, f"{where}{name}.")
    return missing


@pytest.fixture(scope="module")
def produced(tmp_path_factory):
    root = tmp_path_factory.mktemp("metrics")
    make_sim(root / "sim.h5", D_mm=50.0, P_max=400.0)
    ctdem.analysis.run(root / "sim.h5", root / "metrics.json", defaults())
    return load_metrics(root / "metrics.json")


def test_every_documented_key_is_written(produced):
    keys = _documented_keys()
    assert len(keys) > 40
    assert _missing(keys, produced) == []


def test_every_written_key_is_documented_in_order(produced):
    documented = [name for name, _ in _documented_keys()]
    written = [k for k in produced if k != "_path"]
    assert documented == written
