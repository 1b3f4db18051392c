"""train.py's command line: its parser and the checks of its options, run before anything is
written or trained (ValueError naming a bad option)."""

from __future__ import annotations

import argparse
from typing import Any

import gymnasium as gym
import yaml

import push_env
from agents import runs
from agents.models import ALGOS
from agents.runs import randomize_option
from push_env.randomize import PRESETS

#: The worlds train.py trains in: pymunk (the truth), or the batched model world.
PHYSICS = ("pymunk", "model")

__all__ = ["build_parser", "check_args", "parse_set", "randomize_option", "reward_from_hyperparams"]


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="train.py",
        description="Train a Stable-Baselines3 agent (PPO, SAC, DQN) on SensorlessPush-v0.",
    )
    p.add_argument("--algo", choices=ALGOS, default="ppo")
    p.add_argument(
        "--timesteps",
        type=int,
        default=None,
        help="total pushes, rounded up to whole rollouts (default: n_timesteps)",
    )
    p.add_argument("--n-envs", type=int, default=None, help="parallel envs (default: yml)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument(
        "--shape",
        nargs="+",
        default=["box"],
        help="shape(s); several = a task distribution with a shape one-hot in the observation",
    )
    p.add_argument("--path", default="s_curve", help="s_curve, straight or arc")
    runs.add_options(p)  # --observation, --residual and its bounds
    p.add_argument(
        "--randomize",
        default=None,
        help=f"train in a world the robot does not know: a preset ({', '.join(PRESETS)}) or "
        "JSON, e.g. '{\"com_offset\": 0.03}' (keys: push_env.config.RANDOMIZE_KEYS); the "
        "periodic evaluations run in the same world",
    )
    p.add_argument(
        "--start-xy", type=float, default=0.0, help="[m] half-width of the random start offset"
    )
    p.add_argument(
        "--start-theta", type=float, default=0.0, help="[deg] half-width of the random start angle"
    )
    p.add_argument("--out", default=None, help="run folder (default runs/<algo>_<shape>_<obs>)")
    p.add_argument(
        "--resume",
        nargs="?",
        const=runs.AUTO,
        default=None,
        help="run folder or checkpoint zip to continue; without a value: --out, if it has a "
        "checkpoint (else a fresh start), so --seeds 0,1,2 --resume continues every seed. "
        "Loading a model file or replay buffer runs code (pickle): load only files you trust",
    )
    p.add_argument("--hyperparams", default=None, help="rl-zoo style YAML (default: ours)")
    p.add_argument(
        "-params",
        "--set",
        nargs="+",
        default=[],
        metavar="KEY:VALUE",
        help="override hyperparameters, YAML values (e.g. learning_rate:1e-4 gamma:0.98)",
    )
    p.add_argument("--max-episode-steps", type=int, default=None, help="training time limit")
    p.add_argument(
        "--physics",
        choices=PHYSICS,
        default="pymunk",
        help="the training world: pymunk, or the batched model world (every --n-envs env in "
        "one numpy call; one shape, the env's belief, --observation calibrated or belief+spread); "
        "evaluations always run in pymunk",
    )
    p.add_argument(
        "--finetune-pymunk",
        type=int,
        default=None,
        metavar="N",
        help="with --physics model: after --timesteps in the model world, train N more pushes "
        "in pymunk (agents.finetune; default: 0, or a resumed run's)",
    )
    p.add_argument(
        "--finetune-n-envs",
        type=int,
        default=None,
        help="pymunk envs (one process each) of the --finetune-pymunk phase (default: 8)",
    )
    p.add_argument("--eval-freq", type=int, default=20_000, help="steps between evaluations")
    p.add_argument("--eval-episodes", type=int, default=10, help="episodes per eval and task")
    p.add_argument("--no-analytic", action="store_true", help="skip the analytic reference")
    p.add_argument("--checkpoint-freq", type=int, default=50_000, help="steps between saves")
    p.add_argument("--vec-env", choices=["subproc", "dummy"], default=None)
    p.add_argument("--torch-threads", type=int, default=1)
    p.add_argument("--device", default="cpu")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--verbose", type=int, default=0)
    return p


def parse_set(items: list[str]) -> dict[str, Any]:
    """``["key:value", ...]`` with YAML-typed values."""
    out: dict[str, Any] = {}
    for item in items:
        key, sep, value = item.partition(":")
        if not sep or not key:
            raise ValueError(f"hyperparameter overrides are key:value, got {item!r}")
        v = yaml.safe_load(value)
        if isinstance(v, str):  # YAML 1.1 reads 5e-5 (no dot) as a string: a number meant
            try:
                v = float(v)
            except ValueError:
                pass
        out[key] = v
    return out


def check_args(args: argparse.Namespace) -> None:
    """ValueError naming a bad option before anything is written or trained: ``--randomize``
    on every training shape as gym.make checks it (a CoM offset a shape's floor cannot carry);
    the planner's information (:func:`agents.runs.check_information`); ``--resume`` without a
    value against the run's config (:func:`agents.runs.auto_resume`)."""
    _check_reward(args)
    from agents.wrappers import ResidualBounds
    from push_env.seeds import check_not_reporting

    check_not_reporting(range(args.seed, args.seed + (args.n_envs or 1)), "train.py --seed")
    check_physics(args)

    ResidualBounds(args.residual_contact, args.residual_stroke)
    runs.auto_resume(args)
    _check_finetune(args)
    if args.resume and args.resume != runs.AUTO:
        runs.check_resumed_planner(runs.run_dir_of(args.resume), args)
    if args.resume and args.randomize is not None:
        raise ValueError("--randomize cannot change a resumed run (its config.yml has the world)")
    randomize = randomize_option(args.randomize)
    if randomize:
        for shape in args.shape:
            gym.make(push_env.ENV_ID, shape=shape, randomize=randomize).close()


def check_physics(args: argparse.Namespace) -> None:
    """ValueError naming what ``--physics model`` cannot train: the model world is one shape
    from a fixed start with the env's own belief (the planner's calibrated belief, its
    particles' spread and the hybrid's proposals included) and the env's own reward, so no
    shape distribution, random start or training-reward wrapper."""
    if args.physics != "model":
        return
    given = {
        "--shape": len(args.shape) > 1 and " ".join(args.shape),
        "--start-xy": args.start_xy and args.start_xy,
        "--start-theta": args.start_theta and args.start_theta,
    }
    info = runs.information_of(args)
    if info and (runs.reward_final(args) or float(getattr(args, "reward_env", 1.0)) != 1.0):
        given["--reward-final/--reward-env"] = "(use the env's reward_mode and final_weight)"
    bad = [f"{k} {v}" for k, v in given.items() if v]
    if bad:
        raise ValueError(f"--physics model trains one shape from a fixed start: not {bad[0]}")


def _check_reward(args: argparse.Namespace) -> None:
    """ValueError naming an option the planner's information cannot train with
    (:func:`agents.runs.check_information`) or a bad training-reward weight."""
    runs.check_information(args)
    from agents.rewards import RewardWeights

    RewardWeights(env=args.reward_env, final=runs.reward_final(args))


def reward_from_hyperparams(args: argparse.Namespace, hp: dict[str, Any]) -> None:
    """A hyperparameter entry's ``reward_final`` (so a search can draw it) as ``--reward-final``
    when that is not given; ValueError if both are given and differ, or where the option would
    be refused (:func:`_check_reward`)."""
    if "reward_final" not in hp:
        return
    value = float(hp["reward_final"])
    if args.reward_final is not None and float(args.reward_final) != value:
        raise ValueError(
            f"--reward-final {args.reward_final} disagrees with the hyperparameters' "
            f"reward_final {value}"
        )
    args.reward_final = value
    _check_reward(args)


def _check_finetune(args: argparse.Namespace) -> None:
    """ValueError naming ``--finetune-pymunk`` or ``--finetune-n-envs`` where they cannot
    apply (:func:`agents.finetune.check_finetune`, against a resumed run's config)."""
    from agents.finetune import check_finetune

    config = None
    if args.resume:
        path = runs.run_dir_of(args.resume) / "config.yml"
        config = yaml.safe_load(path.read_text()) if path.exists() else None
    check_finetune(args, config)
