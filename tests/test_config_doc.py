"""config/README.md describes every configuration key: it is the schema, rendered."""

from pathlib import Path

from ctdem.config import defaults
from ctdem.config_doc import markdown

ROOT = Path(__file__).resolve().parents[1]


def test_config_readme_is_the_schema_rendered():
    text = (ROOT / "config" / "README.md").read_text()
    assert text == markdown(), ("config/README.md is stale: regenerate it with "
                                "python -m ctdem.config_doc > config/README.md")


def test_every_key_of_the_defaults_has_a_row():
    text = markdown()

    def keys(section, prefix=""):
        for name, value in section.items():
            yield prefix, name
            if isinstance(value, dict):
                yield from keys(value, f"{prefix}.{name}" if prefix else name)

    for prefix, name in keys(defaults()):
        heading = f"## `{prefix}`" if prefix else "## Top level"
        block = text.split(heading + "\n", 1)[1].split("\n## ", 1)[0]
        assert f"| `{name}` |" in block, f"{prefix}.{name}"


def test_a_constructed_schema_renders_type_default_bounds_and_nesting():
    schema = {"description": "d", "properties": {
        "n": {"type": "integer", "minimum": 1, "maximum": 9, "default": 3, "description": "a | b"},
        "s": {"type": "object", "description": "sub", "properties": {
            "k": {"type": "string", "enum": ["x", "y"], "default": "x"}}}}}
    text = markdown(schema)
    assert "| `n` | integer | `3` | >= 1; <= 9 | a \\| b |" in text
    assert "| `s` | section | | | see `s` below |" in text
    assert "## `s`\n\nsub\n" in text and "| `k` | one of `x`, `y` | `\"x\"` |" in text


def test_every_column_of_the_samples_sheet_has_a_row():
    from ctdem.formats.samples_sheet import load_sheet_schema

    sheet = load_sheet_schema()
    block = markdown().split("## Samples sheet (`samples`)\n", 1)[1]
    for name in sheet["properties"]:
        row = next(line for line in block.splitlines() if line.startswith(f"| `{name}` |"))
        assert ("| required |" in row) == (name in sheet["required"]), name
