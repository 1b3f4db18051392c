"""Learned agents: imports stay torch-free, task distribution, train/save/load/predict per
algorithm, resume and Ctrl-C, the shipped agent against the random policy, compare, rl-zoo."""

from __future__ import annotations

import subprocess
import sys
import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import yaml

import push_env

ROOT = Path(__file__).resolve().parents[1]


def test_cli_and_packages_do_not_import_torch():
    code = (
        "import sys, push_env, baselines, agents, agents.pretrained, experiments.compare, "
        "agents.tasks, sensorless_push.cli; sensorless_push.cli.build_parser(); "
        "assert 'torch' not in sys.modules and 'stable_baselines3' not in sys.modules"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT)


def test_hyperparams_are_data_in_rl_zoo_format():
    from agents.models import ALGOS, algo_kwargs, load_hyperparams

    for algo in ALGOS:
        hp = load_hyperparams(algo)
        assert hp["policy"] == "MlpPolicy" and hp["n_timesteps"] > 0
        assert hp["env_kwargs"]["max_episode_steps"] == 60
        kwargs = algo_kwargs(hp)
        assert "n_timesteps" not in kwargs and "env_kwargs" not in kwargs
    assert load_hyperparams("dqn")["env_kwargs"]["action_type"] == "discrete"
    with pytest.raises(ValueError, match="algo must be one of"):
        load_hyperparams("a2c")


def test_task_distribution_env_draws_shapes_and_start_poses():
    from gymnasium.utils.env_checker import check_env

    from agents.tasks import TASKS_ENV_ID

    env = gym.make(TASKS_ENV_ID, shapes=["box", "triangle"], start_xy=0.1, start_theta=0.2)
    base_dim = gym.make(push_env.ENV_ID).observation_space.shape[0]
    assert env.observation_space.shape == (base_dim + 2,)
    seen, poses = set(), []
    for seed in range(12):
        obs, info = env.reset(seed=seed)
        assert env.observation_space.contains(obs)
        one_hot = obs[-2:]
        assert one_hot.sum() == 1 and ["box", "triangle"][int(np.argmax(one_hot))] == info["shape"]
        seen.add(info["shape"])
        poses.append(info["belief_pose"])
    assert seen == {"box", "triangle"}
    poses = np.array(poses)
    assert np.all(np.abs(poses[:, :2]) <= 0.1) and np.all(np.abs(poses[:, 2]) <= 0.2)
    assert poses[:, :2].std() > 0.02
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped, skip_render_check=True)
    one = gym.make(TASKS_ENV_ID, shapes=["box"])
    assert one.observation_space == gym.make(push_env.ENV_ID).observation_space


def test_actions_convert_between_discrete_and_continuous_contacts():
    from agents.policy import convert_action

    disc, cont = gym.spaces.Discrete(64), gym.spaces.Box(-1, 1, (1,), np.float32)
    k = np.arange(64)
    a = convert_action(k, disc, cont)
    assert a.shape == (64, 1) and a.dtype == np.float32
    np.testing.assert_allclose((a[:, 0] + 1) / 2, (k + 0.5) / 64, atol=1e-6)
    np.testing.assert_array_equal(convert_action(a, cont, disc), k)
    env = gym.make(push_env.ENV_ID)
    for kk in (0, 17, 63):
        s_cont = env.unwrapped.contact_of(convert_action(np.int64(kk), disc, cont))[0]
        assert s_cont == pytest.approx((kk + 0.5) / 64, abs=1e-6)


def _train(tmp_path: Path, algo: str, *extra: str) -> Path:
    from agents.training import train

    return train(
        [
            "--algo",
            algo,
            "--timesteps",
            "256",
            "--n-envs",
            "1",
            "--out",
            str(tmp_path / algo),
            "--eval-freq",
            "128",
            "--eval-episodes",
            "1",
            "--no-progress",
            "-params",
            *_small(algo),
            *extra,
        ]
    )


def _small(algo: str) -> list[str]:
    return {
        "ppo": ["n_steps:64", "batch_size:32", "n_epochs:1"],
        "sac": ["learning_starts:64", "batch_size:32"],
        "dqn": ["learning_starts:64", "batch_size:32"],
    }[algo]


@pytest.mark.parametrize("algo", ["ppo", "sac", "dqn"])
def test_each_algo_trains_saves_loads_and_predicts(tmp_path, algo):
    from agents import load_policy

    run = _train(tmp_path, algo)
    for name in ("model.zip", "best_model.zip", "config.yml", "args.yml", "command.txt"):
        assert (run / name).exists(), name
    cfg = yaml.safe_load((run / "config.yml").read_text())
    assert cfg["algo"] == algo and cfg["training"]["num_timesteps"] >= 256
    from agents.models import load_hyperparams  # recorded as given (SAC writes into its dicts)

    assert cfg["hyperparams"].get("policy_kwargs") == load_hyperparams(algo).get("policy_kwargs")
    assert "train" in (run / "command.txt").read_text()
    curve = (run / "evaluations.csv").read_text().splitlines()
    assert any(",analytic," in row for row in curve) and any(",learned," in row for row in curve)
    env = gym.make(push_env.ENV_ID)  # the continuous default task, also for DQN
    policy = load_policy(str(run), env)
    obs, _ = env.reset(seed=0)
    action, _ = policy.predict(obs, deterministic=True)
    assert env.action_space.contains(action)
    batch, _ = policy.predict(np.stack([obs, obs]), deterministic=True)
    assert batch.shape == (2, *env.action_space.shape)
    env.step(action)


def test_resume_continues_and_ctrl_c_saves(tmp_path):
    from stable_baselines3.common.callbacks import BaseCallback

    import agents.training as T

    run = _train(tmp_path, "ppo")
    cont = T.train(["--resume", str(run), "--timesteps", "384", "--no-progress"])
    cfg = yaml.safe_load((cont / "config.yml").read_text())
    assert cfg["training"]["num_timesteps"] >= 384 and len(cfg["training"]["sessions"]) == 2
    assert len((run / "command.txt").read_text().splitlines()) == 2

    class Interrupt(BaseCallback):
        def _on_step(self) -> bool:
            if self.num_timesteps >= 100:
                raise KeyboardInterrupt
            return True

    out = tmp_path / "interrupted"
    code = T.main(
        ["--algo", "ppo", "--timesteps", "1000", "--n-envs", "1", "--out", str(out),
         "--eval-freq", "0", "--no-progress", "-params", *_small("ppo")],
        callbacks=[Interrupt()],
    )  # fmt: skip
    assert code == 130 and (out / "model.zip").exists()
    cfg = yaml.safe_load((out / "config.yml").read_text())
    assert cfg["training"]["sessions"][-1]["interrupted"]
    assert 100 <= cfg["training"]["num_timesteps"] < 1000


def test_a_killed_session_keeps_its_pushes_to_the_last_checkpoint(tmp_path):
    """A session that dies after a checkpoint (nothing after it runs, as when a machine's time
    limit kills it) keeps that checkpoint's pushes and wall time in ``config.yml``, and the
    resumed run counts both sessions."""
    from stable_baselines3.common.callbacks import BaseCallback

    import agents.training as T

    class Die(BaseCallback):
        def _on_step(self) -> bool:
            if self.num_timesteps >= 300:
                raise RuntimeError("killed")
            return True

    out = tmp_path / "killed"
    with pytest.raises(RuntimeError, match="killed"):
        T.train(
            ["--algo", "ppo", "--timesteps", "1024", "--n-envs", "1", "--out", str(out),
             "--eval-freq", "0", "--checkpoint-freq", "128", "--no-progress",
             "-params", *_small("ppo")],
            callbacks=[Die()],
        )  # fmt: skip
    cfg = yaml.safe_load((out / "config.yml").read_text())
    (killed,) = cfg["training"]["sessions"]
    assert killed["to_checkpoint"] and killed["steps"] == cfg["training"]["num_timesteps"] == 256
    assert killed["wall_s"] > 0
    T.train(["--resume", str(out), "--no-progress"])
    cfg = yaml.safe_load((out / "config.yml").read_text())
    first, second = cfg["training"]["sessions"]
    assert first == killed and "to_checkpoint" not in second
    assert first["steps"] + second["steps"] == cfg["training"]["num_timesteps"] >= 1024
    assert cfg["training"]["wall_s"] == pytest.approx(first["wall_s"] + second["wall_s"], abs=0.11)


def test_multi_shape_model_runs_on_each_plain_shape_env(tmp_path):
    from agents import load_policy

    run = _train(tmp_path, "ppo", "--shape", "box", "z_shape", "--start-xy", "0.05")
    cfg = yaml.safe_load((run / "config.yml").read_text())
    assert cfg["env_id"] == "SensorlessPushTasks-v0"
    for shape in ("box", "z_shape"):
        env = gym.make(push_env.ENV_ID, shape=shape)
        policy = load_policy(str(run), env)
        assert policy.shape_index == ("box", "z_shape").index(shape)
        obs, _ = env.reset(seed=0)
        assert env.action_space.contains(policy.predict(obs)[0])
    with pytest.raises(ValueError, match="trained on shapes"):
        load_policy(str(run), gym.make(push_env.ENV_ID, shape="triangle"))


# ---------------------------------------------------------------------------- shipped agent
def test_shipped_agent_is_documented_and_registered_in_the_cli():
    from agents import pretrained

    assert "learned" in pretrained.available()
    cfg = pretrained.config_of("learned")
    assert cfg["task"]["shape"] == "box" and cfg["task"]["path"] == "s_curve"
    assert cfg["task"]["observation"] == "belief" and cfg["task"]["step_size"] == 0.18
    assert "train.py" in cfg["command"] and cfg["training"]["wall_s"] > 0
    assert pretrained.model_path("learned").stat().st_size < 1_000_000
    from baselines import registry

    spec = registry.make("learned")
    assert spec.extra == "rl" and spec.env_kwargs() == {}
    assert registry.make("learned-true").env_kwargs(shape="box") == {
        "shape": "box",
        "observation": "true",
    }


def test_shipped_agent_beats_random_by_a_wide_margin():
    from agents import pretrained
    from baselines import RandomPolicy, registry
    from experiments.evaluation import evaluate, summarize

    spec = registry.make("learned")
    make = lambda env: spec.build(env.unwrapped.task)  # noqa: E731
    learned = summarize(evaluate(make, spec.env_kwargs(), episodes=5, seed=0, progress=False))
    assert "learned" in pretrained.available()
    rand = summarize(
        evaluate(lambda e: RandomPolicy.from_env(e, seed=0), {}, episodes=5, progress=False)
    )
    # measured on seeds 0-4: final error learned 0.256 m, random 5.455 m; mean lateral error
    # learned 0.072 m, random 1.607 m; learned arrives (terminates) in 32 pushes every time,
    # random runs to the 300-push limit
    assert learned["final_error_m"] < 0.35
    assert rand["final_error_m"] > 3.0
    assert learned["final_error_m"] < 0.1 * rand["final_error_m"]
    assert learned["mean_lateral_error_m"] < 0.1 * rand["mean_lateral_error_m"]
    assert learned["terminated"] == 1.0 and learned["pushes"] < 50


def test_cli_evaluate_learned_json():
    import json

    out = subprocess.run(
        [sys.executable, "-m", "sensorless_push.cli", "evaluate", "--policy", "learned",
         "--episodes", "1", "--json"],
        check=True, capture_output=True, text=True, cwd=ROOT,
    )  # fmt: skip
    data = json.loads(out.stdout)
    assert data["policy"] == "learned" and len(data["episodes"]) == 1
    assert data["episodes"][0]["final_error_m"] < 0.35


# ---------------------------------------------------------------------------- compare
def test_compare_table_json_and_plot(tmp_path):
    from experiments import compare as C

    rows = C.compare(["default"], ["belief"], ["analytic", "learned"], episodes=2, progress=False)
    assert [r["policy"] for r in rows] == ["analytic", "learned"]
    for r in rows:
        s = r["summary"]["final_error_m"]
        assert s["lo"] <= s["mean"] <= s["hi"] and r["per_episode"]["pushes"][0] > 0
    from experiments.compare_view import format_table, plot

    table = format_table(rows)
    assert table.count("\n") == 3 and "| default | belief | learned |" in table
    png = plot(rows, tmp_path / "c.png")
    assert png.stat().st_size > 10_000


def test_compare_cli_json(tmp_path):
    import json

    from sensorless_push.cli import main

    out = tmp_path / "c.png"
    argv = ["compare", "--episodes", "1", "--tasks", "random-start", "--policies",
            "analytic,random", "--json", "--out", str(out)]  # fmt: skip
    proc = subprocess.run(
        [sys.executable, "-m", "sensorless_push.cli", *argv],
        check=True, capture_output=True, text=True, cwd=ROOT,
    )  # fmt: skip
    data = json.loads(proc.stdout)
    assert {(r["observation"], r["policy"]) for r in data["rows"]} == {
        ("belief", "analytic"), ("belief", "random"), ("true", "analytic"), ("true", "random"),
    }  # fmt: skip
    assert out.exists()
    assert main(["compare", "--tasks", "nope", "--no-plot"]) == 2


# ---------------------------------------------------------------------------- rl-zoo
@pytest.mark.slow
@pytest.mark.parametrize("conf", [False, True], ids=["zoo-defaults", "our-yml"])
def test_rl_zoo_trains_the_env_and_its_model_loads(tmp_path, conf):
    """The rl-zoo3 command, ``python -m rl_zoo3.train --algo ppo --env SensorlessPush-v0
    --gym-packages push_env -n 256``, with the zoo's defaults or with ``-conf`` our yml."""
    pytest.importorskip("rl_zoo3")
    from agents import load_policy

    cmd = [
        sys.executable, "-m", "rl_zoo3.train", "--algo", "ppo", "--env", "SensorlessPush-v0",
        "--gym-packages", "push_env", "-n", "256", "-f", str(tmp_path),
    ]  # fmt: skip
    if conf:
        cmd += ["-conf", str(ROOT / "agents" / "hyperparams" / "ppo.yml")]
        cmd += ["-params", "n_steps:64", "batch_size:32", "n_envs:1"]
    subprocess.run(cmd, check=True, cwd=ROOT, capture_output=True, timeout=600)
    (zip_path,) = tmp_path.glob("ppo/SensorlessPush-v0_*/SensorlessPush-v0.zip")
    env = gym.make(push_env.ENV_ID)
    policy = load_policy(str(zip_path), env)
    assert env.action_space.contains(policy.predict(env.reset(seed=0)[0])[0])


def test_learning_curves_take_a_log_axis_when_budgets_differ(tmp_path, monkeypatch):
    """PPO's 20M pushes beside SAC's 2M: the pushes axis is logarithmic; PPO's seeds alone
    share a budget and keep the linear axis from zero."""
    import matplotlib.figure

    from agents.curves import plot_curves

    scales: list[str] = []

    def keep_scales(fig, *args, **kwargs):
        scales.extend(ax.get_xscale() for ax in fig.axes)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", keep_scales)
    runs = Path(__file__).resolve().parents[1] / "studies" / "model_world_agents"
    ppo = [runs / "ppo_calibrated_all" / f"seed{s}" for s in (0, 256)]
    plot_curves([*ppo, runs / "sac_calibrated_all" / "seed0"], tmp_path / "a.png")
    plot_curves(ppo, tmp_path / "b.png")
    assert scales == ["log", "linear"]
