"""The configuration schema documents every key: type, description, default, bounds."""

import pytest
import yaml

from ctdem.config import defaults, load_schema, validate_config
from ctdem.errors import InputError


def _leaves(schema, path=()):
    """Every property of the schema with its dotted path, objects included."""
    for name, sub in schema.get("properties", {}).items():
        yield path + (name,), sub
        yield from _leaves(sub, path + (name,))
        items = sub.get("items")
        if isinstance(items, dict) and "properties" in items:
            yield from _leaves(items, path + (name, "[]"))


def test_every_key_has_description_default_and_type():
    missing = []
    for path, sub in _leaves(load_schema()):
        in_list = "[]" in path
        need = ("description", "type") if in_list else ("description", "default")
        for key in need:
            if key not in sub and not ("anyOf" in sub or "oneOf" in sub or "enum" in sub
                                       and key == "type"):
                missing.append((".".join(path), key))
    assert missing == []


def test_every_object_rejects_unknown_keys():
    open_objects = [".".join(p) for p, sub in _leaves(load_schema())
                    if sub.get("type") == "object" and "properties" in sub
                    and sub.get("additionalProperties") is not False]
    assert open_objects == []


def test_every_plain_number_is_bounded():
    unbounded = []
    for path, sub in _leaves(load_schema()):
        types = sub.get("type")
        types = types if isinstance(types, list) else [types]
        if {"number", "integer"} & set(types):
            if not {"minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum"} & set(sub):
                unbounded.append(".".join(path))
    assert unbounded == []


def test_shipped_configs_validate():
    for name in ("config/config.yaml", "config/paper.yaml", ".test/config/config.yaml"):
        with open(name) as handle:
            validate_config(yaml.safe_load(handle), source=name)


def test_defaults_obey_their_own_bounds():
    config = defaults()
    assert validate_config(config) == config
    with pytest.raises(InputError, match="dem"):
        validate_config({"dem": {"nonexistent_knob": 1}})


@pytest.mark.parametrize("yaml_text, key", [
    ("dem: {damping: .nan}", "dem.damping"),
    ("dem: {velocity_m_s: .inf}", "dem.velocity_m_s"),
    ("specimen: {diameters_mm: [25, -.inf]}", r"specimen.diameters_mm\[1\]"),
])
def test_every_number_in_the_config_must_be_finite(yaml_text, key):
    with pytest.raises(InputError, match=f"d.yaml: {key}: .* is not a finite number"):
        validate_config(yaml.safe_load(yaml_text), source="d.yaml")
