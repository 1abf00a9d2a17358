"""The report names each spare and the test it stands in for, and shows every test."""

from types import SimpleNamespace

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402
from matplotlib.backends.backend_pdf import PdfPages  # noqa: E402

from ctdem.config import defaults, validate_config  # noqa: E402
from ctdem.report.inputs import Specimen, fit_note, stand_ins  # noqa: E402
from ctdem.report.pdf import REPLICATES_PER_PAGE, replicates_page  # noqa: E402


def _spec(name, D_mm, mode):
    metrics = {"specimen": name, "D_mm": D_mm, "complete": True, "stop_reason": "P below",
               "failure_mode": mode, "quasi_static": True, "sigma_max_MPa": 1.5}
    return Specimen(name, metrics)


def test_the_fit_note_names_the_spare_of_each_test_left_out():
    config = defaults()
    config["specimen"].update(diameters_mm=[30], replicates=3, spares=2)
    config = validate_config(config)
    specs = [_spec("D30_a000_s0", 30, "central_split"), _spec("D30_a060_s0", 30, "mixed"),
             _spec("D30_a120_s0", 30, "central_split"), _spec("D30_a060_s1", 30, "mixed"),
             _spec("D30_a060_s2", 30, "central_split")]
    spares = stand_ins(specs, config)
    assert spares == {"D30_a060_s0": "D30_a060_s1", "D30_a060_s1": "D30_a060_s2"}
    note = fit_note(specs, None, spares)
    assert "D30_a060_s0 (mixed), D30_a060_s1 (mixed)" in note
    assert note.endswith("Spares (specimen.spares) stand in for them: D30_a060_s1 for "
                         "D30_a060_s0, D30_a060_s2 for D30_a060_s1.")
    # a spare that was planned but is not among the report's specimens is not named
    assert stand_ins(specs[:4], config) == {"D30_a060_s0": "D30_a060_s1"}
    # without spares in the configuration, none
    config["specimen"]["spares"] = 0
    assert stand_ins(specs, config) == {}


def test_the_every_replicate_table_takes_eight_specimens_to_a_page(tmp_path):
    pdfium = pytest.importorskip("pypdfium2")
    names = [f"D30_a{a:03d}_s0" for a in range(0, 165, 15)]  # 11 specimens
    table = pd.DataFrame({"specimen": names, "D_mm": 30.0, "stop_reason": "P below",
                          "sigma_max_MPa": np.linspace(1.2, 1.6, len(names))})
    report = SimpleNamespace(specs=[SimpleNamespace(label=n, complete=True) for n in names])
    path = tmp_path / "every.pdf"
    with PdfPages(path) as pdf:
        replicates_page(pdf, report, {"size_effect": table})
    pages = [" ".join(page.get_textpage().get_text_range().split())
             for page in pdfium.PdfDocument(str(path))]
    assert len(pages) == 2 == -(-len(names) // REPLICATES_PER_PAGE)
    assert "every replicate (1 of 2)" in pages[0] and "every replicate (2 of 2)" in pages[1]
    assert all(name in pages[k // REPLICATES_PER_PAGE] for k, name in enumerate(names))
    assert names[REPLICATES_PER_PAGE] not in pages[0]
