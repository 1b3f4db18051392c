"""The hybrid robust+residual: a zero residual is robust, bit for bit (in the training wrapper
and in the policy that runs a model on the plain env); a residual moves the push and the
planner's particles follow the push made; registration only with a shipped zip."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import agents  # noqa: F401  (registers SensorlessPushPlanner-v0 and the shipped agents)
import push_env
from agents.policy import PlannerInfoPolicy
from agents.wrappers import PLANNER_ENV_ID, planner_env_kwargs
from baselines import registry

PUSHES = 8


class _Constant:
    """A stand-in for an SB3 model: the same action whatever it observes."""

    def __init__(self, action: np.ndarray, n_obs: int) -> None:
        self.action = np.asarray(action, np.float32)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (n_obs,), np.float32)
        self.seen: list[np.ndarray] = []

    def predict(self, obs, state=None, episode_start=None, deterministic=False):
        self.seen.append(np.asarray(obs).copy())
        return self.action.copy(), state


def _robust_run(seed: int, pushes: int = PUSHES) -> tuple[list, list]:
    spec = registry.make("robust")
    env = gym.make(push_env.ENV_ID, **spec.env_kwargs())
    planner = spec.build(env.unwrapped.task)
    obs, _ = env.reset(seed=seed)
    actions, poses = [], []
    for k in range(pushes):
        action, _ = planner.predict(obs, episode_start=np.array([k == 0]), deterministic=True)
        obs, *_, info = env.step(action)
        actions.append(np.asarray(action))
        poses.append(info["true_pose"])
    return actions, poses


@pytest.mark.parametrize("seed", [0, 5])
def test_zero_residual_in_the_wrapper_is_robust_bit_for_bit(seed):
    actions, poses = _robust_run(seed)
    env = gym.make(PLANNER_ENV_ID, information="residual")
    obs, _ = env.reset(seed=seed)
    for k in range(PUSHES):
        assert np.array_equal(obs[-2:], actions[k])  # the proposal is robust's next push
        obs, *_, info = env.step(np.zeros(2, np.float32))
        assert info["executed_action"].tobytes() == actions[k].tobytes()
        assert np.array_equal(info["true_pose"], poses[k])


def test_zero_residual_policy_on_the_plain_env_is_robust_bit_for_bit():
    actions, poses = _robust_run(2)
    env = gym.make(push_env.ENV_ID, **planner_env_kwargs())
    task = env.unwrapped.task
    model = _Constant(np.zeros(2), task.observation_space.shape[0] + 5)
    policy = PlannerInfoPolicy(model, task, information="residual")
    obs, _ = env.reset(seed=2)
    wrapped = gym.make(PLANNER_ENV_ID, information="residual")
    wobs, _ = wrapped.reset(seed=2)
    for k in range(PUSHES):
        action, _ = policy.predict(obs, episode_start=np.array([k == 0]), deterministic=True)
        assert action.tobytes() == actions[k].tobytes()
        assert np.array_equal(model.seen[-1], wobs)  # the model sees what it trained on
        obs, *_, info = env.step(action)
        wobs = wrapped.step(np.zeros(2, np.float32))[0]
        assert np.array_equal(info["true_pose"], poses[k])


def test_a_residual_moves_the_push_and_the_particles_follow_it():
    actions, _ = _robust_run(0, pushes=3)
    env = gym.make(PLANNER_ENV_ID, information="residual", residual_contact=0.05)
    env.reset(seed=0)
    residual = np.array([0.5, -0.5], np.float32)
    executed = env.step(residual)[4]["executed_action"]
    ds = ((executed[0] - actions[0][0]) / 2.0) % 1.0  # perimeter fractions, around the corner
    np.testing.assert_allclose(ds, 0.05 * 0.5, atol=1e-6)
    np.testing.assert_allclose(executed[1], min(actions[0][1], 1.0) - 2 * 0.25 * 0.5, atol=1e-6)
    planner = env.get_wrapper_attr("information").planner
    # the planner's particles are where the push made (not its proposal) takes them
    mean = planner.particles[:, :2].mean(axis=0)
    belief = env.unwrapped.belief_pose[:2]
    spec = registry.make("robust")  # where robust's own push would have taken them
    plain = gym.make(push_env.ENV_ID, **spec.env_kwargs())
    robust = spec.build(plain.unwrapped.task)
    robust.predict(plain.reset(seed=0)[0], episode_start=np.array([True]))
    foresight = robust.mean[:2]
    assert np.hypot(*(mean - belief)) < 0.005 < 0.02 < np.hypot(*(mean - foresight))


def test_robust_residual_is_registered_only_with_a_shipped_zip():
    from agents import pretrained

    assert "robust+residual" in pretrained.AGENTS
    shipped = (pretrained.PRETRAINED_DIR / "robust_residual.zip").exists()
    assert ("robust+residual" in registry.names()) == shipped
    assert ("robust+residual" in registry.installed()) == shipped
    if not shipped:
        with pytest.raises(ValueError, match="unknown policy 'robust\\+residual'"):
            registry.make("robust+residual")
