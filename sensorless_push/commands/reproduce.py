"""``sensorless-push reproduce``: the paper's evaluation and its weak assumptions."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any

from sensorless_push.commands._backend import add_backend_options, backend_kwargs
from sensorless_push.commands._common import new_parser, positive_int

NAME = "reproduce"
HELP = "the paper's evaluation (step sizes, objects, transit) and its weak assumptions"


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``reproduce`` on the CLI's sub-parsers."""
    from experiments.reproduce import DEFAULT_EPISODES, DEFAULT_OUT
    from push_env.randomize import PRESETS

    p = new_parser(subparsers, NAME, HELP)
    p.add_argument("--out", default=DEFAULT_OUT, help="output folder")
    p.add_argument(
        "--quick", action="store_true", help="fewer seeds and sweep points (under two minutes)"
    )
    p.add_argument(
        "--episodes",
        type=positive_int,
        default=None,
        help=f"seeds per configuration (default {DEFAULT_EPISODES[0]}, "
        f"{DEFAULT_EPISODES[1]} with --quick)",
    )
    p.add_argument("--seed", type=int, default=0, help="first seed")
    p.add_argument(
        "--randomize",
        default=None,
        help=f"every configuration in a world the planners do not know: a preset "
        f"({', '.join(PRESETS)}) or JSON, e.g. '{{\"com_offset\": 0.03}}' (an assumption's "
        "sweep sets its own keys on top; default: the nominal world)",
    )
    add_backend_options(p, workers=min(2, os.cpu_count() or 1))
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Run the reproduction into ``args.out``; on Ctrl-C, the finished episodes go to
    ``partial.json`` there (spec and scalar outcome of each) and the exit code is 130."""
    from experiments.reproduce import reproduce
    from experiments.reproduce.run import ReproduceInterrupted
    from experiments.sweep import SweepFailed
    from push_env.randomize import parse_randomize

    randomize = parse_randomize(args.randomize)
    try:
        reproduce(
            args.out,
            randomize=randomize,
            quick=args.quick,
            episodes=args.episodes,
            seed=args.seed,
            progress=not args.no_progress,
            **backend_kwargs(args, NAME),
        )
    except SweepFailed as exc:  # units that failed twice, by name
        print(f"sensorless-push reproduce: {exc}", file=sys.stderr)
        return 1
    except ReproduceInterrupted as exc:
        path = write_partial(args.out, exc)
        print(f"interrupted: {len(exc.done)} of {exc.total} episodes in {path}", file=sys.stderr)
        return 130
    return 0


def write_partial(out: str | os.PathLike, exc: Any) -> Path:
    """``out/partial.json``: the episodes an interrupted run finished (no trajectories)."""
    skip = {"true_poses", "belief_poses", "contacts"}
    episodes = [
        {
            "model": spec.model,
            "seed": spec.seed,
            "task": json.loads(spec.task_json),
            "criterion": spec.criterion,
            **{k: v for k, v in vars(o).items() if k not in skip},
        }
        for spec, o in exc.done.items()
    ]
    path = Path(out) / "partial.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    doc = {"interrupted": True, "total": exc.total, "episodes": episodes}
    path.write_text(json.dumps(doc, indent=1, default=lambda x: x.item()) + "\n")
    return path
