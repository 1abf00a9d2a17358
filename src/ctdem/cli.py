"""The ``ctdem`` command line: one verb per pipeline stage.

Each verb is registered by a small ``_add_<verb>`` function below that declares
its arguments and the function it runs.  Stage code is imported lazily, so
``ctdem --help`` stays fast.  Bad input (:class:`ctdem.errors.InputError`) is
printed as one line on stderr and exits with code 2.
"""

from __future__ import annotations

import argparse
import logging
import sys

from ctdem import __version__
from ctdem.errors import InputError

__all__ = ["main", "build_parser"]


def _add_config_option(parser):
    parser.add_argument("--config", metavar="FILE", default=None,
                        help="YAML configuration (defaults for every missing key)")


VERBS = []  # the _add_<verb> functions, in the order the pipeline runs them


def verb(function):
    """Register an ``_add_<verb>(subparsers)`` function."""
    VERBS.append(function)
    return function


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every registered verb."""
    parser = argparse.ArgumentParser(
        prog="ctdem",
        description="From a micro-CT slice of concrete to a DEM size-effect report.")
    parser.add_argument("--version", action="version", version=f"ctdem {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="log debug messages")
    subparsers = parser.add_subparsers(dest="verb", metavar="VERB", required=True)
    for add in VERBS:
        add(subparsers)
    return parser


def main(argv=None) -> int:
    """Run ``ctdem`` with ``argv``; return the exit code."""
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.DEBUG if args.verbose else logging.INFO,
                        format="%(levelname)s %(name)s: %(message)s", stream=sys.stderr)
    try:
        args.run(args)
    except InputError as error:
        print(f"ctdem {args.verb}: error: {error}", file=sys.stderr)
        return 2
    return 0


# --- verbs ------------------------------------------------------------------------------
# Each stage adds its own block here: a decorated _add_<verb> and the _run_<verb> it calls.


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
