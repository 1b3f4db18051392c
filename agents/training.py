"""The training loop behind ``train.py``: vectorized envs, callbacks, saving, resuming.

Every run folder says how its model was made::

    <out>/model.zip          final (or interrupted) model
    <out>/best_model.zip     lowest mean final error at a periodic evaluation (+ best_model.yml)
    <out>/config.yml         algorithm, task, hyperparameters, seed, versions, training stats
    <out>/args.yml           the parsed command-line arguments
    <out>/command.txt        the exact command line(s), one per (resumed) invocation
    <out>/evaluations.csv    the learning curve, beside the analytic planner on the same seeds
    <out>/checkpoints/       rolling checkpoints (+ replay buffer) for ``--resume``
    <out>/tb/                TensorBoard logs
"""

from __future__ import annotations

import argparse
import math
import platform
import shlex
import signal
import sys
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import yaml

import push_env
from agents import finetune, runs
from agents.finetune import FINETUNE_KEY, Finetune, check_finetune
from agents.models import algo_kwargs, check_algo, dump_yaml, load_hyperparams
from agents.options import (  # noqa: F401  (train.py's parser, imported from here too)
    build_parser,
    check_args,
    parse_set,
    randomize_option,
    reward_from_hyperparams,
)
from agents.tasks import TASKS_ENV_ID, StartPoses
from agents.training_envs import make_env, make_vec, model_env_kwargs  # noqa: F401
from agents.wrappers import PLANNER_ENV_ID
from push_env.seeds import resumed_seeds

TASK_KEYS = ("shape", "path", "observation")


def run_config(args: argparse.Namespace, hyperparams: dict[str, Any]) -> dict[str, Any]:
    """What a model was made from: the plain-data content of ``config.yml``."""
    shapes = list(args.shape)
    start = StartPoses(args.start_xy, math.radians(args.start_theta))
    env_kwargs = dict(hyperparams.get("env_kwargs", {}))
    if args.max_episode_steps is not None:
        env_kwargs["max_episode_steps"] = args.max_episode_steps
    task = {k: v for k, v in env_kwargs.items() if k != "max_episode_steps"}
    info = runs.information_of(args)
    task.update(path=args.path, observation="belief" if info else args.observation)
    randomize = randomize_option(getattr(args, "randomize", None))
    if randomize:  # the training world (and the periodic evaluations' world)
        task["randomize"] = randomize
    if args.algo == "dqn":
        task.setdefault("action_type", "discrete")
    multi = len(shapes) > 1 or start.active
    train_kwargs = {**task, "max_episode_steps": env_kwargs.get("max_episode_steps")}
    if getattr(args, "physics", "pymunk") != "pymunk":  # the training world only (checked)
        train_kwargs["physics"] = args.physics
    env_id = TASKS_ENV_ID if multi else push_env.ENV_ID
    if info:  # robust's belief model and action space, its information (agents.wrappers)
        env_id = PLANNER_ENV_ID
        train_kwargs.update(runs.planner_kwargs(args, train_kwargs.get("max_episode_steps")))
        if "reward" in train_kwargs:  # the reward's wrapper keeps the time limit (final term)
            train_kwargs.pop("max_episode_steps", None)
    # the planner's action space (contact and push length), but a discrete contact keeps its own
    from agents.wrappers import keeps_own_actions

    stroke = bool(info) and not keeps_own_actions(info, task)
    task_dict = push_env.PushTaskConfig(
        shape=shapes[0], **task, **({"push_length_action": True} if stroke else {})
    ).to_dict()
    if info:
        task_dict["belief_model"] = runs.belief_name(shapes[0], runs.base_of(args))
    if multi:
        train_kwargs.update(shapes=shapes, start_xy=start.xy, start_theta=start.theta)
    else:
        train_kwargs["shape"] = shapes[0]
    train_kwargs = {k: v for k, v in train_kwargs.items() if v is not None}
    probe = {}
    if info:  # what the pinned planner does on the run's task (checked when it resumes)
        from agents.base_planner import PROBE_KEY, BasePlanner, task_of

        base = BasePlanner.from_dict(train_kwargs["planner"])
        probe = {PROBE_KEY: base.probe(**task_of(train_kwargs))}
    return {
        "algo": args.algo,
        "env_id": env_id,
        "env_kwargs": train_kwargs,
        "task": task_dict,
        "tasks": {"shapes": shapes, "start_xy": start.xy, "start_theta": start.theta},
        "hyperparams": hyperparams,
        **probe,
        "seed": args.seed,
        "timesteps": args.timesteps,
        "n_envs": args.n_envs,
        "vec_env": args.vec_env,
        "versions": _versions(),
    }


def _versions() -> dict[str, str]:
    import stable_baselines3
    import torch

    return {
        "python": platform.python_version(),
        "torch": str(torch.__version__),
        "stable_baselines3": stable_baselines3.__version__,
        "gymnasium": gym.__version__,
        "sensorless_push": push_env.__version__,
    }


def eval_tasks(config: dict[str, Any]) -> list[Any]:
    """One evaluation task per training shape, on the full task (no training time limit)."""
    from agents.callbacks import EvalTask

    t = config["tasks"]
    start = StartPoses(t["start_xy"], t["start_theta"])
    if config["env_id"] != TASKS_ENV_ID and config["env_id"] != push_env.ENV_ID:  # wrapped
        from agents.rewards import REWARD_KEY

        # evaluated on the full task, its own reward, in pymunk (the truth)
        drop = ("max_episode_steps", REWARD_KEY, "physics")
        kw = {k: v for k, v in config["env_kwargs"].items() if k not in drop}
        return [EvalTask(name=kw["shape"], env_kwargs=kw, env_id=config["env_id"])]
    task = {k: config["task"][k] for k in ("path", "observation", "action_type", "n_actions")}
    extra = {
        k: v
        for k, v in config["env_kwargs"].items()
        if k not in ("max_episode_steps", "shape", "shapes", "start_xy", "start_theta", "physics")
        and k not in task
    }
    return [
        EvalTask(name=s, env_kwargs={**extra, **task, "shape": s}, start=start) for s in t["shapes"]
    ]


def rollout_steps(algo: str, hyperparams: dict[str, Any], n_envs: int) -> int:
    """The env steps SB3 collects between two training phases: PPO's ``n_steps`` (SB3's default
    2048) per env; an off-policy algorithm's ``train_freq`` in steps (else one) per env."""
    if algo == "ppo":
        return int(hyperparams.get("n_steps", 2048)) * n_envs
    freq = hyperparams.get("train_freq", 1)
    if isinstance(freq, list | tuple):  # [n, "step"] or [n, "episode"]
        freq = freq[0] if str(freq[1]).startswith("step") else 1
    return int(freq) * n_envs


def _latest_checkpoint(run: Path) -> Path:
    candidates = list((run / "checkpoints").glob("model_*_steps.zip"))
    if (run / "model.zip").exists():
        candidates.append(run / "model.zip")
    if not candidates:
        raise FileNotFoundError(f"nothing to resume in {run}")
    return max(candidates, key=lambda p: p.stat().st_mtime)


def _resume_source(path: str) -> tuple[Path, Path]:
    """(run folder, model zip) of ``--resume PATH``."""
    p = Path(path)
    if p.is_dir():
        return p, _latest_checkpoint(p)
    return runs.run_dir_of(path), p


def _write_yaml(path: Path, data: dict[str, Any]) -> None:
    with open(path, "w") as f:
        dump_yaml(data, f)


class SessionLog:
    """This session's line of ``config.yml``'s ``training``: written at every checkpoint too,
    so a session killed after one (a machine's time limit) keeps its pushes and wall time to
    that checkpoint, which its ``--resume`` continues from; the session's end replaces it."""

    def __init__(self, config: dict[str, Any], path: Path, start_steps: int) -> None:
        self.config, self.path, self.start_steps = config, path, start_steps
        self.past = list(config.get("training", {}).get("sessions", []))
        self.t0 = time.perf_counter()

    def write(self, num_timesteps: int, interrupted: bool, at_checkpoint: bool = False) -> None:
        """Record the session as of ``num_timesteps`` (at a checkpoint: so far)."""
        wall = time.perf_counter() - self.t0
        steps = num_timesteps - self.start_steps
        entry = {
            "steps": steps,
            "wall_s": round(wall, 1),
            "steps_per_s": round(steps / wall, 1) if wall > 0 else None,
            "interrupted": interrupted,
        }
        if at_checkpoint:
            entry["to_checkpoint"] = True  # the session may have gone on past it, unsaved
        history = [*self.past, entry]
        self.config["training"] = {
            "num_timesteps": num_timesteps,
            "wall_s": round(sum(h["wall_s"] for h in history), 1),
            "sessions": history,
        }
        _write_yaml(self.path, self.config)


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    """The parsed and checked options (:func:`check_args`: ValueError naming a bad one)."""
    args = build_parser().parse_args(argv)
    check_args(args)
    return args


def train(argv: list[str] | None = None, callbacks: list[Any] | None = None) -> Path:
    """Parse ``argv``, train, save; returns the run folder. ``callbacks``: extra SB3 callbacks."""
    args = parse_args(argv)
    if (
        args.resume
        and Path(args.resume).is_dir()
        and runs.is_done(Path(args.resume), args.timesteps, args.finetune_pymunk)
    ):
        print(f"{args.resume}: already trained to {args.timesteps or 'its'} timesteps")
        return Path(args.resume)
    if argv is None:  # the process's own command line, exactly
        command = shlex.join(getattr(sys, "orig_argv", [sys.executable, *sys.argv]))
    else:
        command = shlex.join(["python", "train.py", *argv])
    return run(args, command, callbacks)


def run(args: argparse.Namespace, command: str, extra: list[Any] | None = None) -> Path:
    """Train as ``args`` says; ``command`` goes to ``command.txt``."""
    import torch

    from agents.callbacks import PlannerEvalCallback, RollingCheckpoint, save_state
    from agents.models import algo_class, make_model

    torch.set_num_threads(max(1, args.torch_threads))
    resume_zip = None
    if args.resume:
        run_dir, resume_zip = _resume_source(args.resume)
        with open(run_dir / "config.yml") as f:
            config = yaml.safe_load(f)
        if args.timesteps is not None:
            config["timesteps"] = args.timesteps
        out = Path(args.out) if args.out else run_dir
    else:
        args.algo = check_algo(args.algo)
        hp = load_hyperparams(args.algo, push_env.ENV_ID, args.hyperparams)
        hp.update(parse_set(args.set))
        reward_from_hyperparams(args, hp)
        args.timesteps = int(args.timesteps or hp["n_timesteps"])
        args.n_envs = int(args.n_envs or hp["n_envs"])
        args.vec_env = args.vec_env or ("subproc" if args.n_envs > 1 else "dummy")
        config = run_config(args, hp)
        name = f"{args.algo}_{'-'.join(args.shape)}_{args.observation}"
        out = Path(args.out or Path("runs") / name)
    out.mkdir(parents=True, exist_ok=True)
    if not args.resume:
        _write_yaml(out / "args.yml", vars(args))
    with open(out / "command.txt", "a") as f:
        f.write(command + "\n")
    ft = check_finetune(args, config if args.resume else None)
    if ft is not None:
        config[FINETUNE_KEY] = ft.to_dict()
    _write_yaml(out / "config.yml", config)

    algo = config["algo"]
    hp = config["hyperparams"]
    sessions = len(config.get("training", {}).get("sessions", []))  # a resumed run: new episodes
    env_seed = resumed_seeds(config["seed"], sessions, config["n_envs"])[0]
    venv = make_vec(config, config["n_envs"], config["vec_env"], env_seed)
    if resume_zip is not None:
        norm = resume_zip.parent / "vecnormalize.pkl"
        if hasattr(venv, "obs_rms") and norm.exists():
            from stable_baselines3.common.vec_env import VecNormalize

            venv = VecNormalize.load(str(norm), venv.venv)
        model = algo_class(algo).load(
            resume_zip,
            env=venv,
            device=args.device,
            tensorboard_log=str(out / "tb"),
            custom_objects=algo_kwargs(
                {k: hp[k] for k in ("learning_rate", "clip_range") if k in hp}
            ),
        )
        buffer = resume_zip.parent / "replay_buffer.pkl"
        if hasattr(model, "replay_buffer") and buffer.exists():
            model.load_replay_buffer(buffer)
        lost = runs.discard_after(out, model.num_timesteps)
        note = f" ({lost} evaluation rows after it moved aside)" if lost else ""
        print(f"resuming {resume_zip} at {model.num_timesteps} steps{note}")
    else:
        runs.fresh_start(out)
        model = make_model(
            algo,
            venv,
            hp,
            seed=config["seed"],
            tensorboard_log=str(out / "tb"),
            verbose=args.verbose,
            device=args.device,
        )
    shapes = tuple(config["tasks"]["shapes"])
    log = SessionLog(config, out / "config.yml", model.num_timesteps)
    checkpoint = RollingCheckpoint(
        args.checkpoint_freq, out, on_save=lambda n: log.write(n, True, at_checkpoint=True)
    )
    callbacks = [checkpoint, *(extra or [])]
    if args.eval_freq > 0 and args.eval_episodes > 0:
        callbacks.append(
            PlannerEvalCallback(
                eval_tasks(config),
                shapes=shapes,
                out=out,
                eval_freq=args.eval_freq,
                episodes=args.eval_episodes,
                analytic=not args.no_analytic and resume_zip is None,
                at_start=bool(config["hyperparams"].get("zero_init_action")),
            )
        )
    start_steps = model.num_timesteps
    asked = int(config["timesteps"])
    rollout = rollout_steps(algo, hp, int(config["n_envs"]))
    total = -(-asked // rollout) * rollout  # SB3 collects whole rollouts: N rounded up to one
    if total != asked:
        print(f"--timesteps {asked}: training {total}, whole rollouts of {rollout} steps")
    ft = Finetune.of(config)
    learn = {"callback": callbacks, "progress_bar": not args.no_progress}
    learn["tb_log_name"] = algo.upper()
    log.t0 = time.perf_counter()
    interrupted = False
    try:
        if start_steps < total:
            model.learn(total - start_steps, reset_num_timesteps=resume_zip is None, **learn)
        if ft.timesteps and model.num_timesteps < total + ft.timesteps:
            venv.close()  # on to the pymunk world (agents.finetune)
            model, venv = finetune.switch(
                model, config, out, env_seed, device=args.device, tensorboard_log=str(out / "tb")
            )
            model.learn(total + ft.timesteps - model.num_timesteps, **learn,
                        reset_num_timesteps=False)  # fmt: skip
    except KeyboardInterrupt:
        interrupted = True
        print(f"\ninterrupted at {model.num_timesteps} steps: saving {out / 'model.zip'}")
    wall = time.perf_counter() - log.t0
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)  # a second Ctrl-C must not cut it
    try:
        save_state(model, out / "model.zip")
        log.write(model.num_timesteps, interrupted)
    finally:
        signal.signal(signal.SIGINT, previous)
        venv.close()
    print(
        f"{'interrupted' if interrupted else 'done'}: {model.num_timesteps} steps in "
        f"{wall:.0f} s ({(model.num_timesteps - start_steps) / max(wall, 1e-9):.0f} steps/s); "
        f"model {out / 'model.zip'}"
    )
    return out


def main(argv: list[str] | None = None, callbacks: list[Any] | None = None) -> int:
    """Entry point of ``train.py``; exit code 130 after Ctrl-C (the model is saved), 2 with one
    line for a bad option (``--randomize``'s key or value, say), 2 with one
    line naming the ``rl`` extra when torch or stable-baselines3 is not installed."""
    from baselines.registry import EXTRAS

    try:
        parse_args(argv)
    except ValueError as exc:  # a bad option: one line, as argparse's exit code
        print(f"train.py: error: {exc}", file=sys.stderr)
        return 2
    try:
        out = train(argv, callbacks)
    except ModuleNotFoundError as exc:
        if (exc.name or "").split(".")[0] not in EXTRAS["rl"]:
            raise
        print('train.py needs the rl extra: pip install -e ".[rl]"', file=sys.stderr)
        return 2
    with open(out / "config.yml") as f:
        sessions = yaml.safe_load(f)["training"]["sessions"]
    return 130 if sessions[-1]["interrupted"] else 0
