"""baselines.registry: every policy named once, built from the env's task, on the env it needs."""

import dataclasses
import pickle
import subprocess
import sys
from typing import Any

import gymnasium as gym
import numpy as np
import pytest

import agents  # noqa: F401  (registers the learned policies)
import push_env
from baselines import registry
from baselines.world_model import WorldCloneModel

PLANNERS = (
    "analytic",
    "analytic-ls",
    "random",
    "calibrated",
    "particles",
    "robust",
    "particles-point",
    "robust-nominal",
    "robust-point",
    "robust-parametric",
    "world-model",
)
LEARNED = (
    "learned",
    "learned-true",
    "learned-multi",
    "learned-multi-true",
    "learned-calibrated",
    "learned-model-true",
    "learned-model",
    "learned-spread",
)
RESOLVED = ("learned-calibrated@seed0",)  # a training seed of a shipped agent: resolved, not listed


def test_every_policy_is_named_once():
    names = registry.names()
    assert len(names) == len(set(names))
    assert set(names) >= set(PLANNERS) | set(LEARNED)
    with pytest.raises(ValueError, match="already registered"):
        registry.register(registry.PolicySpec("robust", "again", build=lambda task: None))


class Forbidden:
    """Stands in for a piece of the true state: any use of it fails the test."""

    def __init__(self, what):
        self.what = what

    def __getattr__(self, name):
        raise AssertionError(f"the policy read {self.what}.{name}")

    def __getitem__(self, key):
        raise AssertionError(f"the policy read {self.what}[{key!r}]")


TRUE_STATE = ("world", "world_truth", "_history", "_floor_patches")  # the env's, never the robot's


@pytest.mark.parametrize("name", PLANNERS + LEARNED + RESOLVED)
def test_every_name_builds_a_sensorless_policy_with_valid_actions(name):
    """Each policy acts on its env with every true-state attribute of the env poisoned."""
    spec = registry.make(name)
    if not spec.installed:
        pytest.skip(f"needs the {spec.extra!r} extra")
    env = gym.make(push_env.ENV_ID, **spec.env_kwargs(shape="box"))
    base = env.unwrapped
    policy = spec.build(base.task)
    obs, _ = env.reset(seed=0)
    start = np.ones(1, dtype=bool)
    for _ in range(2):
        saved = {k: getattr(base, k) for k in TRUE_STATE}
        for k in TRUE_STATE:
            setattr(base, k, Forbidden(k))
        try:
            action, _ = policy.predict(obs, episode_start=start, deterministic=True)
        finally:
            for k, v in saved.items():
                setattr(base, k, v)
        start = np.zeros(1, dtype=bool)
        assert env.action_space.contains(np.asarray(action, dtype=env.action_space.dtype)), action
        obs, *_ = env.step(action)


def test_unknown_name_raises_listing_the_names():
    with pytest.raises(ValueError, match="unknown policy 'anlytic'") as err:
        registry.make("anlytic")
    for name in PLANNERS + LEARNED:
        assert repr(name) in str(err.value)


def test_a_model_path_resolves_to_a_learned_policy(tmp_path):
    spec = registry.make(str(tmp_path / "model.zip"))
    assert spec.extra == "rl" and spec.name.endswith("model.zip")


def test_env_kwargs_carry_the_policy_model_and_needs():
    assert registry.make("analytic-ls").env_kwargs(shape="triangle") == {
        "shape": "triangle",
        "belief_model": "limit_surface",
    }
    kw = registry.make("world-model").env_kwargs(observation="true")
    assert kw["push_length_action"] is True and kw["observation"] == "true"
    assert isinstance(kw["belief_model"], WorldCloneModel)
    env = gym.make(push_env.ENV_ID, **kw)
    planner = registry.make("world-model").build(env.unwrapped.task)
    assert planner.model is kw["belief_model"] is planner.belief_model  # one world, shared


def _state(obj: Any) -> Any:
    """A value snapshot of ``obj``: dataclasses by their fields (not the properties they cache),
    arrays by their bytes, anything else by its pickle; equal exactly when nothing changed."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        fields = dataclasses.fields(obj)
        return type(obj).__qualname__, tuple((f.name, _state(getattr(obj, f.name))) for f in fields)
    if isinstance(obj, np.ndarray):
        return obj.dtype.str, obj.shape, obj.tobytes()
    if isinstance(obj, dict):
        return tuple((repr(k), _state(v)) for k, v in obj.items())
    if isinstance(obj, list | tuple):
        return tuple(_state(v) for v in obj)
    return pickle.dumps(obj)


@pytest.mark.parametrize("name", ["analytic", "calibrated", "robust", "world-model", "random"])
def test_building_a_policy_never_changes_the_env(name):
    """Building a policy from the env's task leaves the task, the env's model and its config as
    they were, by value (comparing the objects with themselves could not fail)."""
    spec = registry.make(name)
    env = gym.make(push_env.ENV_ID, **spec.env_kwargs())
    base = env.unwrapped
    objects = (base.task, base.model, base.config)
    before = _state(objects)
    spec.build(base.task)
    after = (base.task, base.model, base.config)
    assert all(a is b for a, b in zip(after, objects, strict=True))  # the same objects ...
    assert _state(objects) == before  # ... with the same values
    if not isinstance(base.task.belief_model, str):  # a model object, not a model's name
        assert base.model is base.task.belief_model


def test_installed_names_need_no_torch_import():
    code = (
        "import sys, agents; from baselines import registry; "
        "n = registry.installed(); assert 'analytic' in n, n; "
        "assert 'torch' not in sys.modules and 'stable_baselines3' not in sys.modules"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_installed_follows_the_extra(monkeypatch):
    monkeypatch.setattr(registry, "extra_installed", lambda extra: extra is None)
    assert "learned" not in registry.installed()
    assert "analytic" in registry.installed()
