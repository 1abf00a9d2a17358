"""config/README.md, every configuration key described, generated from the schema.

The schema (``config.schema.yaml``) is the one place a key's type, default, bounds and meaning
are written, and ``samples.schema.yaml`` the one place of the samples sheet's columns; this
module renders both as Markdown so the description a user reads cannot drift from what the
workflow accepts (``tests/test_config_doc.py`` compares the file with it).

    python -m ctdem.config_doc > config/README.md
"""

from __future__ import annotations

import json

from ctdem.config import load_schema
from ctdem.formats.samples_sheet import load_sheet_schema

__all__ = ["markdown"]

#: The schema's bound keywords and how a table cell writes them.
_BOUNDS = (("minimum", ">= {}"), ("exclusiveMinimum", "> {}"), ("maximum", "<= {}"),
           ("exclusiveMaximum", "< {}"), ("minItems", "at least {} items"),
           ("maxItems", "at most {} items"))


def _cell(text) -> str:
    """``text`` on one line of a Markdown table cell."""
    return " ".join(str(text).split()).replace("|", "\\|")


def _type(spec) -> str:
    kind = spec.get("type", "")
    kinds = kind if isinstance(kind, list) else [kind]
    if "enum" in spec:
        return "one of " + ", ".join(f"`{value}`" for value in spec["enum"])
    return " or ".join(k for k in kinds if k)


def _bounds(spec) -> str:
    items = spec.get("items", {}) if isinstance(spec.get("items"), dict) else {}
    parts = [form.format(spec[key]) for key, form in _BOUNDS if key in spec]
    parts += ["items " + form.format(items[key]) for key, form in _BOUNDS if key in items]
    return "; ".join(parts)


def _default(spec) -> str:
    if "default" not in spec:
        return ""
    return f"`{json.dumps(spec['default'])}`"


def _section(lines, path, spec):
    """The table of the keys of the object ``spec`` at ``path``, then its nested objects."""
    lines += [f"## `{path}`" if path else "## Top level", ""]
    if path and spec.get("description"):
        lines += [_cell(spec["description"]), ""]
    rows, nested = [], []
    for name, sub in spec.get("properties", {}).items():
        key = f"{path}.{name}" if path else name
        if sub.get("type") == "object" and "properties" in sub:
            nested.append((key, sub))
            rows.append(f"| `{name}` | section | | | see `{key}` below |")
            continue
        rows.append(f"| `{name}` | {_cell(_type(sub))} | {_cell(_default(sub))} | "
                    f"{_cell(_bounds(sub))} | {_cell(sub.get('description', ''))} |")
    lines += ["| key | type | default | bounds | meaning |", "|---|---|---|---|---|", *rows, ""]
    for key, sub in nested:
        _section(lines, key, sub)


def _sheet_section(lines, sheet):
    """The table of the samples sheet's columns (``sheet``: its schema)."""
    lines += ["## Samples sheet (`samples`)", "", _cell(sheet.get("description", "")), "",
              "| column | type | default | bounds | meaning |", "|---|---|---|---|---|"]
    for name, spec in sheet["properties"].items():
        default = "required" if name in sheet.get("required", ()) else _default(spec)
        lines.append(f"| `{name}` | {_cell(_type(spec))} | {_cell(default)} | "
                     f"{_cell(_bounds(spec))} | {_cell(spec.get('description', ''))} |")
    lines.append("")


def markdown(schema=None, sheet=None) -> str:
    """config/README.md from the configuration ``schema`` and the samples ``sheet`` schema
    (default: ctdem's own)."""
    schema = load_schema() if schema is None else schema
    sheet = load_sheet_schema() if sheet is None else sheet
    lines = ["# Configuration keys", "",
             "Generated from `src/ctdem/config.schema.yaml` (linked as "
             "`workflow/schemas/config.schema.yaml`) by `python -m ctdem.config_doc > "
             "config/README.md`; do not edit by hand. "
             + _cell(schema.get("description", "")), "",
             "`config/config.yaml` is the default run, `config/paper.yaml` the paper's study; a "
             "key left out takes its default, an unknown key is refused.", ""]
    _section(lines, "", schema)
    _sheet_section(lines, sheet)
    return "\n".join(lines).rstrip() + "\n"


if __name__ == "__main__":  # pragma: no cover
    print(markdown(), end="")
