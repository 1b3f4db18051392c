"""The planner's information as an observation (agents.wrappers): spaces, features from
observations and actions only (sensorless), the residual's arithmetic, errors."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest

import agents  # noqa: F401  (registers SensorlessPushPlanner-v0)
import push_env
from agents.wrappers import (
    PLANNER_ENV_ID,
    SPREAD_FEATURES,
    PlannerInformation,
    ResidualBounds,
    combine,
    make_planner_env,
    planner_env_kwargs,
)


def _actions(n: int, seed: int = 0) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    return [rng.uniform(-1, 1, 2).astype(np.float32) for _ in range(n)]


def test_spread_observation_has_robust_belief_actions_and_three_features():
    env = gym.make(PLANNER_ENV_ID, information="spread")
    base = env.unwrapped
    assert base.task.push_length_action and env.action_space.shape == (2,)
    assert base.task.belief_model is planner_env_kwargs()["belief_model"]  # robust's model
    assert env.observation_space.shape == (base.observation_space.shape[0] + SPREAD_FEATURES,)
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    spread = obs[-SPREAD_FEATURES:]
    # at the start: the start noise's std, estimated from 64 particles
    assert np.all((spread > 0.6) & (spread < 1.4)), spread


def test_features_are_a_function_of_observations_and_actions_only():
    # two worlds the robot cannot tell apart (the CoM moved in one): the true poses differ,
    # the observation (the belief) and so the features do not
    envs = [
        gym.make(PLANNER_ENV_ID, information="spread"),
        gym.make(PLANNER_ENV_ID, information="spread", randomize={"com_offset": 0.05}),
    ]
    outs = [env.reset(seed=3)[0] for env in envs]
    assert np.array_equal(*outs)
    trues = [[], []]
    for action in _actions(6):
        steps = [env.step(action) for env in envs]
        assert np.array_equal(steps[0][0], steps[1][0])
        for k, s in enumerate(steps):
            trues[k].append(s[4]["true_pose"])
    assert not np.allclose(trues[0], trues[1])
    # and an offline PlannerInformation fed the same observations and actions agrees, bit for bit
    plain = gym.make(push_env.ENV_ID, **planner_env_kwargs())
    info = PlannerInformation(plain.unwrapped.task)
    obs, _ = plain.reset(seed=3)
    assert np.array_equal(info.start(obs), outs[0])
    again = envs[0]
    feats, _ = again.reset(seed=3)
    for action in _actions(6):
        obs = plain.step(action)[0]
        assert np.array_equal(info.step(action, obs), again.step(action)[0])


def test_spread_follows_the_pushes_and_collapses_with_a_sensed_pose():
    env = gym.make(PLANNER_ENV_ID, information="spread")
    env.reset(seed=0)
    first = None
    for action in _actions(5):
        obs = env.step(action)[0]
        first = obs[-SPREAD_FEATURES:] if first is None else first
    assert not np.array_equal(first, obs[-SPREAD_FEATURES:])  # the particles moved apart
    true = gym.make(PLANNER_ENV_ID, information="spread", observation="true")
    true.reset(seed=0)
    for action in _actions(3):
        obs = true.step(action)[0]
        assert np.all(obs[-SPREAD_FEATURES:] == 0.0)  # sensed before each push: no spread


def test_residual_env_spaces_and_checker():
    env = gym.make(PLANNER_ENV_ID, information="residual")
    assert env.action_space == gym.spaces.Box(-1, 1, (2,), np.float32)
    n = env.unwrapped.observation_space.shape[0]
    assert env.observation_space.shape == (n + SPREAD_FEATURES + 2,)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # but the note that a wrapper is checked:
        warnings.filterwarnings("ignore", message=".*different from the unwrapped version")
        from gymnasium.utils.env_checker import check_env

        check_env(make_planner_env(information="residual"), skip_render_check=True)
        check_env(make_planner_env(information="spread"), skip_render_check=True)


def test_combine_zero_residual_keeps_the_bits_contact_wraps_stroke_clips():
    bounds = ResidualBounds(contact=0.05, stroke=0.25)
    p = np.array([0.123456789, -0.987654321], np.float32)
    assert combine(p, np.zeros(2), bounds).tobytes() == p.tobytes()
    out = combine(np.array([0.99, 0.9], np.float32), np.ones(2), bounds)
    np.testing.assert_allclose(out, [0.99 + 0.1 - 2.0, 1.0], atol=1e-6)  # wrapped; clipped
    out = combine(np.array([-0.99, -0.9], np.float32), -np.ones(2), bounds)
    np.testing.assert_allclose(out, [-0.99 - 0.1 + 2.0, -1.0], atol=1e-6)
    np.testing.assert_allclose(combine(p, [5.0, 0.0], bounds)[0], p[0] + 0.1, atol=1e-6)


def test_bad_options_name_the_value():
    with pytest.raises(ValueError, match="'belief'"):
        make_planner_env(information="belief")
    with pytest.raises(ValueError, match="push_length_action"):
        make_planner_env(push_length_action=False)
    with pytest.raises(ValueError, match="contact must be in"):
        ResidualBounds(contact=1.5)
    with pytest.raises(ValueError, match="residual must be two"):
        combine(np.zeros(2, np.float32), [0.0, np.nan], ResidualBounds())
    discrete = gym.make(push_env.ENV_ID, action_type="discrete")
    with pytest.raises(ValueError, match="push_length_action=False"):
        PlannerInformation(discrete.unwrapped.task)
