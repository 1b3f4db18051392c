"""push_env.tasks.Task: the public, frozen task description that policies are built from."""

import dataclasses

import gymnasium as gym
import numpy as np
import pytest

import push_env
from push_env.tasks import Task


def test_task_is_frozen():
    task = gym.make(push_env.ENV_ID).unwrapped.task
    with pytest.raises(dataclasses.FrozenInstanceError):
        task.step_size = 0.1


def test_equal_configs_give_equal_tasks_and_different_ones_differ():
    kw = {"shape": [[0, 0], [0.5, 0], [0.5, 0.3], [0, 0.3]], "step_size": 0.15}
    a = gym.make(push_env.ENV_ID, **kw).unwrapped.task
    b = gym.make(push_env.ENV_ID, **kw).unwrapped.task
    assert a == b and hash(a) == hash(b)
    assert a == Task.make(**kw)
    assert a != Task.make(**{**kw, "step_size": 0.16})
    assert a != Task.make(**{**kw, "path": "arc"})


def test_task_holds_what_the_env_uses():
    env = gym.make(push_env.ENV_ID, shape="triangle", push_length_action=True, transit="unicycle")
    base = env.unwrapped
    task = base.task
    assert (task.shape, task.path_spec, task.transit) == ("triangle", "s_curve", "unicycle")
    assert task.action_space == base.action_space
    assert task.observation_space == base.observation_space
    assert task.world_params == base.world_params
    assert task.tolerance == base.config.tolerance == 0.09
    np.testing.assert_array_equal(task.polygon.vertices, base.polygon.vertices)
    np.testing.assert_array_equal(task.path.waypoints, base.path.waypoints)


def test_task_holds_no_randomize_draw():
    """The robot's task is the nominal one whatever `randomize` draws at reset."""
    rnd = {"floor_friction": (0.1, 0.9), "contact_friction": (0.1, 0.9), "com_offset": 0.05}
    env = gym.make(push_env.ENV_ID, randomize=rnd)
    nominal = Task.make()
    for seed in range(3):
        env.reset(seed=seed)
        drawn = env.unwrapped.world_truth
        assert drawn["floor_friction"] != nominal.floor_friction  # the world did change
        assert env.unwrapped.task == nominal
        assert env.unwrapped.task.world_params == nominal.world_params
    names = {f.name for f in dataclasses.fields(Task)}
    assert not names & {"randomize", "com_offset", "floor_patches"}
