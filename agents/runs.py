"""Run folders of ``train.py``: the planner-information options and resuming a killed run.

- :func:`information_of`: what ``--observation belief+spread`` and ``--residual robust`` make
  of a run (``SensorlessPushPlanner-v0``'s keywords, :mod:`agents.wrappers`).
- ``--resume`` with no value resumes the ``--out`` folder if it holds a checkpoint and starts it
  afresh otherwise (:func:`auto_resume`), so ``train.py --seeds 0,1,2 --out DIR --resume``
  continues every seed's folder where it stopped, a killed one included.
- A killed run has evaluation rows (and maybe a ``best_model.zip``) from steps after its last
  checkpoint, which the resumed run will train again: :func:`discard_after` moves them aside
  (``evaluations_discarded.csv``, ``best_model_discarded.zip``), so the learning curve is one
  line of the models that continue.
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path
from typing import Any

import yaml

AUTO = "auto"  # ``--resume`` without a value: the --out folder, if it has a checkpoint
SPREAD = "belief+spread"  # the --observation of the planner's belief and particle spread
CALIBRATED = "calibrated"  # the --observation of the planner's (calibrated) belief only
RESIDUALS = ("robust", "robust-nominal", "robust-plan")  # planners a residual is added to (BASES)
BEST_META = "best_model.yml"  # timesteps and final error of the evaluation that saved it


def information_of(args: argparse.Namespace) -> str | None:
    """``"belief"``, ``"spread"``, ``"residual"`` or None (a plain SensorlessPush run)."""
    if getattr(args, "residual", None):
        return "residual"
    return {SPREAD: "spread", CALIBRATED: "belief"}.get(args.observation)


def reward_final(args: argparse.Namespace) -> float:
    """``--reward-final`` (0 when not given; a hyperparameter entry's ``reward_final`` sets it
    then, see :func:`agents.training.run`)."""
    return float(getattr(args, "reward_final", None) or 0.0)


def check_information(args: argparse.Namespace) -> None:
    """ValueError naming an option the planner's information cannot train with."""
    info = information_of(args)
    if info is None and (reward_final(args) != 0.0 or args.reward_env != 1.0):
        raise ValueError(
            "--reward-final/--reward-env shape the planner's information runs only: give "
            f"--residual or --observation {SPREAD}"
        )
    if info is None:
        return
    what = "--residual" if info == "residual" else f"--observation {args.observation}"
    if info == "residual" and args.observation not in ("belief", SPREAD):
        raise ValueError(
            "--residual is sensorless and observes belief+spread and the proposal: "
            f"--observation must be belief or belief+spread, got {args.observation}"
        )
    if args.algo == "dqn" and info != "belief":
        raise ValueError(f"{what} needs a continuous action (contact and push length): ppo or sac")
    if len(args.shape) > 1 or args.start_xy > 0 or args.start_theta > 0:
        raise ValueError(f"{what} trains on one shape from the task's start (no --start-xy/theta)")


def base_of(args: argparse.Namespace) -> Any:
    """The base planner of a run, as the code defines it now (``--residual``'s; ``robust`` for
    ``--observation belief+spread``) on the run's task (shape and path):
    :class:`agents.base_planner.BasePlanner`."""
    from agents.base_planner import DEFAULT, BasePlanner

    task = {"shape": args.shape[0], "path": args.path}
    return BasePlanner.current(getattr(args, "residual", None) or DEFAULT, **task)


def planner_kwargs(args: argparse.Namespace, time_limit: int | None = None) -> dict[str, Any]:
    """``SensorlessPushPlanner-v0`` keywords of a run (without the task's), the base planner's
    full record among them (``planner``: pinned for the run's life) and, with
    ``--reward-final/--reward-env``, the training reward's weights (``reward``, with the
    training ``time_limit`` in it)."""
    from agents.rewards import REWARD_KEY, RewardWeights

    info = information_of(args)
    out: dict[str, Any] = {"information": info, "planner": base_of(args).to_dict()}
    final, env = reward_final(args), float(getattr(args, "reward_env", 1.0))
    if final != 0.0 or env != 1.0:
        weights = RewardWeights(env=env, final=final, time_limit=time_limit)
        out[REWARD_KEY] = {"env": weights.env, "final": weights.final, "time_limit": time_limit}
    if info == "residual":
        out.update(residual_contact=args.residual_contact, residual_stroke=args.residual_stroke)
    return out


def belief_name(shape: str, base: Any = None) -> str:
    """The name of the belief model the planner's env believes with (the calibrated one)."""
    from agents.wrappers import planner_env_kwargs

    model = planner_env_kwargs(base, shape=shape)["belief_model"]
    return str(getattr(model, "name", type(model).__name__))


def add_options(p: argparse.ArgumentParser) -> None:
    """train.py's ``--observation`` and the hybrid's ``--residual`` options."""
    p.add_argument(
        "--observation",
        choices=["belief", "true", CALIBRATED, SPREAD],
        default="belief",
        help=f"{CALIBRATED}: the belief of robust's calibrated model (not the paper's) with the "
        f"algorithm's action space (DQN: a discrete contact; PPO, SAC: contact and push length); "
        f"{SPREAD}: that belief, the spread of robust's particles and its action space "
        "(contact and push length; agents.wrappers)",
    )
    p.add_argument(
        "--residual",
        choices=RESIDUALS,
        default=None,
        help="train a bounded residual on the push this planner proposes (robust+residual); "
        f"the observation is {SPREAD} and the proposal",
    )
    p.add_argument(
        "--residual-contact",
        type=float,
        default=0.05,
        help="a residual of 1 moves the contact by this fraction of the perimeter",
    )
    p.add_argument(
        "--reward-final",
        type=float,
        default=None,
        metavar="W",
        help="[1/m] with the planner's information: add -W times the true final error at the "
        "end of every training episode (the arena's score; agents.wrappers.RewardWeights); "
        "default: the hyperparameters' reward_final, else 0",
    )
    p.add_argument(
        "--reward-env",
        type=float,
        default=1.0,
        metavar="W",
        help="with the planner's information: weight of the env's per-push reward",
    )
    p.add_argument(
        "--residual-stroke",
        type=float,
        default=0.25,
        help="a residual of 1 changes the stroke by this many steps",
    )


# ------------------------------------------------------------------------------ resuming
def has_checkpoint(run: Path) -> bool:
    """Whether ``run`` holds a model to resume (a checkpoint or model.zip) and its config."""
    if not (run / "config.yml").exists():
        return False
    return (run / "model.zip").exists() or any((run / "checkpoints").glob("model_*_steps.zip"))


def auto_resume(args: argparse.Namespace) -> None:
    """``--resume`` (no value): ``args.resume`` becomes ``--out`` if it has a checkpoint, else
    None (a fresh start). ValueError without ``--out`` or when an option given disagrees with
    the run's config.yml (the resumed run keeps its own)."""
    if args.resume != AUTO:
        return
    if not args.out:
        raise ValueError("--resume without a value resumes --out: give --out")
    run = Path(args.out)
    if not has_checkpoint(run):
        args.resume = None
        return
    config = yaml.safe_load((run / "config.yml").read_text())
    if args.algo != config["algo"]:
        raise ValueError(f"--algo {args.algo} differs from {run}'s {config['algo']!r}")
    info = config.get("env_kwargs", {}).get("information")
    if info != information_of(args):
        raise ValueError(f"{run} was trained with information={info!r}: give the same options")
    check_resumed_planner(run, args, config)
    if args.randomize is not None:
        if randomize_option(args.randomize) != config["task"].get("randomize", {}):
            raise ValueError(f"--randomize {args.randomize} differs from {run}'s world")
        args.randomize = None  # the run's config has it
    args.resume = str(run)


def check_resumed_planner(
    run: Path, args: argparse.Namespace, config: dict[str, Any] | None = None
) -> None:
    """ValueError unless resuming ``run`` trains on the base planner it started on
    (:func:`agents.base_planner.check_resume`); a run without the planner's information has
    none to check."""
    if config is None:
        path = run / "config.yml"
        if not path.exists():
            return  # nothing to resume there: training says so
        config = yaml.safe_load(path.read_text())
    info = config.get("env_kwargs", {}).get("information")
    if info is None:
        return
    if info == "belief":  # of the planner only its belief model reaches the agent
        was, now = config["task"].get("belief_model"), belief_name(config["task"]["shape"])
        if was != now:
            raise ValueError(
                f"{run} trained on the belief of {was!r}, the planner's belief is now {now!r}: "
                "it will not continue on another belief; start a new run"
            )
        return
    from agents.base_planner import check_resume

    check_resume(run, config, getattr(args, "residual", None))


def is_done(run: Path, timesteps: int | None, finetune: int | None = None) -> bool:
    """Whether ``run`` finished its training (to ``timesteps`` if given, plus its pymunk
    phase: ``finetune`` pushes if given, else the run's own)."""
    config = yaml.safe_load((run / "config.yml").read_text())
    done = config.get("training", {}).get("num_timesteps")
    sessions = config.get("training", {}).get("sessions", [])
    target = timesteps if timesteps is not None else config["timesteps"]
    if finetune is None:
        finetune = config.get("finetune", {}).get("timesteps", 0)
    target += finetune
    return done is not None and done >= target and not (sessions and sessions[-1]["interrupted"])


def steps_of(zip_path: Path) -> int:
    """The timesteps of a saved model (the ``num_timesteps`` in its zip; no torch)."""
    import json
    import zipfile

    with zipfile.ZipFile(zip_path) as z:
        return int(json.loads(z.read("data"))["num_timesteps"])


def discard_after(run: Path, steps: int) -> int:
    """Move the evaluation rows of ``run`` after ``steps`` (and a best model saved after it)
    aside; returns the number of rows moved."""
    path = run / "evaluations.csv"
    if not path.exists():
        return 0
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    keep = [r for r in body if int(r[0]) <= steps]
    lost = [r for r in body if int(r[0]) > steps]
    if lost:
        side = run / "evaluations_discarded.csv"
        new = not side.exists()
        with open(side, "a", newline="") as f:
            w = csv.writer(f)
            if new:
                w.writerow(head)
            w.writerows(lost)
        with open(path, "w", newline="") as f:
            csv.writer(f).writerows([head, *keep])
    meta = run / BEST_META
    if meta.exists() and int(yaml.safe_load(meta.read_text())["timesteps"]) > steps:
        (run / "best_model.zip").replace(run / "best_model_discarded.zip")
        meta.replace(run / "best_model_discarded.yml")
    return len(lost)


def fresh_start(run: Path) -> None:
    """A fresh run in a folder with leftovers of one killed before its first checkpoint: their
    evaluations and best model go aside."""
    if (run / "evaluations.csv").exists():
        discard_after(run, -1)
        (run / "evaluations.csv").unlink()
    for name in ("best_model.zip", BEST_META):
        if (run / name).exists():
            (run / name).replace(run / name.replace("best_model", "best_model_discarded"))


def randomize_option(value: str | None) -> dict[str, Any]:
    """``--randomize`` (:func:`push_env.randomize.parse_randomize`), validated as gym.make
    validates it (ValueError naming the bad value); its plain-data form (ranges as lists)."""
    import push_env
    from push_env.randomize import parse_randomize

    out = parse_randomize(value)
    return push_env.PushTaskConfig(randomize=out).to_dict()["randomize"] if out else {}


def run_dir_of(path: str) -> Path:
    """The run folder of ``--resume PATH`` (a folder or a model zip in it)."""
    p = Path(path)
    if p.is_dir():
        return p
    return p.parent.parent if p.parent.name == "checkpoints" else p.parent
