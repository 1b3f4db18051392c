"""``train.py --physics model --finetune-pymunk N``: the model world's budget, then N pushes in
pymunk, resumable in either world."""

from __future__ import annotations

import pytest
import yaml

pytest.importorskip("stable_baselines3")

BASE = ["--algo", "ppo", "--physics", "model", "--n-envs", "4", "--timesteps", "32"]
BASE += ["-params", "n_steps:8", "batch_size:16", "--eval-freq", "1000000", "--eval-episodes", "1"]
BASE += ["--no-analytic", "--no-progress", "--finetune-n-envs", "1"]


def _worlds():
    """A callback recording, at every step, whether the training env is the model world."""
    from stable_baselines3.common.callbacks import BaseCallback

    from agents.vecenv import GymnasiumVecEnv

    class Worlds(BaseCallback):
        def __init__(self) -> None:
            super().__init__()
            self.seen: list[tuple[int, str]] = []

        def _on_step(self) -> bool:
            model = isinstance(self.training_env.unwrapped, GymnasiumVecEnv)
            self.seen.append((self.num_timesteps, "model" if model else "pymunk"))
            return True

    return Worlds()


def test_the_model_world_budget_then_pymunk_and_a_resume_stays_in_pymunk(tmp_path):
    from stable_baselines3 import PPO

    from agents.finetune import SWITCH_MODEL
    from agents.training import main

    out = tmp_path / "run"
    worlds = _worlds()
    assert main([*BASE, "--finetune-pymunk", "32", "--out", str(out)], [worlds]) == 0
    config = yaml.safe_load((out / "config.yml").read_text())
    assert config["finetune"] == {"timesteps": 32, "n_envs": 1}
    assert config["training"]["num_timesteps"] == 64
    model_steps = [t for t, w in worlds.seen if w == "model"]
    pymunk_steps = [t for t, w in worlds.seen if w == "pymunk"]
    assert max(model_steps) == 32 and min(pymunk_steps) == 33 and max(pymunk_steps) == 64
    assert PPO.load(out / SWITCH_MODEL).num_timesteps == 32  # the model at the switch
    # PPO's rollout keeps its pushes: 8 steps x 4 envs = 32 steps x 1 env
    assert PPO.load(out / "model.zip").n_steps == 32

    again = _worlds()
    assert main([*BASE, "--finetune-pymunk", "64", "--out", str(out), "--resume"], [again]) == 0
    assert {w for _, w in again.seen} == {"pymunk"}
    assert yaml.safe_load((out / "config.yml").read_text())["training"]["num_timesteps"] == 96


def test_finetune_needs_the_model_world(capsys):
    from agents.training import main

    assert main(["--algo", "ppo", "--finetune-pymunk", "100"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "--finetune-pymunk 100" in err and "pymunk" in err
    assert main(["--algo", "ppo", "--physics", "model", "--finetune-n-envs", "0"]) == 2
    assert "--finetune-n-envs" in capsys.readouterr().err
