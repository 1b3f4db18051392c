"""``sensorless-push reproduce``: the paper's evaluation and its weak assumptions."""

from __future__ import annotations

import argparse
import os
from typing import Any

from experiments.reproduce import DEFAULT_EPISODES, DEFAULT_OUT, reproduce


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``reproduce`` on the CLI's sub-parsers."""
    p = subparsers.add_parser(
        "reproduce",
        help="the paper's evaluation (step sizes, objects, transit) and its weak assumptions",
    )
    p.add_argument("--out", default=DEFAULT_OUT, help=f"output folder (default {DEFAULT_OUT})")
    p.add_argument(
        "--quick", action="store_true", help="fewer seeds and sweep points (under two minutes)"
    )
    p.add_argument(
        "--episodes",
        type=int,
        default=None,
        help=f"seeds per configuration (default {DEFAULT_EPISODES[0]}, "
        f"{DEFAULT_EPISODES[1]} with --quick)",
    )
    p.add_argument("--seed", type=int, default=0, help="first seed (default 0)")
    p.add_argument(
        "--workers",
        type=int,
        default=min(2, os.cpu_count() or 1),
        help="worker processes (default 2); results do not depend on it",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Run the reproduction into ``args.out``."""
    reproduce(
        args.out,
        quick=args.quick,
        episodes=args.episodes,
        seed=args.seed,
        workers=args.workers,
        progress=not args.no_progress,
    )
    return 0
