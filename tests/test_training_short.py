"""A short ``train.py`` run: it trains the asked steps rounded up to one rollout, says so, and
evaluates the agent at least once."""

from __future__ import annotations

import csv

import pytest
import yaml

pytest.importorskip("stable_baselines3")


def test_a_run_shorter_than_a_rollout_and_an_evaluation_period(tmp_path, capsys):
    from agents.training import main

    out = tmp_path / "run"
    argv = ["--algo", "ppo", "--timesteps", "100", "--n-envs", "1", "--set", "n_steps:64",
            "batch_size:32", "--out", str(out), "--no-progress", "--eval-episodes", "1",
            "--no-analytic", "--vec-env", "dummy"]  # fmt: skip
    assert main(argv) == 0
    printed = capsys.readouterr().out
    assert "--timesteps 100: training 128, whole rollouts of 64 steps" in printed
    config = yaml.safe_load((out / "config.yml").read_text())
    assert config["training"]["num_timesteps"] == 128  # 100 rounded up to 2 rollouts of 64
    with open(out / "evaluations.csv") as f:
        rows = [r for r in csv.DictReader(f) if r["policy"] == "learned"]
    assert [int(r["timesteps"]) for r in rows] == [128]  # evaluated once, at the end
