"""The training reward of ``SensorlessPushPlanner-v0`` (:mod:`agents.wrappers`): the env's
per-push reward reweighted plus a final-error term, as data (:class:`RewardWeights`) and as a
wrapper (:class:`TrainingReward`). The reward may use the simulator's truth; the observation
never does."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np

REWARD_KEY = "reward"  # the training reward's weights (:class:`RewardWeights`), plain data


@dataclass(frozen=True)
class RewardWeights:
    """The training reward of ``SensorlessPushPlanner-v0`` (:class:`TrainingReward`), as data.

    ``env`` weighs the env's per-push reward (progress minus lateral error minus the
    unreachable penalty); ``final`` [1/m] charges the true final error at the episode's end,
    which is what the arena scores and what nothing in the env's reward asks for; the episode
    is truncated after ``time_limit`` pushes (the training time limit, so that the final term
    is charged there too; None: the env's own ``max_pushes``). The reward may use the
    simulator's truth; the observation never does.
    """

    env: float = 1.0  # [-]
    final: float = 0.0  # [1/m]
    time_limit: int | None = None  # [pushes]

    def __post_init__(self) -> None:
        for name in ("env", "final"):
            v = getattr(self, name)
            if (
                isinstance(v, bool)
                or not isinstance(v, int | float)
                or not (np.isfinite(v) and v >= 0)
            ):
                raise ValueError(f"RewardWeights.{name} must be finite and >= 0, got {v!r}")
        t = self.time_limit
        if t is not None and (isinstance(t, bool) or not isinstance(t, int) or t < 1):
            raise ValueError(f"RewardWeights.time_limit must be a positive integer, got {t!r}")

    @classmethod
    def of(cls, data: dict[str, Any] | None) -> RewardWeights | None:
        """From a run's plain data (None: the env's reward unchanged); ValueError naming an
        unknown key."""
        if data is None:
            return None
        bad = sorted(set(data) - {"env", "final", "time_limit"})
        if bad:
            raise ValueError(f"unknown reward weight(s) {bad}; known: env, final, time_limit")
        return cls(**data)


class TrainingReward(gym.Wrapper):
    """The env's reward reweighted, plus the final-error term, each term a method; the terms
    go into ``info["reward_terms"]`` (``env_weighted``, ``final``). Under the information
    wrappers, so it sees the env's own ``info``; truncates at ``weights.time_limit``."""

    def __init__(self, env: gym.Env, weights: RewardWeights) -> None:
        super().__init__(env)
        self.weights = weights
        self._pushes = 0

    def reset(self, **kwargs: Any) -> tuple[Any, dict[str, Any]]:
        self._pushes = 0
        return self.env.reset(**kwargs)

    def env_term(self, reward: float) -> float:
        """The env's per-push reward, weighted."""
        return self.weights.env * float(reward)

    def final_term(self, info: dict[str, Any], ended: bool) -> float:
        """Minus ``final`` times the true CoM's distance from the path's end, at the end."""
        if not ended or self.weights.final == 0:
            return 0.0
        return -self.weights.final * float(info["final_error"])

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._pushes += 1
        limit = self.weights.time_limit
        if limit is not None and self._pushes >= limit and not terminated:
            truncated = True
        ended = bool(terminated or truncated)
        if ended and "final_error" not in info:  # the time limit, not the env, ended it
            info["final_error"] = self.env.unwrapped.task.path.final_error(info["true_pose"])
        terms = {"env_weighted": self.env_term(reward), "final": self.final_term(info, ended)}
        info["reward_terms"] = {**info.get("reward_terms", {}), **terms}
        return obs, float(sum(terms.values())), terminated, truncated, info
