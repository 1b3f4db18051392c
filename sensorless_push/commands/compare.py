"""``sensorless-push compare``: the arena. Every policy of the registry over tasks x
observations x randomize presets x physics, with rliable's statistics (the ``arena`` extra)."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from sensorless_push.commands._backend import add_backend_options, backend_kwargs
from sensorless_push.commands._common import (
    UNTRUSTED,
    MissingExtra,
    name_or_json,
    new_parser,
    positive_int,
)

NAME = "compare"
HELP = (
    "the arena: every planner and learned agent on the same tasks, with rliable's IQM, "
    "performance profiles and probability of improvement"
)


def _list(value: str) -> list[str]:
    return [v.strip() for v in value.split(",") if v.strip()]


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``compare``."""
    from experiments import arena_stats
    from experiments.compare import NOMINAL, OBSERVATIONS, RANDOMIZE, SLOW, TASKS

    p = new_parser(subparsers, NAME, HELP)
    p.add_argument("--episodes", type=positive_int, default=20, help="episodes per task and policy")
    p.add_argument("--seed", type=int, default=0, help="first episode seed")
    p.add_argument("--tasks", default=",".join(TASKS), help=f"comma list of {list(TASKS)}")
    for option, what in (("shape", "vertices"), ("path", "waypoints")):
        p.add_argument(
            f"--{option}",
            type=name_or_json,
            default=None,
            help=f"a custom task instead of --tasks: {option} name or {what} as JSON "
            "(default: none, --tasks)",
        )
    p.add_argument(
        "--observations", default=",".join(OBSERVATIONS), help="comma list of observations"
    )
    p.add_argument(
        "--policies",
        default=None,
        help="comma list of registry names or model paths (learned: the shipped agent for "
        f"each task; {UNTRUSTED}) (default: every planner but {', '.join(SLOW)}, and learned)",
    )
    p.add_argument(
        "--randomize", default=NOMINAL, help=f"comma list of worlds: {', '.join(RANDOMIZE)}"
    )
    p.add_argument(
        "--physics", default="pymunk", help="comma list of worlds: pymunk, quasistatic, model"
    )
    p.add_argument(
        "--reps",
        type=positive_int,
        default=arena_stats.REPS,
        help="bootstrap replications of every interval",
    )
    p.add_argument(
        "--bootstrap-seed",
        type=int,
        default=arena_stats.SEED,
        help="seed of the bootstraps (the intervals are reproducible bit for bit)",
    )
    p.add_argument("--out", default="out/compare.png", help="PNG path")
    p.add_argument("--no-plot", action="store_true", help="no PNG")
    p.add_argument("--json", action="store_true", help="one JSON object on stdout")
    p.add_argument("--no-progress", action="store_true", help="no progress bar (--json: none)")
    add_backend_options(p)
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Run the comparison; print the table (or JSON) and write the plot."""
    from experiments import arena_stats
    from experiments.compare import Task, missing_extras
    from experiments.compare_run import CompareRequest, compare_request
    from experiments.compare_view import episodes_label, format_table, plot
    from experiments.sweep import SweepFailed

    tasks: list[str | Task] = _list(args.tasks)
    if args.shape is not None or args.path is not None:
        tasks = [Task.custom(args.shape, args.path)]
    request = CompareRequest(
        tasks=tuple(tasks),
        observations=tuple(_list(args.observations)),
        policies=None if args.policies is None else tuple(_list(args.policies)),
        randomize=tuple(_list(args.randomize)),
        physics=tuple(_list(args.physics)),
        episodes=args.episodes,
        seed=args.seed,
        reps=args.reps,
        bootstrap_seed=args.bootstrap_seed,
        progress=not (args.json or args.no_progress),
        **backend_kwargs(args, NAME),
    )
    for extra in missing_extras(request.chosen):
        raise MissingExtra(f"sensorless-push {NAME}", extra)
    try:
        rows, doc = compare_request(request)
    except SweepFailed as exc:  # units that failed twice, by name
        print(f"sensorless-push {NAME}: {exc}", file=sys.stderr)
        return 1
    code = 130 if doc.get("interrupted") else 0
    if code:
        print(f"interrupted: {len(rows)} complete rows", file=sys.stderr)
        if not rows:
            return code
    png = None if args.no_plot else plot(rows, args.out)
    if args.json:
        doc["plot"] = str(png) if png else None
        json.dump(doc, sys.stdout)
        sys.stdout.write("\n")
        return code
    episodes = f"{episodes_label(args.episodes)} per row"
    last = args.seed + args.episodes - 1
    seeds = f"seed {args.seed}" if args.episodes == 1 else f"seeds {args.seed}..{last}"
    print(f"{episodes}, {seeds}; mean [95% interval]")
    print(format_table(rows))
    print()
    print(arena_stats.format_iqm(doc))
    if png:
        print(f"plot: {png}")
    return code
