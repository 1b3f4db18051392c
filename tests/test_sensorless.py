"""Sensorless means sensorless: what the world does never reaches a belief-observation policy.

- Every registered policy, run sensorless in a nominal world and in a world ``randomize`` has
  changed (same seeds), makes exactly the same pushes: its observations come from the belief,
  the belief from its own pushes, so nothing of the drawn world (friction, CoM offset, floor
  patches, actuation noise) can steer it. A policy that peeked at the world would push
  differently, and so would one whose model or task took in a drawn value.
- The episode ends on the belief, not the truth: with the object placed far from where the robot
  believes it, termination follows the belief alone.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import agents  # noqa: F401  (registers the learned policies)
import push_env
from baselines import registry
from push_env.tasks import Task

RANDOMIZE = {
    "floor_friction": (0.25, 0.45),
    "contact_friction": (0.25, 0.45),
    "com_offset": 0.03,
    "floor_patches": (0.5, 0.3),
}
PUSHES = 6  # pushes compared per policy (the belief and the plan diverge from the first one)
SLOW_POLICIES = {"world-model"}  # ~0.5 s per decision


def _actions(name: str, randomize: dict) -> tuple[list[np.ndarray], list[np.ndarray], Task]:
    spec = registry.make(name)
    env = gym.make(push_env.ENV_ID, **spec.env_kwargs(randomize=randomize))
    policy = spec.build(env.unwrapped.task)
    obs, _ = env.reset(seed=7)
    actions, truths = [], []
    start = np.ones(1, dtype=bool)
    for _ in range(PUSHES):
        action, _ = policy.predict(obs, episode_start=start, deterministic=True)
        start = np.zeros(1, dtype=bool)
        obs, _, term, trunc, info = env.step(action)
        actions.append(np.asarray(action).copy())
        truths.append(info["true_pose"])
        if term or trunc:
            break
    return actions, truths, env.unwrapped.task


@pytest.mark.parametrize(
    "name",
    [
        pytest.param(n, marks=pytest.mark.slow) if n in SLOW_POLICIES else n
        for n in registry.names()
        if registry.make(n).env_kwargs().get("observation", "belief") == "belief"
    ],
)
def test_a_mis_known_world_does_not_reach_the_policy(name: str) -> None:
    spec = registry.make(name)
    if not spec.installed:
        pytest.skip(f"needs the {spec.extra!r} extra")
    nominal, truth_nominal, task_nominal = _actions(name, {})
    drawn, truth_drawn, task_drawn = _actions(name, RANDOMIZE)
    assert task_drawn == task_nominal  # the robot's task holds no draw
    assert len(drawn) == len(nominal)
    for a, b in zip(nominal, drawn, strict=True):
        np.testing.assert_array_equal(a, b)
    # ...while the worlds really differed (else the test could not fail)
    assert not np.allclose(truth_nominal[-1], truth_drawn[-1], atol=1e-4)


def test_the_check_catches_a_policy_that_reads_the_world() -> None:
    """A policy that looks at the simulated pose pushes differently in the two worlds."""

    class Peeking:
        def __init__(self, env: gym.Env) -> None:
            self.env = env

        def predict(self, obs, state=None, episode_start=None, deterministic=False):
            theta = float(self.env.unwrapped.true_pose[2])
            return np.array([np.clip(10 * theta, -1, 1)], dtype=np.float32), state

    runs = []
    for randomize in ({}, RANDOMIZE):
        env = gym.make(push_env.ENV_ID, randomize=randomize)
        policy = Peeking(env)
        obs, _ = env.reset(seed=7)
        acts = []
        for _ in range(PUSHES):
            action, _ = policy.predict(obs)
            obs, *_ = env.step(action)
            acts.append(action)
        runs.append(np.array(acts))
    assert not np.array_equal(runs[0], runs[1])


def test_termination_follows_the_belief_not_the_truth() -> None:
    """The object starts 1 m to the side of where the robot believes it: the episode ends when
    the belief reaches the end, with the true object still about 1 m away."""
    env = gym.make(push_env.ENV_ID, path="straight", step_size=0.4, max_pushes=40)
    env.reset(seed=0, options={"true_pose": [0.0, 1.0, 0.0]})
    back_face = np.array([2 * 0.875 - 1], np.float32)  # the middle of the box's back face
    for _ in range(40):
        _, _, term, trunc, info = env.step(back_face)
        if term or trunc:
            break
    assert term and not trunc
    end = env.unwrapped.task.path.end
    assert np.hypot(*(info["belief_pose"][:2] - end)) <= env.unwrapped.task.tolerance + 0.05
    assert info["final_error"] > 0.8  # the truth is far: it did not end the episode

    # and the truth reaching the end does not end it while the belief lags behind
    env.reset(seed=0, options={"pose": [0.0, 0.0, 0.0], "true_pose": [3.9, 0.0, 0.0]})
    _, _, term, _, info = env.step(back_face)  # the truth is within tolerance of the end
    assert np.hypot(*(info["true_pose"][:2] - end)) < env.unwrapped.task.tolerance
    assert not term
