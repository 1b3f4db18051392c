"""``sensorless-push robustness``: every policy x every randomize preset (and nominal)."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any

from sensorless_push.commands._backend import add_backend_options, backend_kwargs
from sensorless_push.commands._common import (
    UNTRUSTED,
    MissingExtra,
    name_or_json,
    new_parser,
    positive_int,
)

NAME = "robustness"
HELP = (
    "every policy in the nominal world and every randomize preset (inside and outside robust's "
    "prior): JSON, table, figure"
)
DEFAULT_OUT = "out/robustness"
FILES = ("robustness.json", "robustness.md", "robustness.png")


def _list(value: str) -> list[str]:
    return [v.strip() for v in value.split(",") if v.strip()]


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``robustness``."""
    from experiments.compare import TASKS
    from experiments.robustness import (
        DEFAULT_EPISODES,
        QUICK,
        all_presets,
        out_of_prior_presets,
    )
    from push_env import constants as C
    from push_env.config import OBSERVATIONS

    p = new_parser(subparsers, NAME, HELP)
    p.add_argument(
        "--policies",
        default=None,
        help=f"comma list of registered policies or model paths ({UNTRUSTED}) (default: every "
        f"installed one that fits the task and observation; --quick: {','.join(QUICK.policies)})",
    )
    p.add_argument(
        "--presets",
        default=None,
        help=f"comma list of {all_presets()} (default: every one the object's floor can carry)",
    )
    p.add_argument(
        "--out-of-prior",
        action="store_true",
        help=f"the worlds outside robust's physics prior: {','.join(out_of_prior_presets())} "
        "(those the object's floor can carry); every table marks each world inside or outside "
        "that prior",
    )
    p.add_argument(
        "--episodes",
        type=positive_int,
        default=None,
        help=f"seeds per policy and world (default {DEFAULT_EPISODES}, {QUICK.episodes} with "
        "--quick)",
    )
    p.add_argument("--seed", type=int, default=0, help="first episode seed")
    p.add_argument(
        "--quick",
        action="store_true",
        help=f"policies {', '.join(QUICK.policies)}, {QUICK.episodes} seeds, every world the "
        "object's floor can carry",
    )
    p.add_argument(
        "--task", default=None, choices=list(TASKS), help="a comparison task (default: default)"
    )
    p.add_argument(
        "--shape",
        type=name_or_json,
        default=None,
        help="shape name or JSON vertices (default: box)",
    )
    p.add_argument(
        "--path",
        type=name_or_json,
        default=None,
        help="path name or JSON waypoints (default: s_curve)",
    )
    p.add_argument(
        "--step-size",
        type=float,
        default=None,
        help=f"push length [m] (default: {C.STEP_SIZE})",
    )
    p.add_argument(
        "--observation",
        default="belief",
        choices=list(OBSERVATIONS),
        help="what the policies observe: belief (sensorless) or true (closed loop)",
    )
    p.add_argument(
        "--out",
        default=DEFAULT_OUT,
        help=f"folder for {', '.join(FILES)} (default {DEFAULT_OUT}); with --json only the "
        "figure goes there",
    )
    p.add_argument("--json", action="store_true", help="the JSON document on stdout")
    p.add_argument("--no-plot", action="store_true", help="no figure")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_backend_options(p, workers=min(2, os.cpu_count() or 1))
    p.set_defaults(func=run)
    return p


def setup_of(args: argparse.Namespace) -> Any:
    """The :class:`experiments.robustness.Setup` of the parsed options (ValueError naming a
    bad one)."""
    import agents.pretrained  # noqa: F401  (registers the learned policies; imports no torch)
    from baselines import registry
    from experiments.compare import TASKS
    from experiments.robustness import (
        DEFAULT_EPISODES,
        QUICK,
        Setup,
        default_policies,
        default_presets,
        out_of_prior_presets,
    )

    task: dict[str, Any] = {}
    start = None
    if args.task is not None:
        t = TASKS[args.task]
        task.update(shape=t.shape, path=t.path)
        start = t.start if t.start.active else None
    for key in ("shape", "path", "step_size"):
        if getattr(args, key) is not None:
            task[key] = getattr(args, key)
    task = {k: v for k, v in task.items() if (k, v) not in (("shape", "box"), ("path", "s_curve"))}
    if args.policies is not None:
        policies = _list(args.policies)
    elif args.quick:
        policies = list(QUICK.policies)
    else:
        policies = default_policies(task.get("shape", "box"), args.observation)
    for name in policies:
        spec = registry.make(name)  # ValueError naming the known ones
        agents.pretrained.check_model_file(name)  # a missing model file, a changed shipped one
        if not spec.installed:
            raise MissingExtra(f"sensorless-push robustness --policies {name}", spec.extra)
    episodes = (
        args.episodes
        if args.episodes is not None
        else (QUICK.episodes if args.quick else DEFAULT_EPISODES)
    )
    if args.presets is not None and args.out_of_prior:
        raise ValueError("--presets and --out-of-prior: give one of them")
    if args.presets is not None:
        presets = _list(args.presets)  # a world the object cannot carry: refused, by name
    else:
        group = out_of_prior_presets() if args.out_of_prior else None
        presets = default_presets(task, group)
    return Setup(
        policies=tuple(policies),
        presets=tuple(presets),
        episodes=episodes,
        seed=args.seed,
        observation=args.observation,
        task=tuple(task.items()),
        start=start,
        quick=args.quick,
    )


def run(args: argparse.Namespace) -> int:
    """Run the grid; write the JSON, the Markdown table and the figure (or JSON on stdout)."""
    from experiments.report.robustness import figure, markdown, median_table
    from experiments.robustness import RobustnessInterrupted, robustness
    from experiments.sweep import SweepFailed

    setup = setup_of(args)
    sweep = backend_kwargs(args, NAME)
    out = Path(args.out)
    if not args.no_progress and not args.json:
        cells = len(setup.policies) * len(setup.presets)
        print(f"{cells} cells x {setup.episodes} episodes", file=sys.stderr, flush=True)
    code = 0
    try:
        doc = robustness(setup, progress=not args.no_progress, **sweep)
    except SweepFailed as exc:  # units that failed twice, by name
        print(f"sensorless-push robustness: {exc}", file=sys.stderr)
        return 1
    except RobustnessInterrupted as exc:  # Ctrl-C: the cells whose episodes all finished
        print(f"interrupted: {len(exc.doc['rows'])} complete cells", file=sys.stderr)
        doc, code = {**exc.doc, "interrupted": True}, 130
        if not doc["rows"]:
            return code
    png = None if args.no_plot else figure(doc, out / FILES[2])
    if args.json:
        json.dump(doc, sys.stdout)
        sys.stdout.write("\n")
        return code
    out.mkdir(parents=True, exist_ok=True)
    (out / FILES[0]).write_text(json.dumps(doc, indent=1) + "\n")
    (out / FILES[1]).write_text(markdown(doc, png.name if png else None))
    written = [out / FILES[0], out / FILES[1], *([png] if png else [])]
    print(median_table(doc))
    print(f"wrote {', '.join(map(str, written))}")
    return code
