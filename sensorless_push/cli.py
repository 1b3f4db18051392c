"""The ``sensorless-push`` command line: demo, evaluate, reproduce, calibrate, compare, report,
robustness.

Every sub-command is a module of :mod:`sensorless_push.commands` (``NAME``, ``HELP``,
``add_parser`` and ``run``), imported here by name. The modules import nothing heavy at
start-up: only the sub-command being run builds its full parser (and imports numpy, gymnasium
and the floors below), so ``sensorless-push --help`` answers at once and every sub-command is
listed on a core install; one whose extra is missing says so in one line and exits 2.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterable, Sequence

from sensorless_push.commands import (
    calibrate,
    compare,
    demo,
    evaluate,
    report,
    reproduce,
    robustness,
)
from sensorless_push.commands._common import (
    HelpFormatter,
    MissingExtra,
    Parser,
    UsageError,
    extra_of,
)

COMMANDS = (demo, evaluate, reproduce, calibrate, compare, report, robustness)
DESCRIPTION = (
    "Sensorless pushing: a disc robot pushes an object along a path with no perception after "
    "the start. Run the paper's planner (demo), evaluate a policy, compare planners and "
    "learned agents, reproduce the paper's evaluation, calibrate the push model, sweep the "
    "robustness presets, or render the result documents. 'sensorless-push COMMAND --help' "
    "lists a command's options."
)


def build_parser(commands: Iterable[str] | None = None) -> argparse.ArgumentParser:
    """The argument parser; ``commands``: the sub-commands whose options are built (None:
    every one), the others listed by name and help only (nothing imported for them)."""
    full = {c.NAME for c in COMMANDS} if commands is None else set(commands)
    parser = Parser(prog="sensorless-push", description=DESCRIPTION, formatter_class=HelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for command in COMMANDS:
        if command.NAME in full:
            command.add_parser(sub)
        else:
            sub.add_parser(command.NAME, help=command.HELP, add_help=False)
    return parser


def chosen_command(argv: Sequence[str]) -> str | None:
    """The sub-command ``argv`` names (its first word that is not an option), or None."""
    return next((a for a in argv if not a.startswith("-")), None)


def main(argv: Sequence[str] | None = None) -> int:
    """Parse ``argv`` and run the sub-command; its exit code (2, after one line on stderr, for
    a bad command line or option)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    command = chosen_command(argv)
    try:
        args = build_parser([] if command is None else [command]).parse_args(argv)
    except UsageError as exc:  # one line, before anything is built
        print(exc, file=sys.stderr)
        return 2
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
