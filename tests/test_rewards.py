"""The reward's terms as pure functions (push_env.step_terms.reward_terms), no env: what each
mode charges for a track that leaves the path and comes back."""

from __future__ import annotations

import numpy as np
import pytest

import push_env
from push_env.step_terms import reward_terms

W = 10.0  # [1/m] the lateral weight of these checks


def _track(lateral: np.ndarray, step: float, mode: str) -> float:
    """Sum of the lateral terms along a track of pushes of ``step`` metres of progress each,
    the CoM ``lateral`` [m] off the path after each push (on the path at the start)."""
    lat = np.asarray(lateral, dtype=float)
    before = np.concatenate([[0.0], lat[:-1]])
    n = len(lat)
    terms = reward_terms(
        np.full(n, step), lat, before, np.ones(n, bool), np.full(n, np.nan),
        mode=mode, lateral_weight=W, unreachable_penalty=0.5, final_weight=1.0,
    )  # fmt: skip
    return float(terms["lateral"].sum())


def _corner(n: int) -> np.ndarray:
    """A detour of 0.2 m over the middle of 1 m of progress, in n pushes, back on the path."""
    s = (np.arange(n) + 1) / n
    return np.where((s > 0.25) & (s <= 0.75), 0.2, 0.0)


def test_the_path_reward_charges_the_area_off_the_path_whatever_the_pushes():
    """Mode "path": the shaped change plus the lateral error integrated over the progress; a
    detour of 0.2 m (which comes back, so the change sums to nothing) held over
    half a metre costs W * 0.1 m^2 whether it took 10 or 1000 pushes (the two flanks'
    trapezoids make up the plateau's missing push); the shaped (potential) mode charges nothing
    for a detour that comes back."""
    for n in (10, 1000):
        area = 0.2 * 0.5
        assert _track(_corner(n), 1.0 / n, "path") == pytest.approx(-W * area, rel=1e-12)
        assert _track(_corner(n), 1.0 / n, "shaped") == pytest.approx(0.0, abs=1e-12)
    assert _track(np.zeros(50), 0.02, "path") == 0.0  # on the path: no charge


def test_the_path_reward_charges_a_push_by_its_progress_and_both_distances():
    gain = np.array([0.18, -0.05, 0.001])
    after, before = np.array([0.1, 0.3, 0.2]), np.array([0.05, 0.1, 0.2])
    terms = reward_terms(
        gain, after, before, np.array([True, True, False]), np.array([np.nan, np.nan, 0.4]),
        mode="path", lateral_weight=W, unreachable_penalty=0.5, final_weight=2.0,
    )  # fmt: skip
    area = np.array([0.075 * 0.18, 0.2 * 0.05, 0.2 * 0.001])  # trapezoid x |progress|
    expected = -W * (after - before + area)
    np.testing.assert_allclose(terms["lateral"], expected, rtol=1e-12)
    np.testing.assert_array_equal(terms["final_error"], [0.0, 0.0, -0.8])
    np.testing.assert_array_equal(terms["unreachable"], [0.0, 0.0, -0.5])


def test_the_env_takes_the_path_reward():
    import gymnasium as gym

    env = gym.make(push_env.ENV_ID, reward_mode="path", lateral_weight=W, start_noise=0)
    _, info = env.reset(seed=0)
    for _ in range(3):
        before, progress = info["lateral_error"], info["progress"]
        _, r, _, _, info = env.step(np.array([0.75], np.float32))
        t = info["reward_terms"]
        gain = info["progress"] - progress
        area = 0.5 * (info["lateral_error"] + before) * abs(gain)
        change = info["lateral_error"] - before
        assert t["lateral"] == pytest.approx(-W * (change + area), rel=1e-12, abs=1e-15)
        assert r == pytest.approx(sum(t.values()), rel=1e-12)
