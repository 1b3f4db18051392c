"""The hybrid robust+residual: a zero residual is robust, bit for bit (in the training wrapper
and in the policy that runs a model on the plain env); a residual moves the push and the
planner's particles follow the push made; registration only with a shipped zip."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import yaml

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
    spec = registry.make("robust-narrow")  # the base planner: robust's settings and prior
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
    spec = registry.make("robust-narrow")  # where the base planner's own push would have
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


# ---------------------------------------------------------------- the pinned base planner
def _actions(planner, env, seed: int, pushes: int = 4) -> list[bytes]:
    obs, _ = env.reset(seed=seed)
    out = []
    for k in range(pushes):
        action, _ = planner.predict(obs, episode_start=np.array([k == 0]), deterministic=True)
        out.append(np.asarray(action).tobytes())
        obs, *_ = env.step(action)
    return out


@pytest.mark.parametrize("name", ["robust", "robust-nominal", "robust-plan"])
def test_the_recorded_planner_is_the_registrys_bit_for_bit(name):
    from agents.base_planner import BasePlanner

    base = BasePlanner.current(name)
    env = gym.make(push_env.ENV_ID, **base.env_kwargs())
    # the base planner "robust" is built from ROBUST_SETTINGS and PRIOR: robust-narrow's;
    # "robust-plan" is the plan the registry's robust chooses on the task
    spec = registry.make({"robust": "robust-narrow", "robust-plan": "robust"}.get(name, name))
    theirs = _actions(spec.build(env.unwrapped.task), env, 3)
    record = BasePlanner.from_dict(yaml.safe_load(yaml.safe_dump(base.to_dict())))  # config.yml
    assert record == base and record.digest == base.digest
    assert _actions(record.build(env.unwrapped.task), env, 3) == theirs


def test_a_record_names_every_setting_and_an_edited_one_is_refused():
    from agents.base_planner import BasePlanner, _digest

    robust = BasePlanner.current("robust").to_dict()
    assert robust["settings"]["orientation_weight"] == registry.ROBUST_SETTINGS.orientation_weight
    assert robust["prior"]["n_variants"] == registry.PRIOR.n_variants
    assert BasePlanner.current("robust-nominal").to_dict()["prior"] is None
    assert robust["digest"] != BasePlanner.current("robust-nominal").digest
    edited = {**robust, "settings": {**robust["settings"], "n_particles": 8}}
    with pytest.raises(ValueError, match="digest .* does not match"):
        BasePlanner.from_dict(edited)
    older = {**robust, "prior": dict(robust["prior"])}  # a record from before a field existed
    del older["prior"]["n_variants"]
    older["digest"] = _digest({k: v for k, v in older.items() if k != "digest"})
    assert BasePlanner.from_dict(older).prior.n_variants == 16  # the field's default now
    with pytest.raises(ValueError, match="unknown ParticleSettings field"):
        BasePlanner.from_dict({**robust, "settings": {**robust["settings"], "nope": 1}})
    with pytest.raises(ValueError, match="base planner must be one of"):
        BasePlanner.current("analytic")


def _fake_run(tmp_path, base) -> list[str]:
    """A run folder whose config records ``base`` (and a model.zip to resume): train.py's
    checks run before anything is loaded or trained."""
    from agents.training import parse_args, run_config

    out = tmp_path / "run"
    argv = ["--algo", "ppo", "--residual", base.name, "--out", str(out), "--resume",
            "--timesteps", "64"]  # fmt: skip
    args = parse_args(argv)  # a fresh start: nothing to resume yet
    config = run_config(args, {"n_timesteps": 64, "env_kwargs": {}})
    assert config["env_kwargs"]["planner"] == base.to_dict()  # the run records its planner
    out.mkdir()
    (out / "config.yml").write_text(yaml.safe_dump(config))
    (out / "model.zip").write_bytes(b"")
    return argv


def test_a_resumed_run_refuses_another_planner(tmp_path, monkeypatch, capsys):
    from dataclasses import replace

    from agents.base_planner import BasePlanner
    from agents.training import main, parse_args

    argv = _fake_run(tmp_path, BasePlanner.current("robust"))
    assert parse_args(argv).resume == str(tmp_path / "run")  # same planner: it resumes
    other = [a if a != "robust" else "robust-nominal" for a in argv]
    assert main(other) == 2
    err = capsys.readouterr().err
    assert "was trained on 'robust', not 'robust-nominal'" in err and err.count("\n") == 1
    before = registry.ROBUST_SETTINGS.orientation_weight
    changed = replace(registry.ROBUST_SETTINGS, orientation_weight=before + 1.0)
    monkeypatch.setattr(registry, "ROBUST_SETTINGS", changed)  # robust changes under the run
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert f"settings.orientation_weight: {before} -> {before + 1.0}" in err
    assert "start a new run" in err
    explicit = [a for a in argv if a != "--resume"] + ["--resume", str(tmp_path / "run")]
    assert main(explicit) == 2  # --resume DIR is checked too
    assert "will not continue on another planner" in capsys.readouterr().err


def test_the_policy_of_a_run_uses_the_planner_it_recorded():
    from agents.base_planner import BasePlanner
    from agents.policy import _planner_info_policy
    from baselines.particles import ParticlePlanner, ParticleSettings

    pinned = BasePlanner("robust-nominal", ParticleSettings(n_particles=8, n_contacts=50), None)
    env = gym.make(push_env.ENV_ID, **pinned.env_kwargs())
    task = env.unwrapped.task
    model = _Constant(np.zeros(2), task.observation_space.shape[0] + 5)
    config = {"env_kwargs": {"information": "residual", "planner": pinned.to_dict()}}
    policy = _planner_info_policy(Path("run/model.zip"), model, task, "residual", config)
    assert policy.information.planner.settings == pinned.settings
    from calibrate.task_models import TaskModels

    own = ParticlePlanner.from_task(task, TaskModels.of_task(task).calibrated, pinned.settings)
    expected = _actions(own, env, 1)
    got = _actions(policy, env, 1)
    assert got == expected
    assert got != _actions(registry.make("robust-nominal").build(task), env, 1)  # not today's


def test_a_zero_initialized_residual_starts_as_its_planner_and_is_a_candidate(tmp_path):
    import csv

    from agents.training import train

    out = train(["--algo", "ppo", "--residual", "robust-nominal", "--timesteps", "64",
                 "--hyperparams", "agents/hyperparams/ppo_residual.yml", "--reward-final", "30",
                 "--out", str(tmp_path / "run"), "--eval-freq", "64", "--eval-episodes", "1",
                 "--n-envs", "1", "--no-progress", "-params", "n_steps:64", "batch_size:32",
                 "n_epochs:1"])  # fmt: skip
    with open(out / "evaluations.csv") as f:
        rows = list(csv.DictReader(f))
    assert [(r["timesteps"], r["policy"]) for r in rows] == [
        ("0", "robust-nominal"),
        ("0", "learned"),
        ("64", "learned"),
    ]
    metrics = ("final_error_m", "mean_lateral_error_m", "max_lateral_error_m", "pushes")
    assert [rows[0][k] for k in metrics] == [rows[1][k] for k in metrics]  # bit for bit
    config = yaml.safe_load((out / "config.yml").read_text())
    assert config["hyperparams"]["policy_kwargs"]["log_std_init"] == -2.0
    assert config["env_kwargs"]["reward"] == {"env": 1.0, "final": 30.0, "time_limit": 100}


def test_a_resumed_run_refuses_a_planner_that_acts_otherwise(tmp_path, capsys):
    from agents.base_planner import PROBE_KEY, BasePlanner
    from agents.training import main

    argv = _fake_run(tmp_path, BasePlanner.current("robust-nominal"))
    path = tmp_path / "run" / "config.yml"
    config = yaml.safe_load(path.read_text())
    assert len(config[PROBE_KEY]) == 16  # recorded when the run started
    config[PROBE_KEY] = "0" * 16  # as if its tables had been rebuilt otherwise since
    path.write_text(yaml.safe_dump(config))
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "with the same settings they now hash" in err and err.count("\n") == 1
