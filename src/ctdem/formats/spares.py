"""RESULTS/spares/round{r}.json: the spare specimens one round of ``specimen.spares`` tests.

One JSON object: ``round`` (1, 2, ...), ``spares`` (the names of the spares this round
tests, in the order they are spent; empty when the round needs none, which ends the
rounds) and ``replaces`` (``{spare: test}``, the test each spare stands in for).  The
workflow reads it while it builds the DAG (:mod:`ctdem.specimen.spares` plans the round), so
reading needs the standard library only.
"""

from __future__ import annotations

import json
from pathlib import Path

from ctdem.errors import InputError

__all__ = ["write_spares", "read_spares"]


def write_spares(path, round_number, pairs) -> None:
    """Write round ``round_number``'s spares, ``pairs`` = ``[(test, spare), ...]``, at once
    (:func:`ctdem.formats.hdf5.atomic_path`)."""
    from ctdem.formats.hdf5 import atomic_path

    document = {"round": int(round_number), "spares": [spare for _, spare in pairs],
                "replaces": {spare: test for test, spare in pairs}}
    with atomic_path(path) as tmp:
        Path(tmp).write_text(json.dumps(document, indent=1) + "\n")


def read_spares(path) -> dict:
    """The round's object (keys ``round``, ``spares``, ``replaces``).

    Raises
    ------
    InputError
        For a file that is not such an object.
    """
    try:
        document = json.loads(Path(path).read_text())
    except (OSError, ValueError) as error:
        raise InputError(path, "spares", f"cannot be read ({error})",
                         "delete it and rerun: the workflow writes it again") from None
    if not isinstance(document, dict) or not {"round", "spares", "replaces"} <= set(document):
        raise InputError(path, "spares", "is not a round of spares",
                         "delete it and rerun: the workflow writes it again")
    return document
