"""Configuration: one YAML file, validated against one JSON Schema, defaults filled in.

The schema (``config.schema.yaml`` in this package, linked from
``workflow/schemas/``) types every key, gives its description, default and
bounds, and rejects unknown keys.  The same validation runs when the Snakemake
workflow starts and when a ``ctdem <verb> --config FILE`` command starts.
"""

from __future__ import annotations

import copy
import math
from importlib import resources
from pathlib import Path
from typing import Mapping

import jsonschema
import yaml

from ctdem.errors import InputError

__all__ = ["load_schema", "validate_config", "load_config", "overlay_config", "defaults",
           "STUDY_KEYS"]


def load_schema() -> dict:
    """The configuration schema as a dict."""
    text = resources.files("ctdem").joinpath("config.schema.yaml").read_text()
    return yaml.safe_load(text)


def _with_defaults(validator_class):
    validate_properties = validator_class.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for name, subschema in properties.items():
                if "default" in subschema and name not in instance:
                    instance[name] = copy.deepcopy(subschema["default"])
        yield from validate_properties(validator, properties, instance, schema)

    return jsonschema.validators.extend(validator_class, {"properties": set_defaults})


_Validator = _with_defaults(jsonschema.Draft202012Validator)


def validate_config(config: Mapping, source="config") -> dict:
    """Validate a configuration and fill in every default.

    Parameters
    ----------
    config : mapping
        The configuration as read from YAML (possibly partial).
    source : str or path-like
        Where it came from, for the error message.

    Returns
    -------
    dict
        A new dict with all defaults set.

    Raises
    ------
    InputError
        Naming the first offending key, what is wrong and the allowed values.
    """
    filled = copy.deepcopy(dict(config))
    _check_finite(filled, source)
    validator = _Validator(load_schema())
    # Two passes: the first fills nested defaults, the second reports errors on the filled tree.
    for _ in validator.iter_errors(filled):
        pass
    errors = sorted(validator.iter_errors(filled), key=lambda e: list(e.absolute_path))
    if errors:
        error = errors[0]
        key = ".".join(str(p) for p in error.absolute_path) or "(top level)"
        raise InputError(source, key, error.message, _fix_hint(error))
    return filled


def _check_finite(value, source, key=""):
    """Refuse NaN and infinity anywhere in a configuration (YAML reads ``.nan``, ``.inf``)."""
    if isinstance(value, Mapping):
        for name, item in value.items():
            _check_finite(item, source, f"{key}.{name}" if key else str(name))
    elif isinstance(value, (list, tuple)):
        for index, item in enumerate(value):
            _check_finite(item, source, f"{key}[{index}]")
    elif isinstance(value, float) and not math.isfinite(value):
        raise InputError(source, key, f"{value!r} is not a finite number", "give a finite value")


def _fix_hint(error) -> str:
    schema = error.schema if isinstance(error.schema, dict) else {}
    if error.validator == "additionalProperties":
        allowed = sorted(schema.get("properties", {}))
        return "allowed keys: " + ", ".join(allowed)
    bounds = {k: schema[k] for k in ("minimum", "maximum", "exclusiveMinimum",
                                     "exclusiveMaximum", "enum", "type") if k in schema}
    if bounds:
        return "allowed: " + ", ".join(f"{k} {v}" for k, v in bounds.items())
    return "see workflow/schemas/config.schema.yaml"


def defaults() -> dict:
    """The configuration with every key at its default."""
    return validate_config({}, source="defaults")


def load_config(path=None, overrides: Mapping | None = None) -> dict:
    """Read a YAML configuration file (or none), apply overrides, validate.

    Parameters
    ----------
    path : path-like, optional
        A YAML file; ``None`` gives the defaults.
    overrides : mapping, optional
        Nested keys that replace the file's values (``{"dem": {"threads": 2}}``).

    Returns
    -------
    dict
        The validated configuration with defaults filled.
    """
    config = {}
    if path is not None:
        path = Path(path)
        config = _read_yaml(path, "check the --config path")
    if overrides:
        config = _merge(config, overrides)
    return validate_config(config, source=path or "config")


#: the keys a sample's own configuration (the samples sheet's ``config`` column) may not set:
#: they are the study's, shared by every sample
STUDY_KEYS = ("samples", "results_dir", "sweep")


def overlay_config(config: Mapping, path) -> dict:
    """A sample's configuration: ``config`` with the YAML file ``path`` merged over it.

    Parameters
    ----------
    config : mapping
        The study's validated configuration.
    path : path-like
        A YAML file of sections (``pack``, ``specimen``, ``material``, ...) whose keys replace
        the study's; mappings merge key by key, every other value (a list too) is replaced.

    Returns
    -------
    dict
        The merged configuration, validated, with defaults filled.

    Raises
    ------
    InputError
        A missing or unreadable file, a key of :data:`STUDY_KEYS`, or a merged configuration
        the schema refuses (named by the file).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "random.yaml"
    >>> _ = path.write_text("specimen: {loading: plates}")
    >>> overlay_config(defaults(), path)["specimen"]["loading"]
    'plates'
    """
    path = Path(path)
    overlay = _read_yaml(path, "give the path of a YAML file in the samples sheet's config "
                               "column, relative to the workflow's working directory")
    for key in STUDY_KEYS:
        if key in overlay:
            raise InputError(path, key, "the study's key in a sample's configuration",
                             f"set {key} in the study's config; a sample's file holds only "
                             "the sections that differ for it")
    return validate_config(_merge(config, overlay), source=path)


def _read_yaml(path: Path, missing_fix: str) -> dict:
    """The mapping of a YAML file; one-line errors for a missing, invalid or non-mapping file."""
    if not path.is_file():
        raise InputError(path, None, "config file not found", missing_fix)
    try:
        config = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as exc:
        raise InputError(path, None, f"not valid YAML ({exc.__class__.__name__})",
                         "fix the YAML syntax") from None
    if not isinstance(config, dict):
        raise InputError(path, None, "top level is not a mapping", "write key: value pairs")
    return config


def _merge(base: Mapping, update: Mapping) -> dict:
    merged = copy.deepcopy(dict(base))
    for key, value in update.items():
        if isinstance(value, Mapping) and isinstance(merged.get(key), Mapping):
            merged[key] = _merge(merged[key], value)
        else:
            merged[key] = copy.deepcopy(value)
    return merged


_SAMPLE_KEYS = {"name", "image", "pixel_size_mm", "pixel_size_is_assumption", "pixel_size_note",
                "slice", "source", "licence"}


def load_sample(path) -> dict:
    """Read a sample description (``data/sample/sample.yaml``).

    Parameters
    ----------
    path : path-like
        YAML with ``name``, ``image`` (relative to the YAML's folder), ``pixel_size_mm``,
        ``slice`` (``null`` for a 2-D image) and the free-text ``source``, ``licence``,
        ``pixel_size_is_assumption``, ``pixel_size_note``.

    Returns
    -------
    dict
        The description with ``image`` resolved to a path string.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(path, None, "sample description not found", "set `sample:` in the config")
    sample = yaml.safe_load(path.read_text()) or {}
    unknown = set(sample) - _SAMPLE_KEYS
    if unknown:
        raise InputError(path, sorted(unknown)[0], "unknown key",
                         "allowed keys: " + ", ".join(sorted(_SAMPLE_KEYS)))
    for key in ("name", "image", "pixel_size_mm"):
        if key not in sample:
            raise InputError(path, key, "missing", f"add `{key}:` to the sample description")
    size = sample["pixel_size_mm"]
    if not isinstance(size, (int, float)) or isinstance(size, bool) or not size > 0:
        raise InputError(path, "pixel_size_mm", f"must be a positive number, got {size!r}",
                         "give the pixel size in mm")
    sample["image"] = str(path.parent / sample["image"])
    sample.setdefault("slice", None)
    return sample
