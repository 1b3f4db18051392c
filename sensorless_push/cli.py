"""The ``sensorless-push`` command line: demo, evaluate, reproduce, calibrate, compare, report,
robustness.

Every sub-command is a module of :mod:`sensorless_push.commands` (``add_parser`` and ``run``),
imported here by name. None imports torch or stable-baselines3 at start-up, so every
sub-command is listed on a core install; one whose extra is missing says so in one line and
exits 2.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from sensorless_push.commands import (
    calibrate,
    compare,
    demo,
    evaluate,
    report,
    reproduce,
    robustness,
)
from sensorless_push.commands._common import MissingExtra, extra_of

COMMANDS = (demo, evaluate, reproduce, calibrate, compare, report, robustness)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every sub-command."""
    parser = argparse.ArgumentParser(prog="sensorless-push", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    for command in COMMANDS:
        command.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Parse ``argv`` and run the sub-command; its exit code."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except MissingExtra as exc:
        print(exc, file=sys.stderr)
        return 2
    except ModuleNotFoundError as exc:  # an extra's module imported deeper down
        extra = extra_of(exc)
        if extra is None:
            raise
        print(MissingExtra(f"sensorless-push {args.command}", extra), file=sys.stderr)
        return 2
    except ValueError as exc:  # bad task parameters: say which, without a traceback
        print(f"sensorless-push: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
