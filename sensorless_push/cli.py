"""The ``sensorless-push`` command line: demo, evaluate (and more as the project grows)."""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path as FsPath
from typing import Any

from sensorless_push.commands import reproduce

# Which belief model each named policy plans with: a planner plans from the belief its own
# model produces, so the env's belief_model follows the policy.
POLICY_BELIEF = {"analytic": "paper", "analytic-ls": "limit_surface"}
BUILTIN_POLICIES = ("analytic", "analytic-ls", "random")


def policy_factory(name: str) -> tuple[Callable[[Any], Any], dict[str, Any]]:
    """(make_policy(env), env kwargs the policy needs) for a policy name or a model path."""
    from baselines import RandomPolicy, SamplingPlanner

    if name == "analytic":
        return (lambda env: SamplingPlanner.from_env(env, model="paper")), {"belief_model": "paper"}
    if name == "analytic-ls":
        return (
            lambda env: SamplingPlanner.from_env(env, model="limit_surface"),
            {"belief_model": "limit_surface"},
        )
    if name == "random":
        return (lambda env: RandomPolicy.from_env(env, seed=0)), {}
    extra = _extra_policies()
    if name in extra:
        return extra[name]()
    if os.path.exists(name) or name.endswith(".zip"):
        from agents import load_policy

        return (lambda env: load_policy(name, env)), {}
    known = list(BUILTIN_POLICIES) + sorted(extra)
    raise SystemExit(f"unknown policy {name!r}: use one of {known} or a path to a model.zip")


def _optional_module(name: str) -> Any | None:
    """Import a module of a later floor if it and its extra's dependencies are installed.

    A module that is absent, or that needs an extra that is not installed (``rl``: torch,
    stable-baselines3), is skipped; any other error inside it still raises.
    """
    import importlib

    try:
        return importlib.import_module(name)
    except ModuleNotFoundError as exc:
        if exc.name is not None and (
            name.startswith(exc.name)
            or exc.name.split(".")[0] in {"torch", "stable_baselines3", "sb3_contrib", "yaml"}
        ):
            return None
        raise


def _extra_policies() -> dict[str, Callable[[], tuple[Callable[[Any], Any], dict[str, Any]]]]:
    """Policies contributed by later floors (robust planners, learned agents), if present."""
    out: dict[str, Callable[[], tuple[Callable[[Any], Any], dict[str, Any]]]] = {}
    for name in ("baselines.robust", "agents.pretrained"):
        module = _optional_module(name)
        if module is not None:
            out.update(getattr(module, "CLI_POLICIES", {}))
    return out


def _task_kwargs(args: argparse.Namespace) -> dict[str, Any]:
    kw: dict[str, Any] = {}
    for key in ("shape", "path", "step_size", "transit", "observation"):
        value = getattr(args, key, None)
        if value is not None:
            kw[key] = value
    return kw


def cmd_demo(args: argparse.Namespace) -> int:
    import gymnasium as gym
    import numpy as np

    import push_env
    from baselines import SamplingPlanner
    from experiments.evaluation import run_episode
    from push_env import render
    from push_env.mechanics.geometry import to_world

    out = FsPath(args.out)
    out.mkdir(parents=True, exist_ok=True)
    env = gym.make(push_env.ENV_ID, belief_model="paper", **_task_kwargs(args))
    planner = SamplingPlanner.from_env(env, model="paper")
    res = run_episode(env, planner, seed=args.seed)
    base = env.unwrapped
    outlines = [to_world(p, base.polygon.vertices) for p in res.true_poses]
    png = out / "demo.png"
    render.plot_episode(
        path=base.path.waypoints,
        outlines=outlines,
        true_com=res.true_poses[:, :2],
        belief_com=res.belief_poses[:, :2],
        contacts=res.contacts,
        title=(
            f"paper planner, {base.config.shape} on {base.config.path}: {res.pushes} pushes, "
            f"final error {res.final_error_m:.3f} m"
        ),
        out=png,
    )
    print(
        f"demo: {res.pushes} pushes, final error {res.final_error_m:.3f} m, mean lateral error "
        f"{np.mean(res.mean_lateral_error_m):.3f} m, {res.wall_s:.2f} s wall; plot: {png}"
    )
    return 0


def cmd_evaluate(args: argparse.Namespace) -> int:
    from experiments.evaluation import METRICS, SUCCESS_M, evaluate, summarize

    make_policy, policy_env = policy_factory(args.policy)
    task = {**_task_kwargs(args), **policy_env}
    results = evaluate(
        make_policy,
        task,
        episodes=args.episodes,
        seed=args.seed,
        progress=not args.json,
        desc=f"{args.policy}",
    )
    episodes = [{k: r.metrics()[k] for k in ("seed", *METRICS)} for r in results]
    summary = summarize(results)
    if args.json:
        json.dump(
            {"policy": args.policy, "task": task, "episodes": episodes, "summary": summary},
            sys.stdout,
        )
        sys.stdout.write("\n")
        return 0
    print(f"policy {args.policy}, task {task}")
    print(f"{'seed':>5} {'pushes':>6} {'final m':>8} {'mean lat m':>10} {'max lat m':>9} term")
    for e in episodes:
        print(
            f"{e['seed']:>5} {e['pushes']:>6} {e['final_error_m']:>8.3f} "
            f"{e['mean_lateral_error_m']:>10.3f} {e['max_lateral_error_m']:>9.3f} "
            f"{'yes' if e['terminated'] else 'no'}"
        )
    s = summary
    print(
        f"mean  {s['pushes']:>6.1f} {s['final_error_m']:>8.3f} {s['mean_lateral_error_m']:>10.3f} "
        f"{s['max_lateral_error_m']:>9.3f} {s['terminated']:.0%}"
    )
    print(
        f"final error median {s['final_error_median_m']:.3f} m, p90 {s['final_error_p90_m']:.3f} m,"
        f" success (<= {SUCCESS_M:g} m) {s['success_rate']:.0%}, "
        f"{s['decision_ms']:.2f} ms per decision"
    )
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="sensorless-push", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    def task_args(p: argparse.ArgumentParser) -> None:
        p.add_argument("--shape", default=None, help="box, triangle or z_shape (default box)")
        p.add_argument("--path", default=None, help="s_curve, straight or arc (default s_curve)")
        p.add_argument("--step-size", type=float, default=None, help="push length [m] (0.18)")
        p.add_argument("--transit", default=None, choices=["teleport", "unicycle"])
        p.add_argument("--observation", default=None, choices=["belief", "true"])
        p.add_argument("--seed", type=int, default=0)

    demo = sub.add_parser("demo", help="the paper's planner on the default task, with a plot")
    demo.add_argument("--out", default="out", help="folder for demo.png (default ./out)")
    task_args(demo)
    demo.set_defaults(func=cmd_demo)

    ev = sub.add_parser("evaluate", help="run a policy for several seeded episodes")
    ev.add_argument(
        "--policy",
        required=True,
        help="analytic, analytic-ls, random, learned, robust, or a model.zip path",
    )
    ev.add_argument("--episodes", type=int, default=20)
    ev.add_argument("--json", action="store_true", help="one JSON object on stdout")
    task_args(ev)
    ev.set_defaults(func=cmd_evaluate)

    reproduce.add_parser(sub)
    for extra in _extra_commands():
        extra(sub)
    return parser


def _extra_commands() -> list[Callable[[Any], None]]:
    """Sub-commands of later issues (reproduce, calibrate, compare), if their modules exist."""
    found = []
    for name in ("calibrate.report", "experiments.compare"):
        module = _optional_module(name)
        if module is not None and hasattr(module, "add_parser"):
            found.append(module.add_parser)
    return found


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except ValueError as exc:  # bad task parameters: say which, without a traceback
        print(f"sensorless-push: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
