"""Roll out a policy on SensorlessPush-v0 and collect the metrics users compare policies by.

Any policy with Stable-Baselines3's ``predict`` works. This is the env's own floor, so that
training callbacks (agents), experiments and the CLI all measure episodes the same way.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

METRICS = (
    "pushes",
    "final_error_m",
    "mean_lateral_error_m",
    "max_lateral_error_m",
    "terminated",
    "wall_s",
)
SUCCESS_M = 0.1  # [m] final error counted as a success, in every summary, table and printout


@dataclass
class EpisodeResult:
    """Metrics of one episode, plus its trajectory for plots."""

    seed: int
    pushes: int
    final_error_m: float
    mean_lateral_error_m: float
    max_lateral_error_m: float
    terminated: bool
    wall_s: float
    decision_s: float  # wall time spent in the policy's predict, all pushes
    overlaps: int
    misses: int
    unreachable: int
    true_poses: np.ndarray
    belief_poses: np.ndarray
    contacts: np.ndarray
    #: wall time of each push's predict [s] (their sum is ``decision_s``)
    decision_times_s: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def metrics(self) -> dict[str, Any]:
        d = asdict(self)
        for key in ("true_poses", "belief_poses", "contacts", "decision_times_s"):
            d.pop(key)
        return d


def run_episode(env: gym.Env, policy: Any, seed: int, options: dict | None = None) -> EpisodeResult:
    """Roll out one episode of ``policy`` (anything with SB3's ``predict``) on ``env``."""
    t0 = time.perf_counter()
    obs, info = env.reset(seed=seed, options=options)
    lateral = []
    overlaps = misses = unreachable = 0
    times: list[float] = []
    state = None
    start = np.ones((1,), dtype=bool)
    while True:
        t1 = time.perf_counter()
        action, state = policy.predict(obs, state=state, episode_start=start, deterministic=True)
        times.append(time.perf_counter() - t1)
        start = np.zeros((1,), dtype=bool)
        obs, _, terminated, truncated, info = env.step(action)
        lateral.append(info["lateral_error"])
        overlaps += info["overlap"]
        misses += info["missed"]
        unreachable += not info["reachable"]
        if terminated or truncated:
            break
    hist = env.unwrapped.history
    return EpisodeResult(
        seed=seed,
        pushes=int(info["pushes"]),
        final_error_m=float(info["final_error"]),
        mean_lateral_error_m=float(np.mean(lateral)),
        max_lateral_error_m=float(np.max(lateral)),
        terminated=bool(terminated),
        wall_s=time.perf_counter() - t0,
        decision_s=float(sum(times)),
        overlaps=overlaps,
        misses=misses,
        unreachable=unreachable,
        true_poses=hist["true"],
        belief_poses=hist["belief"],
        contacts=hist["contacts"],
        decision_times_s=np.asarray(times),
    )


def summarize(
    results: Sequence[EpisodeResult],
    interval: Callable[[np.ndarray], tuple[float, float]] | None = None,
) -> dict[str, Any]:
    """Mean of each metric, plus median/90th percentile of the final error, its interval
    (``interval(final_errors) -> (lo, hi)``, when given) and the share of successes (final
    error <= ``SUCCESS_M``)."""
    rows = [r.metrics() for r in results]
    out: dict[str, Any] = {}
    for key in METRICS:
        out[key] = float(np.mean([r[key] for r in rows]))
    final = np.array([r["final_error_m"] for r in rows])
    out["final_error_median_m"] = float(np.median(final))
    out["final_error_p90_m"] = float(np.percentile(final, 90))
    if interval is not None:
        out["final_error_ci95_m"] = interval(final)
    out["success_rate"] = float(np.mean(final <= SUCCESS_M))
    out["decision_ms"] = float(
        1e3 * sum(r.decision_s for r in results) / max(sum(r.pushes for r in results), 1)
    )
    return out


def decision_ms(results: Sequence[EpisodeResult]) -> dict[str, float]:
    """The median and the 99th percentile of every push's decision time [ms] of ``results``."""
    ms = 1e3 * np.concatenate([np.asarray(r.decision_times_s, dtype=float) for r in results])
    return {"median": float(np.median(ms)), "p99": float(np.percentile(ms, 99))}
