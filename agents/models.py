"""Model factories: hyperparameters as data (rl-baselines3-zoo YAML), one SB3 model per algorithm.

The YAML files in ``agents/hyperparams/`` are in rl-baselines3-zoo's format (keyed by env id),
so ``python -m rl_zoo3.train -conf agents/hyperparams/ppo.yml`` reads the same numbers as
``train.py``. Keys ``train.py`` understands besides the algorithm's own keyword arguments:
``n_timesteps``, ``policy``, ``n_envs``, ``normalize`` (a dict of ``VecNormalize`` keywords),
``env_kwargs`` (``gym.make`` keywords: task fields and ``max_episode_steps``),
``zero_init_action`` (PPO, SAC: the last layer of the policy's mean starts at zero, so a
residual policy starts as its planner, bit for bit), ``reward_final`` (train.py's
``--reward-final`` when that is not given, so a search can draw it). Schedules are written
``lin_<initial value>`` as in the zoo; nothing is ``eval``-ed.
"""

from __future__ import annotations

import copy
import importlib
from pathlib import Path
from typing import Any

import yaml

ALGOS = ("ppo", "sac", "dqn")
HYPERPARAMS_DIR = Path(__file__).parent / "hyperparams"
#: Keys of a hyperparameter entry that are not keyword arguments of the algorithm.
SPECIAL_KEYS = (
    "n_timesteps",
    "policy",
    "n_envs",
    "normalize",
    "env_kwargs",
    "zero_init_action",
    "reward_final",
)
_CLASSES = {
    "ppo": "stable_baselines3:PPO",
    "sac": "stable_baselines3:SAC",
    "dqn": "stable_baselines3:DQN",
}


def check_algo(algo: str) -> str:
    """``algo`` lower-cased, or ValueError naming the known ones."""
    name = str(algo).lower()
    if name not in ALGOS:
        raise ValueError(f"algo must be one of {list(ALGOS)}, got {algo!r}")
    return name


def algo_class(algo: str) -> type:
    """The Stable-Baselines3 class of ``algo`` (imports torch)."""
    module, cls = _CLASSES[check_algo(algo)].split(":")
    return getattr(importlib.import_module(module), cls)


def load_hyperparams(
    algo: str, env_id: str = "SensorlessPush-v0", path: str | Path | None = None
) -> dict[str, Any]:
    """The hyperparameter entry of ``env_id`` (or ``default``) in ``path`` (default: ours)."""
    algo = check_algo(algo)
    path = Path(path) if path is not None else HYPERPARAMS_DIR / f"{algo}.yml"
    with open(path) as f:
        table = yaml.safe_load(f) or {}
    if env_id in table:
        entry = table[env_id]
    elif "default" in table:
        entry = table["default"]
    else:
        raise ValueError(f"no hyperparameters for {algo}-{env_id} (nor 'default') in {path}")
    entry = copy.deepcopy(entry)
    entry.setdefault("policy", "MlpPolicy")
    entry.setdefault("n_envs", 1)
    entry.setdefault("env_kwargs", {})
    return entry


def algo_kwargs(hyperparams: dict[str, Any]) -> dict[str, Any]:
    """The keyword arguments of the SB3 constructor in a hyperparameter entry."""
    # copies: SB3 writes into the dicts it is given (SAC adds use_sde to policy_kwargs), and
    # these are the run's recorded hyperparameters
    kwargs = {k: copy.deepcopy(v) for k, v in hyperparams.items() if k not in SPECIAL_KEYS}
    for key in ("learning_rate", "clip_range"):
        if key in kwargs:
            kwargs[key] = _schedule(key, kwargs[key])
    return kwargs


def _schedule(key: str, value: Any) -> Any:
    """A zoo-style ``lin_<x>`` string as a linear schedule from x to 0; numbers unchanged."""
    if isinstance(value, str):
        kind, _, x = value.partition("_")
        if kind != "lin":
            raise ValueError(f"{key}: only 'lin_<value>' schedules are supported, got {value!r}")
        initial = float(x)
        return _Linear(initial)
    return float(value)


class _Linear:
    """Linear schedule ``progress_remaining * initial`` (picklable, unlike a lambda)."""

    def __init__(self, initial: float) -> None:
        self.initial = initial

    def __call__(self, progress_remaining: float) -> float:
        return progress_remaining * self.initial

    def __repr__(self) -> str:
        return f"lin_{self.initial}"


def make_model(
    algo: str,
    env: Any,
    hyperparams: dict[str, Any],
    *,
    seed: int | None = None,
    tensorboard_log: str | None = None,
    verbose: int = 0,
    device: str = "cpu",
) -> Any:
    """A fresh SB3 model of ``algo`` on ``env`` (a VecEnv) from a hyperparameter entry."""
    cls = algo_class(algo)
    model = cls(
        hyperparams.get("policy", "MlpPolicy"),
        env,
        seed=seed,
        tensorboard_log=tensorboard_log,
        verbose=verbose,
        device=device,
        **algo_kwargs(hyperparams),
    )
    if hyperparams.get("zero_init_action"):
        zero_action_layer(model)
    return model


def zero_action_layer(model: Any) -> None:
    """Zero the weights and bias of the layer that outputs the policy's mean action (PPO's
    ``action_net``, SAC's ``actor.mu``): the deterministic action is then exactly 0 for any
    observation, and the gradients still reach that layer (its inputs are not zero)."""
    import torch

    policy = model.policy
    layer = getattr(policy, "action_net", None)
    if layer is None and hasattr(policy, "actor"):
        layer = policy.actor.mu
    if not isinstance(layer, torch.nn.Linear):
        raise ValueError(f"zero_init_action needs PPO or SAC, got {type(model).__name__}")
    with torch.no_grad():
        layer.weight.zero_()
        layer.bias.zero_()


class _Dumper(yaml.SafeDumper):
    """Safe YAML without anchors and aliases (plain, readable config files)."""

    def ignore_aliases(self, data: Any) -> bool:
        return True


def dump_yaml(data: dict[str, Any], stream: Any) -> None:
    """Write ``data`` as plain YAML (keys in insertion order, no aliases)."""
    yaml.dump(data, stream, Dumper=_Dumper, sort_keys=False)
