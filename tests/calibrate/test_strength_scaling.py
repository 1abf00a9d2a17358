"""benchmarks/strength_scaling.py scales the bond strengths and nothing else."""

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))

import strength_scaling  # noqa: E402

from ctdem.config import load_config  # noqa: E402


def test_a_factor_scales_the_bond_strengths_of_matrix_and_itz_only():
    path = ROOT / "config" / "paper.yaml"
    base, scaled = load_config(path), strength_scaling.scaled_config(path, 2.2)
    for key in strength_scaling.STRENGTH_KEYS:
        assert scaled["material"][key] == pytest.approx(2.2 * base["material"][key], rel=1e-15)
    others = {k: v for k, v in base["material"].items()
              if k not in strength_scaling.STRENGTH_KEYS}
    assert others == {k: scaled["material"][k] for k in others}
    assert {k: v for k, v in base.items() if k != "material"} \
        == {k: v for k, v in scaled.items() if k != "material"}


def test_the_bond_capacity_rule_is_replaced_only_where_given():
    path = ROOT / "config" / "paper.yaml"
    assert strength_scaling.scaled_config(path, 1.0)["material"]["bond_capacity"] \
        == load_config(path)["material"]["bond_capacity"]
    assert strength_scaling.scaled_config(path, 1.0, "radius_mean_squared")["material"][
        "bond_capacity"] == "radius_mean_squared"
