"""Reference numbers to compare a study with (``report.reference_csv``): a small CSV.

Columns: ``quantity`` (a name of :data:`ctdem.report.reference.QUANTITIES`, or
``sigma_max_drop_percent`` for the drop of sigma_max between two diameters), ``D_mm`` (the
diameter, mm), ``D_to_mm`` (the second diameter of a drop; empty otherwise), ``value`` (in the
quantity's unit) and ``source`` (where the number comes from).  Lines starting with ``#``
are comments.  A bad file raises :class:`~ctdem.errors.InputError` naming the file, the
line and the column.
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from ctdem.errors import InputError

__all__ = ["COLUMNS", "read_reference"]

#: The columns, in order.
COLUMNS = ("quantity", "D_mm", "D_to_mm", "value", "source")


def read_reference(path, quantities, drop) -> pd.DataFrame:
    """Read and check a reference CSV.

    Parameters
    ----------
    path : path-like
    quantities : iterable of str
        The quantity names allowed besides ``drop``.
    drop : str
        The name of a drop between two diameters (which needs ``D_to_mm``).

    Returns
    -------
    pandas.DataFrame
        The columns of :data:`COLUMNS`; ``D_to_mm`` NaN but for a drop.

    Raises
    ------
    InputError
        A missing or unreadable file, a missing column, an unknown quantity, a diameter or
        value that is not a positive (for a value: finite) number, a drop without
        ``D_to_mm``.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(path, "report.reference_csv", "file not found",
                         "give a CSV of quantity, D_mm, D_to_mm, value, source, or null")
    try:
        table = pd.read_csv(path, comment="#", dtype={"quantity": str, "source": str})
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputError(path, None, f"not a readable CSV ({exc.__class__.__name__})",
                         "write the columns " + ", ".join(COLUMNS)) from None
    missing = [c for c in COLUMNS if c not in table.columns]
    if missing:
        raise InputError(path, missing[0], "column missing",
                         "write the columns " + ", ".join(COLUMNS))
    allowed = set(quantities) | {drop}
    for line, row in zip(range(2, len(table) + 2), table.itertuples(index=False)):
        where = f"(row {line})"
        if row.quantity not in allowed:
            raise InputError(path, f"quantity {where}", f"{row.quantity!r} is unknown",
                             "use one of " + ", ".join(sorted(allowed)))
        for column in ("D_mm", "value") + (("D_to_mm",) if row.quantity == drop else ()):
            value = pd.to_numeric(getattr(row, column), errors="coerce")
            if not (math.isfinite(value) and (value > 0 or column == "value")):
                raise InputError(path, f"{column} {where}", f"{getattr(row, column)!r} is not "
                                 + ("a finite number" if column == "value"
                                    else "a positive number of mm"), "give a number")
    table = table[list(COLUMNS)].copy()
    for column in ("D_mm", "D_to_mm", "value"):
        table[column] = pd.to_numeric(table[column], errors="coerce").astype(float)
    return table
