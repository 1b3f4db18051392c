"""What the studies of ``robust`` share: its env in a preset's world, its planner with changed
settings, and a policy wrapper that records the actions (and their digest)."""

from __future__ import annotations

import hashlib
from dataclasses import replace
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import push_env
from baselines import registry
from baselines.particles import ParticlePlanner
from calibrate.task_models import TaskModels
from calibrate.variants import variant_models
from experiments.provenance import provenance, stamp
from push_env.randomize import randomize_preset

__all__ = ["Recorder", "digest", "robust_env", "robust_planner", "stamped"]

REPO = Path(__file__).resolve().parents[1]  # the checkout the studies run from


def robust_env(preset: str | None, **task: Any) -> gym.Env:
    """robust's env of the task of keywords ``task`` (none: the default task), in the world of
    ``preset`` (None: nominal)."""
    randomize = {} if preset is None else randomize_preset(preset)
    kwargs = registry.make("robust").env_kwargs(**task, randomize=randomize)
    return gym.make(push_env.ENV_ID, **kwargs)


def robust_planner(task: Any, settings: dict[str, Any], prior: dict[str, Any]) -> ParticlePlanner:
    """robust's planner on ``task`` with ``settings`` (ParticleSettings fields) and ``prior``
    (PhysicsPrior fields) changed from the shipped ones."""
    models = variant_models(TaskModels.of_task(task), replace(registry.PRIOR, **prior))
    return ParticlePlanner.from_task(task, models, replace(registry.ROBUST_SETTINGS, **settings))


class Recorder:
    """A policy that remembers the actions of the policy it wraps."""

    def __init__(self, policy: Any) -> None:
        self.policy = policy
        self.actions: list[np.ndarray] = []

    def predict(self, observation: Any, **kwargs: Any) -> tuple[Any, Any]:
        """The wrapped policy's action, remembered."""
        action, state = self.policy.predict(observation, **kwargs)
        self.actions.append(np.asarray(action))
        return action, state


def digest(actions: list[np.ndarray]) -> str:
    """A short digest of a plan (its actions as float32)."""
    return hashlib.sha1(np.asarray(actions, dtype=np.float32).tobytes()).hexdigest()[:12]


def stamped(doc: dict[str, Any]) -> dict[str, Any]:
    """A study's JSON document with the checkout's provenance (commit, dirty, diff hash,
    package versions) at its top level."""
    return stamp(doc, provenance(REPO))
