"""A run whose bonds are not the paper's T min(R)^2 is named on the report's first page."""

import json

import pypdfium2 as pdfium

import ctdem.report
from ctdem.config import defaults
from simfactory import analysed_specimens


def test_a_run_of_another_rule_is_named_and_the_methods_state_every_rule(tmp_path):
    metrics = analysed_specimens(tmp_path, ((50.0, 400.0, {}), (100.0, 650.0, {}),
                                            (150.0, 800.0, {})))
    assert [json.loads(p.read_text())["bond_capacity"] for p in metrics] == [
        "radius_squared"] * 3  # make_sim's file has no attribute: the paper's law
    for path, rule in zip(metrics[1:], ("radius_length", "radius_mean_squared")):
        record = json.loads(path.read_text())
        record["bond_capacity"] = rule
        path.write_text(json.dumps(record))
    config = defaults()
    config["report"]["dpi"] = 40
    ctdem.report.run(metrics, tmp_path / "out", config)
    pdf = pdfium.PdfDocument(tmp_path / "out" / "report.pdf")
    first = " ".join(pdf[0].get_textpage().get_text_range().split())
    assert "(material.bond_capacity radius_length), not the paper's T min(R)^2: D100." in first
    assert ("(material.bond_capacity radius_mean_squared), not the paper's T min(R)^2: "
            "D150.") in first
    methods = " ".join(" ".join(pdf[k].get_textpage().get_text_range().split())
                       for k in range(1, len(pdf)))
    assert "Bond capacity. A bond breaks in tension at T min(R)^2" in methods
    assert "radius_mean_squared (T Rm^2, C Rm^2" in methods
