"""``sensorless-push calibrate``: identify the calibrated push model, report held-out errors."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from sensorless_push.commands._common import new_parser, positive_int

NAME = "calibrate"
HELP = "identify the calibrated push model from world pushes; held-out errors"


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``calibrate``."""
    from calibrate.storage import CACHE_ENV
    from push_env import constants as C
    from push_env.mechanics.geometry import SHAPES

    p = new_parser(subparsers, NAME, HELP)
    p.add_argument("--shape", default="box", choices=list(SHAPES), help="the object")
    p.add_argument("--pushes", type=positive_int, default=400, help="pushes to fit on")
    p.add_argument("--held-out", type=positive_int, default=200, help="held-out pushes")
    p.add_argument("--step-size", type=float, default=C.STEP_SIZE, help="push length [m]")
    p.add_argument("--seed", type=int, default=0, help="seed of the fitted pushes")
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
        "by default ~/.cache/sensorless-push), where planners look before the shipped data",
    )
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Identify the calibrated model of the task and report held-out one-push errors."""
    from calibrate.report import calibration_report, format_report, save_report
    from calibrate.storage import CACHE_ENV, cache_dir

    report = calibration_report(
        args.shape,
        pushes=args.pushes,
        held_out=args.held_out,
        step_size=args.step_size,
        seed=args.seed,
        residual=args.residual,
    )
    print(format_report(report))
    if args.save:
        folder = cache_dir()
        if folder is None:
            print(
                f"sensorless-push: error: --save needs a cache ({CACHE_ENV}=off)", file=sys.stderr
            )
            return 2
        for path in save_report(report, folder):
            print(f"  saved {path}")
    return 0
