"""``sensorless-push evaluate``: a named policy (or a model.zip) for several seeded episodes."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

import agents.pretrained  # noqa: F401  (registers the learned policies; imports no torch)
from baselines import registry
from experiments.evaluation import SUCCESS_M, episodes_document, evaluate_spec
from experiments.sweep import SweepFailed, SweepInterrupted
from sensorless_push.commands._backend import add_backend_options, backend_kwargs
from sensorless_push.commands._common import MissingExtra, add_task_options, task_kwargs


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``evaluate``."""
    p = subparsers.add_parser("evaluate", help="run a policy for several seeded episodes")
    p.add_argument(
        "--policy",
        required=True,
        help=f"one of {', '.join(registry.names())}, or a model.zip path",
    )
    p.add_argument("--episodes", type=int, default=20)
    p.add_argument("--json", action="store_true", help="one JSON object on stdout")
    p.add_argument("--no-progress", action="store_true", help="no progress bar (--json: none)")
    add_task_options(p)
    add_backend_options(p)
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Evaluate ``args.policy`` and print a table, or the JSON document with ``--json``."""
    spec = registry.make(args.policy)
    if not spec.installed:
        raise MissingExtra(f"sensorless-push evaluate --policy {args.policy}", spec.extra)
    sweep = backend_kwargs(args, "evaluate")
    try:
        doc = evaluate_spec(
            args.policy,
            spec,
            task_kwargs(args),
            episodes=args.episodes,
            seed=args.seed,
            progress=not (args.json or args.no_progress),
            **sweep,
        )
    except SweepFailed as exc:  # units that failed twice, by name
        print(f"sensorless-push evaluate: {exc}", file=sys.stderr)
        return 1
    except SweepInterrupted as exc:  # Ctrl-C: the document of the episodes that finished
        done = [r for i in sorted(exc.done) for r in exc.results[i]]
        print(f"interrupted: {len(done)} of {args.episodes} episodes", file=sys.stderr)
        if not done:
            return 130
        doc = episodes_document(args.policy, spec.env_kwargs(**task_kwargs(args)), done)
        doc["interrupted"] = True
        code = 130
    else:
        code = 0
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
    return code
