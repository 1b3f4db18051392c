"""Every push's decision time is kept by the rollout, and the robustness document's ``run`` part
gives each cell's median and 99th percentile of one decision (docs/robust-prior.md's tables)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

import push_env
from experiments.robustness import NOMINAL, Setup, robustness, untimed
from push_env.rollout import EpisodeResult, decision_ms, run_episode


class _Slow:
    """A policy whose every decision takes at least ``pause`` seconds (a fixed push)."""

    def __init__(self, pause: float) -> None:
        self.pause = pause
        self.calls = 0

    def predict(self, obs, state=None, episode_start=None, deterministic=False):
        import time

        self.calls += 1
        time.sleep(self.pause)
        return np.array([0.5], dtype=np.float32), state


def test_each_push_decision_time_is_kept_and_sums_to_the_episode_total():
    env = gym.make(push_env.ENV_ID, max_pushes=4)
    policy = _Slow(0.01)
    r = run_episode(env, policy, seed=10000)
    assert len(r.decision_times_s) == policy.calls == r.pushes
    assert np.all(r.decision_times_s >= 0.01)
    assert np.isclose(r.decision_times_s.sum(), r.decision_s)
    assert "decision_times_s" not in r.metrics()  # per-episode JSON stays as it was


def _result(times: list[float]) -> EpisodeResult:
    z = np.zeros((0, 3))
    return EpisodeResult(
        0,
        len(times),
        0.0,
        0.0,
        0.0,
        True,
        1.0,
        sum(times),
        0,
        0,
        0,
        z,
        z,
        z,
        decision_times_s=np.asarray(times),
    )


def test_decision_percentiles_pool_every_push_of_every_episode():
    a = _result([0.001] * 99)
    b = _result([0.5])  # one slow decision among a hundred: the p99, not the median
    out = decision_ms([a, b])
    assert out["median"] == 1.0
    assert 1.0 < out["p99"] < 500.0
    assert decision_ms([b])["median"] == 500.0


def test_the_robustness_run_part_holds_each_cells_decision_times():
    doc = robustness(
        Setup(("analytic",), (NOMINAL, "floor"), episodes=1, seed=10000), progress=False
    )
    t = doc["run"]["decision_ms"]
    assert set(t) == {"analytic"} and set(t["analytic"]) == {NOMINAL, "floor"}
    for cell in t["analytic"].values():
        assert 0 < cell["median"] <= cell["p99"]
    assert "decision_ms" not in untimed(doc)  # timing never enters the compared part
