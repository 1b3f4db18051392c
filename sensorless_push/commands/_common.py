"""What several sub-commands share: the parser and its help formatter, the task options, the
checks of counts and model files, and the error of a missing extra.

Nothing heavy is imported at module level (see :mod:`sensorless_push.cli`)."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any, NoReturn

#: ``--name`` -> gym.make keyword, for the task options of evaluate and demo.
TASK_OPTIONS = ("shape", "path", "step_size", "transit", "observation", "physics", "randomize")
#: What the help of every option that takes a model file says.
UNTRUSTED = "loading a model file runs code (pickle): load only files you trust"


class UsageError(Exception):
    """A bad command line, in one line (``prog: error: ...``): exit code 2."""


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one :class:`UsageError` line, not a usage block."""

    def error(self, message: str) -> NoReturn:
        """Raise :class:`UsageError` naming the bad argument."""
        raise UsageError(f"{self.prog}: error: {message} (see {self.prog} --help)")


class HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """argparse's defaults formatter, leaving alone a help that already says its default."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = action.help or ""
        if "default" in text.lower() or "%(default)" in text:
            return text
        return super()._get_help_string(action)


def new_parser(subparsers: Any, name: str, help: str) -> argparse.ArgumentParser:
    """Sub-command ``name``'s parser (one-line errors, every default shown)."""
    return subparsers.add_parser(name, help=help, description=help, formatter_class=HelpFormatter)


class MissingExtra(Exception):
    """A sub-command (or one of its policies) needs a pip extra that is not installed."""

    def __init__(self, what: str, extra: str) -> None:
        super().__init__(f'{what} needs the {extra} extra: pip install -e ".[{extra}]"')
        self.extra = extra


def extra_of(exc: ModuleNotFoundError) -> str | None:
    """The pip extra that installs the module an import did not find (None: not an extra's)."""
    from baselines.registry import EXTRAS

    top = (exc.name or "").split(".")[0]
    return next((extra for extra, modules in EXTRAS.items() if top in modules), None)


def positive_int(value: str) -> int:
    """An argparse type: an integer of at least 1 (a count of episodes, of replications)."""
    try:
        n = int(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {value!r}") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {n}")
    return n


def name_or_json(value: str) -> str | list[Any]:
    """A shape or path name, or its vertices / waypoints as a JSON list (``[[0, 0], [2, 1]]``);
    gym.make validates either."""
    if not value.lstrip().startswith("["):
        return value
    try:
        return json.loads(value)
    except json.JSONDecodeError as exc:
        raise argparse.ArgumentTypeError(f"not a JSON list of points: {value!r} ({exc})") from exc


def add_task_options(p: argparse.ArgumentParser) -> None:
    """``--shape --path --step-size --transit --observation --physics --randomize --seed``."""
    from push_env import constants as C
    from push_env.config import OBSERVATIONS, PHYSICS, TRANSITS
    from push_env.randomize import PRESETS

    p.add_argument(
        "--shape",
        type=name_or_json,
        default=None,
        help="box, triangle, z_shape, or vertices as JSON, e.g. '[[0,0],[0.8,0],[0.8,0.3]]' "
        "(default: box, or the policy's)",
    )
    p.add_argument(
        "--path",
        type=name_or_json,
        default=None,
        help="s_curve, straight, arc, or waypoints as JSON, e.g. '[[0,0],[2,1]]' "
        "(default: s_curve)",
    )
    p.add_argument(
        "--step-size",
        type=float,
        default=None,
        help=f"push length [m] (default: {C.STEP_SIZE}, or the policy's)",
    )
    p.add_argument(
        "--transit",
        default=None,
        choices=list(TRANSITS),
        help=f"how the robot moves between pushes (default: {TRANSITS[0]})",
    )
    p.add_argument(
        "--observation",
        default=None,
        choices=list(OBSERVATIONS),
        help="belief: the pose the robot's model predicts (sensorless); true: the simulated "
        f"pose (closed loop) (default: {OBSERVATIONS[0]}, or the policy's)",
    )
    p.add_argument(
        "--physics",
        default=None,
        choices=list(PHYSICS),
        help="the world: pymunk, the exact quasi-static reference, or the model world (the "
        f"identified push model, docs/model-world.md) (default: {PHYSICS[0]})",
    )
    p.add_argument(
        "--randomize",
        default=None,
        help=f"a world the robot does not know: a preset ({', '.join(PRESETS)}) or JSON, e.g. "
        "'{\"com_offset\": 0.03}' (keys: push_env.config.RANDOMIZE_KEYS; default: the nominal "
        "world)",
    )
    p.add_argument("--seed", type=int, default=0, help="first episode seed")


def given_task(
    shape: Any = None,
    path: Any = None,
    step_size: float | None = None,
    transit: str | None = None,
    observation: str | None = None,
    physics: str | None = None,
    randomize: str | None = None,
) -> dict[str, Any]:
    """The gym.make keywords of the task options that were given (``randomize`` parsed: a bad
    one is a ValueError, one line from the CLI)."""
    from push_env.randomize import parse_randomize

    given = {
        "shape": shape,
        "path": path,
        "step_size": step_size,
        "transit": transit,
        "observation": observation,
        "physics": physics,
        "randomize": randomize,
    }
    out = {k: v for k, v in given.items() if v is not None}
    if "randomize" in out:
        out["randomize"] = parse_randomize(out["randomize"])
    return out


def task_kwargs(args: argparse.Namespace) -> dict[str, Any]:
    """:func:`given_task` of the parsed task options."""
    return given_task(**{k: getattr(args, k, None) for k in TASK_OPTIONS})


def fail(command: str, message: str) -> int:
    """Print ``sensorless-push COMMAND: MESSAGE`` on stderr; exit code 1."""
    print(f"sensorless-push {command}: {message}", file=sys.stderr)
    return 1
