"""``train.py --physics model --finetune-pymunk N``: after its ``--timesteps`` in the model world,
the same model trains N more pushes in the pymunk world (the truth).

The world follows from the model's step count, so a resumed run continues in the right one: below
the model-world budget in the model world, beyond it in pymunk, on ``--finetune-n-envs`` envs.
The model at the switch is kept (``model_world.zip``) to compare with what pymunk made of it.
PPO keeps its rollout size in pushes (``n_steps`` scaled to the new number of envs); SAC and DQN
start a new replay buffer in pymunk (the model world's transitions are not the truth's).
"""

from __future__ import annotations

import argparse
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

FINETUNE_KEY = "finetune"  # a run's config.yml: the pymunk phase (:class:`Finetune`)
SWITCH_MODEL = "model_world.zip"  # the model when the model world's budget was reached

__all__ = ["FINETUNE_KEY", "SWITCH_MODEL", "Finetune", "check_finetune", "pymunk_config"]


@dataclass(frozen=True)
class Finetune:
    """The pymunk phase of a model-world run: ``timesteps`` pushes on ``n_envs`` envs."""

    timesteps: int = 0
    n_envs: int = 8

    def __post_init__(self) -> None:
        for name, least in (("timesteps", 0), ("n_envs", 1)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < least:
                raise ValueError(f"--finetune-{name.replace('_', '-')} must be an integer >= "
                                 f"{least}, got {v!r}")  # fmt: skip

    @classmethod
    def of(cls, config: dict[str, Any]) -> Finetune:
        """A run's (none: no pymunk phase)."""
        return cls(**config.get(FINETUNE_KEY, {}))

    def to_dict(self) -> dict[str, int]:
        return asdict(self)


def check_finetune(args: argparse.Namespace, resumed: dict[str, Any] | None) -> Finetune | None:
    """The pymunk phase ``args`` ask for (None: the run's own, if resumed); ValueError naming
    ``--finetune-pymunk`` on a run that does not train in the model world."""
    n, k = getattr(args, "finetune_pymunk", None), getattr(args, "finetune_n_envs", None)
    if n is None and k is None:
        return None
    was = Finetune.of(resumed) if resumed else Finetune()
    ft = Finetune(was.timesteps if n is None else n, was.n_envs if k is None else k)
    physics = (resumed or {}).get("env_kwargs", {}).get("physics", args.physics)
    if ft.timesteps and physics != "model":
        raise ValueError(
            f"--finetune-pymunk {ft.timesteps} continues a model-world run in pymunk: "
            f"this run trains in {physics} (give --physics model)"
        )
    return ft


def pymunk_config(config: dict[str, Any]) -> dict[str, Any]:
    """The run's config for the pymunk phase: the same task without ``physics``, on the
    phase's envs (one process each)."""
    ft = Finetune.of(config)
    kw = {k: v for k, v in config["env_kwargs"].items() if k != "physics"}
    return {**config, "env_kwargs": kw, "n_envs": ft.n_envs, "vec_env": "subproc"}


def custom_objects(algo: str, hp: dict[str, Any], n_envs: int, ft: Finetune) -> dict[str, Any]:
    """What loading the model for the pymunk phase changes: PPO's ``n_steps``, so that a
    rollout stays ``n_steps * n_envs`` pushes."""
    if algo != "ppo":
        return {}
    rollout = int(hp.get("n_steps", 2048)) * n_envs
    return {"n_steps": max(1, -(-rollout // ft.n_envs))}


def switch(model: Any, config: dict[str, Any], out: Path, seed: int, **load: Any) -> Any:
    """The model reloaded on the pymunk phase's envs (the model at the switch saved as
    :data:`SWITCH_MODEL`); returns (model, its VecEnv)."""
    from agents.callbacks import save_state
    from agents.models import algo_class
    from agents.training_envs import make_vec

    ft = Finetune.of(config)
    path = out / SWITCH_MODEL
    if not path.exists():  # the first switch; a resumed pymunk phase keeps the first one
        save_state(model, path)
    src = out / "model.zip"
    save_state(model, src)
    pconfig = pymunk_config(config)
    venv = make_vec(pconfig, ft.n_envs, "subproc", seed)
    norm = out / "vecnormalize.pkl"
    if hasattr(venv, "obs_rms") and norm.exists():  # the statistics the model was trained on
        from stable_baselines3.common.vec_env import VecNormalize

        venv = VecNormalize.load(str(norm), venv.venv)
    objects = custom_objects(config["algo"], config["hyperparams"], int(config["n_envs"]), ft)
    model = algo_class(config["algo"]).load(src, env=venv, custom_objects=objects, **load)
    return model, venv
