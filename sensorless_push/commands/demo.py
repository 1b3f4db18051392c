"""``sensorless-push demo``: the paper's planner on the default task, with a plot."""

from __future__ import annotations

import argparse
from typing import Any

from sensorless_push.commands._common import add_task_options, new_parser, task_kwargs

NAME = "demo"
HELP = "the paper's planner on the default task, with a plot"


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``demo``."""
    p = new_parser(subparsers, NAME, HELP)
    p.add_argument("--out", default="out", help="folder for demo.png")
    add_task_options(p)
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Run the demo episode and print its numbers."""
    from experiments.demo import demo

    res, png = demo(args.out, seed=args.seed, **task_kwargs(args))
    print(
        f"demo: {res.pushes} pushes, final error {res.final_error_m:.3f} m, mean lateral error "
        f"{res.mean_lateral_error_m:.3f} m, {res.wall_s:.2f} s wall; plot: {png}"
    )
    return 0
