"""Learned contact selection: Stable-Baselines3 agents for SensorlessPush-v0.

- ``agents.models``: hyperparameters as data (``agents/hyperparams/*.yml``, rl-zoo format) and
  one model factory per algorithm (PPO, SAC on the continuous contact; DQN on the discrete one).
- ``agents.tasks``: ``SensorlessPushTasks-v0``, a task distribution (shapes, start poses).
- ``agents.wrappers``: ``SensorlessPushPlanner-v0``, the robust planner's information (belief,
  particle spread, its proposed push) as an observation, and the hybrid's residual action.
- ``agents.runs``: run folders: the planner-information options, resuming a killed run.
- ``agents.callbacks``: evaluation against the analytic planner, rolling checkpoints.
- ``agents.training``: the loop behind ``train.py``.
- ``agents.policy``: :func:`load_policy`, a trained model as a policy with SB3's ``predict``.
- ``agents.pretrained``: the shipped agents (``--policy learned``); importing ``agents``
  registers them (and ``model.zip`` paths) in :mod:`baselines.registry`.
- ``experiments.compare``: ``sensorless-push compare``.

Importing ``agents`` (or ``agents.pretrained``, ``experiments.compare``) does not import torch;
loading or training a model does.
"""

from __future__ import annotations

from typing import Any

from agents import pretrained  # noqa: F401  (registers the shipped agents' policy names)
from agents.models import ALGOS
from agents.tasks import TASKS_ENV_ID, register
from agents.wrappers import PLANNER_ENV_ID
from agents.wrappers import register as _register_planner_env

__all__ = ["ALGOS", "PLANNER_ENV_ID", "TASKS_ENV_ID", "load_policy"]

register()
_register_planner_env()


def load_policy(path: str, env: Any = None) -> Any:
    """A trained model (run folder or ``.zip``) as a policy for ``env`` with SB3's ``predict``."""
    from agents.policy import load_policy as _load

    return _load(path, env)
