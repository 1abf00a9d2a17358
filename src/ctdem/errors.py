"""The one exception type that reaches users as a one-line message and exit code 2."""

from __future__ import annotations

import os

__all__ = ["InputError"]


class InputError(Exception):
    """Bad input: names the file, the field and the fix.

    Parameters
    ----------
    path : str or os.PathLike or None
        The file the problem was found in (``None`` when it is not about a file).
    field : str or None
        The dataset, column, key or option that is wrong.
    problem : str
        What is wrong, in a few words.
    fix : str, optional
        What the user should do instead.

    Examples
    --------
    >>> str(InputError("a.h5", "/phase", "dataset missing", "run `ctdem segment` first"))
    'a.h5: /phase: dataset missing; run `ctdem segment` first'
    """

    def __init__(self, path, field, problem, fix=None):
        self.path = None if path is None else os.fspath(path)
        self.field = field
        self.problem = problem
        self.fix = fix
        parts = [p for p in (self.path, field, problem) if p]
        message = ": ".join(parts)
        if fix:
            message += f"; {fix}"
        super().__init__(message)
