"""``sensorless-push evaluate``: a named policy (or a model.zip) for several seeded episodes."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from sensorless_push.commands._backend import add_backend_options, backend_kwargs
from sensorless_push.commands._common import (
    UNTRUSTED,
    MissingExtra,
    add_task_options,
    new_parser,
    positive_int,
    task_kwargs,
)

NAME = "evaluate"
HELP = "run a policy for several seeded episodes"


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``evaluate``."""
    import agents.pretrained  # noqa: F401  (registers the learned policies; imports no torch)
    from baselines import registry

    p = new_parser(subparsers, NAME, HELP)
    p.add_argument(
        "--policy",
        required=True,
        help=f"one of {', '.join(registry.names())}, or a model.zip path ({UNTRUSTED}; the "
        "shipped agents are checked against their SHA-256 manifest) (default: none, required)",
    )
    p.add_argument("--episodes", type=positive_int, default=20, help="episodes (seeds) to run")
    p.add_argument("--json", action="store_true", help="one JSON object on stdout")
    p.add_argument("--no-progress", action="store_true", help="no progress bar (--json: none)")
    p.add_argument(
        "--video",
        metavar="DIR",
        default=None,
        help="record every episode into DIR (Gymnasium's RecordVideo; needs moviepy); the "
        "episodes then run in this process (default: no video)",
    )
    p.add_argument(
        "--render", action="store_true", help="watch the episodes in a window (render mode human)"
    )
    add_task_options(p)
    add_backend_options(p)
    p.set_defaults(func=run)
    return p


def request_of(args: argparse.Namespace) -> Any:
    """The :class:`experiments.evaluation.EvaluateRequest` of the parsed options."""
    from experiments.evaluation import EvaluateRequest

    return EvaluateRequest.of(
        args.policy,
        task_kwargs(args),
        episodes=args.episodes,
        seed=args.seed,
        video=args.video,
        render=args.render,
        progress=not (args.json or args.no_progress),
        **backend_kwargs(args, NAME),
    )


def run(args: argparse.Namespace) -> int:
    """Evaluate ``args.policy`` and print a table, or the JSON document with ``--json``."""
    import agents.pretrained  # noqa: F401  (registers the learned policies; imports no torch)
    from baselines import registry
    from experiments.evaluation import SUCCESS_M, evaluate_request
    from experiments.sweep import SweepFailed

    spec = registry.make(args.policy)
    if not spec.installed:
        raise MissingExtra(f"sensorless-push {NAME} --policy {args.policy}", spec.extra)
    request = request_of(args)
    try:
        doc = evaluate_request(request)
    except SweepFailed as exc:  # units that failed twice, by name
        print(f"sensorless-push {NAME}: {exc}", file=sys.stderr)
        return 1
    code = 0
    if doc.get("interrupted"):
        print(f"interrupted: {len(doc['episodes'])} of {args.episodes} episodes", file=sys.stderr)
        code = 130
        if not doc["episodes"]:
            return code
    if args.json:
        json.dump(doc, sys.stdout)
        sys.stdout.write("\n")
        return code
    print(f"policy {args.policy}, task {doc['task']}")
    print(f"{'seed':>5} {'pushes':>6} {'final m':>8} {'mean lat m':>10} {'max lat m':>9} term")
    for e in doc["episodes"]:
        print(
            f"{e['seed']:>5} {e['pushes']:>6} {e['final_error_m']:>8.3f} "
            f"{e['mean_lateral_error_m']:>10.3f} {e['max_lateral_error_m']:>9.3f} "
            f"{'yes' if e['terminated'] else 'no'}"
        )
    s = doc["summary"]
    print(
        f"mean  {s['pushes']:>6.1f} {s['final_error_m']:>8.3f} {s['mean_lateral_error_m']:>10.3f} "
        f"{s['max_lateral_error_m']:>9.3f} {s['terminated']:.0%}"
    )
    print(
        f"final error median {s['final_error_median_m']:.3f} m, p90 {s['final_error_p90_m']:.3f} m,"
        f" success (<= {SUCCESS_M:g} m) {s['success_rate']:.0%}, "
        f"{s['decision_ms']:.2f} ms per decision"
    )
    if args.video is not None:
        print(f"videos: {args.video}")
    return code
