"""Data outside the repository: ``../shared`` beside the checkout, found relative to it.

:func:`shared_file` gives a file's path there and skips the test, saying what is missing,
where it is absent (CI lays ``../shared`` beside its clone, so there the tests run).
"""

from pathlib import Path

import pytest

SHARED = Path(__file__).resolve().parents[2] / "shared"


def shared_file(relative: str) -> Path:
    """The path of ``../shared/<relative>`` beside the checkout; skip the test without it."""
    path = SHARED / relative
    if not path.is_file():
        pytest.skip(f"{relative} is not in {SHARED} (the shared data folder beside the checkout)")
    return path
