"""What several sub-commands share: the task options, and the error of a missing extra."""

from __future__ import annotations

import argparse
import json
from typing import Any

from baselines.registry import EXTRAS
from push_env.config import OBSERVATIONS, PHYSICS, TRANSITS
from push_env.randomize import PRESETS, parse_randomize

#: ``--name`` -> gym.make keyword, for the task options of evaluate and demo.
TASK_OPTIONS = ("shape", "path", "step_size", "transit", "observation", "physics", "randomize")


class MissingExtra(Exception):
    """A sub-command (or one of its policies) needs a pip extra that is not installed."""

    def __init__(self, what: str, extra: str) -> None:
        super().__init__(f'{what} needs the {extra} extra: pip install -e ".[{extra}]"')
        self.extra = extra


def extra_of(exc: ModuleNotFoundError) -> str | None:
    """The pip extra that installs the module an import did not find (None: not an extra's)."""
    top = (exc.name or "").split(".")[0]
    return next((extra for extra, modules in EXTRAS.items() if top in modules), None)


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
    """``--shape --path --step-size --transit --observation --seed``."""
    p.add_argument(
        "--shape",
        type=name_or_json,
        default=None,
        help="box, triangle, z_shape, or vertices as JSON, e.g. '[[0,0],[0.8,0],[0.8,0.3]]' "
        "(default box)",
    )
    p.add_argument(
        "--path",
        type=name_or_json,
        default=None,
        help="s_curve, straight, arc, or waypoints as JSON, e.g. '[[0,0],[2,1]]' (default s_curve)",
    )
    p.add_argument("--step-size", type=float, default=None, help="push length [m] (0.18)")
    p.add_argument("--transit", default=None, choices=list(TRANSITS))
    p.add_argument("--observation", default=None, choices=list(OBSERVATIONS))
    p.add_argument(
        "--physics",
        default=None,
        choices=list(PHYSICS),
        help="the world: pymunk (default) or the exact quasi-static reference",
    )
    p.add_argument(
        "--randomize",
        default=None,
        help=f"a world the robot does not know: a preset ({', '.join(PRESETS)}) or JSON, e.g. "
        "'{\"com_offset\": 0.03}' (keys: push_env.config.RANDOMIZE_KEYS)",
    )
    p.add_argument("--seed", type=int, default=0)


def task_kwargs(args: argparse.Namespace) -> dict[str, Any]:
    """The gym.make keywords of the task options that were given (``--randomize`` parsed: a
    bad one is a ValueError, one line from the CLI)."""
    out = {k: getattr(args, k) for k in TASK_OPTIONS if getattr(args, k, None) is not None}
    if "randomize" in out:
        out["randomize"] = parse_randomize(out["randomize"])
    return out
