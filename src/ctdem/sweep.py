"""Sweeps: every specimen of every sample, simulated with every preset and every material set.

The ``sweep`` block of the configuration spans diameters x replicates x presets x material
sets.  ``sweep.diameters_mm`` and ``sweep.replicates`` (where given) replace
``specimen.diameters_mm`` and ``specimen.replicates``: the specimens are named by what made
them (:mod:`ctdem.specimen.replicates`, ``D45_a060_s0``) and cut once, whatever they are
simulated with.  ``sweep.presets`` and ``sweep.material_sets`` are the sweep's points, one
combination each (:func:`points`), each simulated under its own folder named by the values
that made it, ``preset~fast_material~weak-itz`` (Snakemake's ``Paramspace`` over the table of
:func:`points`, in workflow/rules/common.smk), so two sweeps never write the same file for
different settings and a rerun or a larger sweep skips what is done.  With neither presets nor
material sets there are no points: the configured ``dem`` and ``material`` are simulated, under
the sample's own folder.

The number of simulations, samples x specimens x points, is limited by
``sweep.max_simulations`` (:func:`check_sweep`).  Only the standard library and
:mod:`ctdem.config` are imported: the workflow calls this while Snakemake parses the DAG.
"""

from __future__ import annotations

import copy

import yaml

from ctdem.config import validate_config
from ctdem.costs import PRESETS_FILE
from ctdem.errors import InputError
from ctdem.specimen.replicates import specimen_names

__all__ = ["NO_PRESET", "COLUMNS", "specimen_config", "points", "point_config", "check_sweep",
           "check_sample_configs"]

#: The value of ``sweep.presets`` that simulates the configured ``dem`` keys, no preset.
NO_PRESET = "none"
#: The sweep's point columns: their ``sweep`` key and the name a point's folder gives them.
COLUMNS = {"presets": "preset", "material_sets": "material"}


def specimen_config(config) -> dict:
    """``config`` with ``specimen.diameters_mm`` and ``.replicates`` taken from ``sweep``
    where it gives them, and no ``specimen.spares`` when it has points (each point tests the
    same specimens): the configuration :func:`ctdem.specimen.replicates.specimen_names`
    names the sweep's specimens from."""
    sweep = config["sweep"]
    spec_cfg = dict(config["specimen"])
    for key in ("diameters_mm", "replicates"):
        if sweep[key] is not None:
            spec_cfg[key] = copy.deepcopy(sweep[key])
    if points(config):
        spec_cfg["spares"] = 0
    return {**config, "specimen": spec_cfg}


def points(config) -> list[dict]:
    """The sweep's points: one dict per combination of its presets and material sets, each
    with a key per swept column of :data:`COLUMNS` (``preset``, ``material``), in the order
    of the lists, the last column fastest; empty when neither is swept."""
    sweep = config["sweep"]
    combos = [{}]
    for key, column in COLUMNS.items():
        if sweep[key] is not None:
            combos = [{**combo, column: value} for combo in combos for value in sweep[key]]
    return combos if combos != [{}] else []


def point_config(config, point) -> dict:
    """The configuration one point is simulated with: ``dem.preset`` set to its preset
    (:data:`NO_PRESET`: none), its material set over ``material``, validated.

    Raises
    ------
    InputError
        For a material set with a key or value that ``material`` does not allow, named as
        ``sweep.material_sets.<name>.<key>``.
    """
    result = copy.deepcopy(dict(config))
    if "preset" in point:
        result["dem"]["preset"] = None if point["preset"] == NO_PRESET else point["preset"]
        _refuse_preset(result["dem"]["preset"])
    if "material" in point:
        name = point["material"]
        overrides = config["sweep"]["material_sets"][name]
        try:
            material = validate_config({"material": {**config["material"], **overrides}},
                                       source="sweep")["material"]
        except InputError as error:
            key = str(error.field).removeprefix("material").lstrip(".")
            raise InputError(None, f"sweep.material_sets.{name}" + (f".{key}" if key else ""),
                             error.problem, error.fix) from None
        result["material"] = material
    return result


def _refuse_preset(name) -> None:
    """Refuse a preset that does not keep its promise on CT discs, the workflow's (the
    trade study's ``refuses`` in presets.yaml, as ``ctdem simulate`` would refuse each run)."""
    if name is None:
        return
    with open(PRESETS_FILE) as fh:
        preset = (yaml.safe_load(fh)["presets"]).get(name, {})
    refuses = preset.get("refuses", [])
    if "all" in refuses or "ct" in refuses:
        raise InputError(None, "sweep.presets", f"preset {name!r} does not keep its promise "
                         "on CT discs (src/ctdem/dem/presets.yaml, BENCHMARKS.md trade)",
                         "sweep the presets it lists as kept on ct, or none")


def check_sweep(config, samples, source="config") -> list[dict]:
    """Check the sweep and return the configuration of each point.

    Parameters
    ----------
    config : dict
        The validated configuration.
    samples : int
        How many samples the sweep runs on (rows of the samples sheet).
    source : str
        Where the configuration came from, for the error message.

    Returns
    -------
    list of dict
        The configuration of each point (:func:`point_config`), in :func:`points`' order;
        empty when nothing is swept.

    Raises
    ------
    InputError
        When samples x specimens x points exceeds ``sweep.max_simulations``, a material
        set is not a valid ``material`` section, or a preset does not keep its promise on
        CT discs.
    """
    names = specimen_names(specimen_config(config))
    combos = points(config)
    total = samples * len(names) * max(1, len(combos))
    limit = config["sweep"]["max_simulations"]
    if total > limit:
        factors = [f"{samples} sample{'' if samples == 1 else 's'}", f"{len(names)} specimens"]
        factors += [f"{len(config['sweep'][key])} {key.replace('_', ' ')}"
                    for key in COLUMNS if config["sweep"][key] is not None]
        raise InputError(source, "sweep.max_simulations",
                         f"{' x '.join(factors)} = {total} simulations, above the limit {limit}",
                         "sweep fewer values, or raise sweep.max_simulations")
    try:
        return [point_config(config, point) for point in combos]
    except InputError as error:
        raise InputError(source, error.field, error.problem, error.fix) from None


def check_sample_configs(config, samples, source="config") -> None:
    """Refuse a sweep over samples that have their own configuration files.

    Parameters
    ----------
    config : dict
        The validated configuration.
    samples : dict
        :func:`ctdem.formats.samples_sheet.read_samples`.
    source : str
        Where the configuration came from, for the error message.

    Raises
    ------
    InputError
        When something is swept and a sample names a ``config`` file: a point's preset and
        material set would then override, or be overridden by, that sample's own sections.
    """
    own = [name for name, sample in samples.items() if sample["config"]]
    if points(config) and own:
        raise InputError(source, "sweep", f"a sweep, yet sample {own[0]} has its own config "
                         "file (samples sheet, config column)",
                         "sweep a samples sheet without config files, or run without a sweep")

