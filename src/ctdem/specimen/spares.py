"""Spare specimens: a test the size-effect fit cannot take is replaced by another specimen.

A laboratory that tests a disc which does not split from its centre discards the test and
tests another disc.  ``specimen.spares`` gives the workflow up to k such spares per diameter.
A spare stands in for one test the fit leaves out (not complete, not of an accepted failure
mode, or not quasi-static: :attr:`ctdem.report.inputs.Specimen.fitted`): it is loaded along
the same axis at the same centre and cut from another matrix packed around the same grains,
the first pack seed above every configured one (:func:`seed_floor`) whose specimen at that
axis and centre is not tested yet.  A spare the fit cannot take is replaced in turn.

The spares are planned in rounds (:func:`plan_spares`): round 1 replaces the configured
replicates the fit leaves out, in their order; round r + 1 the spares of round r it leaves
out, once every spare of round r is judged.  The k spares of a diameter are spent in that
order, so the plan depends on the verdicts only, never on which run ended first.

Only the standard library is imported here: the workflow plans the spares while Snakemake
builds the DAG.
"""

from __future__ import annotations

from ctdem.errors import InputError
from ctdem.specimen.replicates import (
    Replicate,
    find_replicate,
    parse_name,
    replicates_of,
    specimen_name,
    specimen_names,
)

__all__ = ["seed_floor", "spare_count", "plan_spares", "find_specimen", "replaced_by"]


def spare_count(config) -> int:
    """``specimen.spares`` of a validated configuration: spares per diameter."""
    return int(config["specimen"]["spares"])


def _replicates(config) -> list[list[Replicate]]:
    """The configured replicates, one list per diameter."""
    spec_cfg, own = config["specimen"], config["pack"]["seed"]
    return [replicates_of(spec_cfg, own, position)
            for position in range(len(spec_cfg["diameters_mm"]))]


def seed_floor(config) -> int:
    """The largest pack seed of the configuration (``pack.seed`` and every replicate's seed):
    spares are cut from the seeds above it."""
    seeds = [rep.seed for reps in _replicates(config) for rep in reps if rep.seed is not None]
    return max([int(config["pack"]["seed"]), *seeds])


def _place(rep):
    """What a spare keeps of the test it replaces: diameter, loading axis and centre."""
    return (rep.diameter_mm, rep.angle_deg, rep.center_index)


def _spare_of(rep, floor, taken) -> Replicate:
    """The spare of ``rep``: the same place, the first seed above ``floor`` not in ``taken``
    (the names of the diameter's specimens so far)."""
    seed = floor + 1
    while specimen_name(Replicate(*_place(rep), seed)) in taken:
        seed += 1
    return Replicate(*_place(rep), seed, rep.replicate)


def _plan(config, verdicts) -> list[tuple[str, str]]:
    """``(test, spare)`` of every spare :func:`plan_spares` plans, in its order."""
    k, floor = spare_count(config), seed_floor(config)
    planned = []
    for reps in _replicates(config):
        taken = {specimen_name(rep) for rep in reps}
        if any(name not in verdicts for name in taken):
            continue  # round 1 waits for every configured replicate of the diameter
        left = k
        due = [rep for rep in reps if not verdicts[specimen_name(rep)]]
        while due and left:
            spares = []
            for rep in due[:left]:
                spare = _spare_of(rep, floor, taken)
                taken.add(specimen_name(spare))
                spares.append(spare)
                planned.append((specimen_name(rep), specimen_name(spare)))
            left -= len(spares)
            if any(specimen_name(spare) not in verdicts for spare in spares):
                break
            due = [spare for spare in spares if not verdicts[specimen_name(spare)]]
    return planned


def plan_spares(config, verdicts) -> list[str]:
    """The spares the verdicts so far call for, in the order they are spent.

    Parameters
    ----------
    config : dict
        A validated configuration (``specimen``, ``pack.seed``).
    verdicts : dict
        ``{name: bool}``: whether the fit takes each specimen tested so far (a configured
        replicate or a spare); a name without a verdict is not judged yet.

    Returns
    -------
    list of str
        The names of the spares, diameter by diameter, round by round: those already judged
        (keys of ``verdicts``) and those to test next.  A diameter's round 1 is planned when
        each of its replicates has its verdict, a later round when each spare of the round
        before has.

    Examples
    --------
    >>> cfg = {"specimen": {"diameters_mm": [30], "replicates": 3, "spares": 2,
    ...        "replicate_angles_deg": None, "replicate_centers_mm": None,
    ...        "replicate_seeds": None}, "pack": {"seed": 0}}
    >>> plan_spares(cfg, {"D30_a000_s0": True, "D30_a060_s0": False, "D30_a120_s0": True})
    ['D30_a060_s1']
    >>> plan_spares(cfg, {"D30_a000_s0": True, "D30_a060_s0": False, "D30_a120_s0": True,
    ...                   "D30_a060_s1": False})
    ['D30_a060_s1', 'D30_a060_s2']
    """
    return [spare for _, spare in _plan(config, verdicts)]


def replaced_by(config, verdicts) -> dict[str, str]:
    """``{test: spare}``: the spare that stands in for each test the fit leaves out, as
    :func:`plan_spares` planned them from ``verdicts`` (the same argument)."""
    return dict(_plan(config, verdicts))


def find_specimen(config, name) -> Replicate:
    """What makes the specimen ``name`` of a validated configuration: a configured replicate,
    or a spare it can plan (at the place of a replicate of its diameter, a seed above
    :func:`seed_floor` and at most ``specimen.spares`` above it).  A spare carries the
    position of the first replicate at its place.

    Raises
    ------
    InputError
        When the configuration makes no specimen of that name.
    """
    try:
        return find_replicate(config, name)
    except InputError:
        pass
    floor, k = seed_floor(config), spare_count(config)
    try:
        wanted = parse_name(name)
    except InputError:
        wanted = None
    if wanted is not None and wanted.seed is not None and floor < wanted.seed <= floor + k:
        for reps in _replicates(config):
            for rep in reps:
                if _place(rep) == _place(wanted):
                    return Replicate(*_place(rep), wanted.seed, rep.replicate)
    spare_note = f" or a spare of them (seeds {floor + 1}-{floor + k})" if k else ""
    raise InputError(None, "specimen name", f"{name!r} is not a specimen of the configuration",
                     f"give one of {', '.join(specimen_names(config))}{spare_note}")
