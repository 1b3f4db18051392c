"""``sensorless-push calibrate``: identify the calibrated push model, report held-out errors."""

from __future__ import annotations

import argparse
from typing import Any

from calibrate.report import cmd_calibrate
from calibrate.storage import CACHE_ENV
from push_env import constants as C
from push_env.mechanics.geometry import SHAPES


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``calibrate``."""
    p = subparsers.add_parser(
        "calibrate",
        help="identify the calibrated push model from world pushes; held-out errors",
    )
    p.add_argument("--shape", default="box", choices=list(SHAPES))
    p.add_argument("--pushes", type=int, default=400, help="pushes to fit on (400)")
    p.add_argument("--held-out", type=int, default=200, help="held-out pushes (200)")
    p.add_argument(
        "--step-size", type=float, default=C.STEP_SIZE, help=f"push length [m] ({C.STEP_SIZE})"
    )
    p.add_argument("--seed", type=int, default=0)
    p.add_argument(
        "--no-residual",
        dest="residual",
        action="store_false",
        help="skip the residual table (its ~20k grid pushes); report the fitted model only",
    )
    p.add_argument(
        "--save",
        action="store_true",
        help=f"store the parameters and residual table in the user cache (${CACHE_ENV}, "
        "default ~/.cache/sensorless-push), where planners look before the shipped data",
    )
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Identify and report (``calibrate.report``)."""
    return int(cmd_calibrate(args) or 0)
