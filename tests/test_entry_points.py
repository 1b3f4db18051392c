"""The README's commands as a new user types them, in subprocesses, as after a fresh install.

Every other training test passes ``--no-progress``; here ``train.py`` runs with its progress bar
on, as in the README, so a missing dependency of the bar (SB3's needs tqdm and rich) fails CI.
The rl-zoo3 command runs here too (the ``zoo`` extra is part of ``[all]``).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SMALL_PPO = ["n_steps:64", "batch_size:32", "n_epochs:1"]  # a few seconds of training


def _run(cmd: list[str], cwd: Path, timeout: float = 240) -> subprocess.CompletedProcess:
    env = {**os.environ, "MPLBACKEND": "Agg"}
    return subprocess.run(
        cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout, check=False
    )


def test_train_py_runs_with_its_progress_bar(tmp_path: Path) -> None:
    pytest.importorskip("stable_baselines3")
    out = tmp_path / "run"
    cmd = [sys.executable, str(ROOT / "train.py"), "--algo", "ppo", "--timesteps", "128",
           "--n-envs", "1", "--eval-freq", "0", "--out", str(out),
           "-params", *SMALL_PPO]  # fmt: skip
    res = _run(cmd, ROOT)
    assert res.returncode == 0, res.stderr[-3000:]
    assert (out / "model.zip").exists()
    assert "--no-progress" not in (out / "command.txt").read_text()


def test_rl_zoo_trains_the_env(tmp_path: Path) -> None:
    """The README's rl-zoo command, shortened: ``python -m rl_zoo3.train --algo ppo --env
    SensorlessPush-v0 --gym-packages push_env``."""
    pytest.importorskip("rl_zoo3")
    cmd = [sys.executable, "-m", "rl_zoo3.train", "--algo", "ppo", "--env", "SensorlessPush-v0",
           "--gym-packages", "push_env", "-n", "128", "--log-folder", str(tmp_path),
           "--eval-freq", "-1", "--save-freq", "-1", "-params", *SMALL_PPO,
           "n_envs:1"]  # fmt: skip
    res = _run(cmd, tmp_path)
    assert res.returncode == 0, res.stderr[-3000:]
    assert list(tmp_path.rglob("SensorlessPush-v0.zip")), sorted(tmp_path.rglob("*"))


def test_train_py_runs_several_seeds_as_trials(tmp_path: Path) -> None:
    """``train.py --seeds 0,1`` hands over to experiments.trials: one ordinary run per seed."""
    pytest.importorskip("stable_baselines3")
    import json

    out = tmp_path / "trials"
    cmd = [sys.executable, str(ROOT / "train.py"), "--seeds", "0,1", "--algo", "ppo",
           "--timesteps", "128", "--n-envs", "1", "--eval-freq", "0", "--out", str(out),
           "--no-progress", "-params", *SMALL_PPO]  # fmt: skip
    res = _run(cmd, ROOT)
    assert res.returncode == 0, res.stderr[-3000:]
    for seed in (0, 1):
        assert (out / f"seed{seed}" / "model.zip").exists()
        assert f"--seed {seed}" in (out / f"seed{seed}" / "command.txt").read_text()
    rows = json.loads((out / "trials.json").read_text())
    assert sorted(r["seed"] for r in rows) == [0, 1]
