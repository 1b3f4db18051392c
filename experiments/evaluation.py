"""Run policies on SensorlessPush tasks and collect the metrics users compare planners by."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym

import push_env  # noqa: F401  (registers the env)
from experiments.stats import mean_ci
from push_env.rollout import METRICS, SUCCESS_M, EpisodeResult, run_episode
from push_env.rollout import summarize as rollout_summary

__all__ = [
    "METRICS",
    "SUCCESS_M",
    "EpisodeResult",
    "evaluate",
    "evaluate_spec",
    "run_episode",
    "summarize",
]


def evaluate(
    make_policy: Callable[[gym.Env], Any],
    env_kwargs: dict[str, Any] | None = None,
    *,
    episodes: int = 20,
    seed: int = 0,
    progress: bool = True,
    desc: str = "episodes",
) -> list[EpisodeResult]:
    """Run ``episodes`` episodes with seeds ``seed, seed+1, ...`` on one env of the task."""
    from tqdm.auto import tqdm

    env = gym.make(push_env.ENV_ID, **(env_kwargs or {}))
    policy = make_policy(env)
    results = []
    for k in tqdm(range(episodes), desc=desc, disable=not progress, leave=False):
        results.append(run_episode(env, policy, seed + k))
    env.close()
    return results


def summarize(results: Sequence[EpisodeResult]) -> dict[str, Any]:
    """:func:`push_env.rollout.summarize` with the 95 % Student-t interval of the final error."""
    return rollout_summary(results, interval=lambda v: mean_ci(v)[1:])


def evaluate_spec(
    name: str,
    spec: Any,
    task: dict[str, Any] | None = None,
    *,
    episodes: int = 20,
    seed: int = 0,
    progress: bool = True,
) -> dict[str, Any]:
    """``sensorless-push evaluate``'s document for the registry entry ``spec`` of policy
    ``name`` on ``task`` (gym.make keywords): ``policy``, ``task`` (the env keywords, a model
    object as belief omitted), ``episodes`` (seed and :data:`METRICS` of each) and ``summary``."""
    env_kwargs = spec.env_kwargs(**(task or {}))
    results = evaluate(
        lambda env: spec.build(env.unwrapped.task),
        env_kwargs,
        episodes=episodes,
        seed=seed,
        progress=progress,
        desc=name,
    )
    shown = {k: v for k, v in env_kwargs.items() if k != "belief_model" or isinstance(v, str)}
    return {
        "policy": name,
        "task": shown,
        "episodes": [{k: r.metrics()[k] for k in ("seed", *METRICS)} for r in results],
        "summary": summarize(results),
    }
