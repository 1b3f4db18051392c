"""Several training seeds: a killed run resumes where it stopped (``--resume`` without a value),
``train.py --seeds ... --resume`` continues every seed, and ``agents.ship --seeds`` ships the
median seed (not the best) with every seed's score and compute, which the registry names."""

from __future__ import annotations

import csv
import shutil
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import yaml

import agents  # noqa: F401
import push_env

ROOT = Path(__file__).resolve().parents[1]
TINY = ["--n-envs", "1", "--no-progress", "-params", "n_steps:64", "batch_size:32", "n_epochs:1"]

KILL_AT = """
import os, signal, sys
from stable_baselines3.common.callbacks import BaseCallback
from agents.training import main

class Kill(BaseCallback):  # SIGKILL: no handler runs, nothing is saved at the end
    def _on_step(self):
        if self.num_timesteps >= int(sys.argv[1]):
            os.kill(os.getpid(), signal.SIGKILL)
        return True

main(sys.argv[2:], callbacks=[Kill()])
"""


def _rows(run: Path, name: str = "evaluations.csv") -> list[dict[str, str]]:
    with open(run / name) as f:
        return list(csv.DictReader(f))


def test_a_killed_run_resumes_where_it_stopped(tmp_path):
    from agents.training import main

    out = tmp_path / "run"
    argv = ["--algo", "ppo", "--timesteps", "320", "--out", str(out), "--resume", "--no-analytic",
            "--checkpoint-freq", "128", "--eval-freq", "96", "--eval-episodes", "1",
            *TINY]  # fmt: skip
    proc = subprocess.run([sys.executable, "-c", KILL_AT, "200", *argv], cwd=ROOT)
    assert proc.returncode == -9  # killed
    assert not (out / "model.zip").exists()
    (killed,) = yaml.safe_load((out / "config.yml").read_text())["training"]["sessions"]
    assert killed["steps"] == 128 and killed["to_checkpoint"]  # kept to its last checkpoint
    assert [int(r["timesteps"]) for r in _rows(out) if r["policy"] == "learned"] == [96, 192]
    assert (out / "checkpoints" / "model_128_steps.zip").exists()

    assert main(argv) == 0  # the same command again continues from the checkpoint at 128
    cfg = yaml.safe_load((out / "config.yml").read_text())
    assert cfg["training"]["num_timesteps"] >= 320
    assert cfg["training"]["sessions"][0] == killed and len(cfg["training"]["sessions"]) == 2
    assert cfg["training"]["sessions"][1]["steps"] == cfg["training"]["num_timesteps"] - 128
    steps = [int(r["timesteps"]) for r in _rows(out) if r["policy"] == "learned"]
    assert steps == [96, 192, 288]  # 192 again (after 128), once: the lost one moved aside
    lost = _rows(out, "evaluations_discarded.csv")
    assert [int(r["timesteps"]) for r in lost] == [192]
    assert len((out / "command.txt").read_text().splitlines()) == 2
    assert main(argv) == 0  # done: nothing more is trained
    again = yaml.safe_load((out / "config.yml").read_text())["training"]
    assert again == cfg["training"]


def test_resume_without_a_value_needs_out_and_the_same_options(tmp_path, capsys):
    from agents.training import main

    assert main(["--algo", "ppo", "--resume", "--timesteps", "8"]) == 2
    assert "give --out" in capsys.readouterr().err
    out = tmp_path / "run"
    argv = ["--algo", "ppo", "--timesteps", "64", "--out", str(out), "--eval-freq", "0", *TINY]
    assert main(argv) == 0
    assert main([*argv, "--resume", "--randomize", "all"]) == 2
    assert "differs from" in capsys.readouterr().err
    sac = ["--algo", "sac", *argv[2:], "--resume"]
    assert main(sac) == 2
    assert "--algo sac differs" in capsys.readouterr().err


@pytest.mark.slow
def test_train_py_seeds_resume_continues_every_seed(tmp_path):
    # about 90 s under load: two seeds trained twice through train.py --seeds (subprocesses)
    out = tmp_path / "trials"
    base = [sys.executable, str(ROOT / "train.py"), "--seeds", "0,1", "--algo", "ppo",
            "--out", str(out), "--resume", "--eval-freq", "64", "--eval-episodes", "1",
            *TINY]  # fmt: skip
    for steps in ("64", "128"):
        subprocess.run([*base, "--timesteps", steps], check=True, cwd=ROOT)
    for seed in (0, 1):
        cfg = yaml.safe_load((out / f"seed{seed}" / "config.yml").read_text())
        assert cfg["seed"] == seed and cfg["training"]["num_timesteps"] >= 128
        assert len(cfg["training"]["sessions"]) == 2


def _fake_seed_runs(tmp_path: Path, run: Path, scores: dict[int, float]) -> Path:
    """Copies of one trained run as seed<S>/ runs whose (only) evaluation scored ``scores[S]``."""
    trials = tmp_path / "trials"
    for k, (seed, score) in enumerate(scores.items()):
        dst = trials / f"seed{seed}"
        shutil.copytree(run, dst, ignore=shutil.ignore_patterns("tb", "checkpoints"))
        cfg = yaml.safe_load((dst / "config.yml").read_text())
        cfg["seed"] = seed
        cfg["training"]["wall_s"] = 10.0 * (k + 1)
        (dst / "config.yml").write_text(yaml.safe_dump(cfg, sort_keys=False))
        rows = _rows(dst)
        for r in rows:
            if r["policy"] == "learned":
                r["final_error_m"] = str(score)
        with open(dst / "evaluations.csv", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
        meta = {"timesteps": int(rows[-1]["timesteps"]), "final_error_m": score}
        (dst / "best_model.yml").write_text(yaml.safe_dump(meta))
    return trials


@pytest.fixture(scope="module")
def residual_run(tmp_path_factory) -> Path:
    from agents.training import train

    out = tmp_path_factory.mktemp("residual") / "run"
    return train(["--algo", "ppo", "--residual", "robust", "--timesteps", "64", "--out",
                  str(out), "--eval-freq", "64", "--eval-episodes", "1", *TINY])  # fmt: skip


def test_ship_seeds_ships_the_median_seed_and_names_every_seed(tmp_path, residual_run, monkeypatch):
    from agents import pretrained, ship
    from baselines import registry

    cfg = yaml.safe_load((residual_run / "config.yml").read_text())
    assert cfg["env_id"] == agents.PLANNER_ENV_ID and cfg["task"]["push_length_action"]
    curve = _rows(residual_run)
    assert [r["policy"] for r in curve] == ["robust", "learned"]  # beside robust, same seeds

    from agents.curves import plot_curves, read_curve

    c = read_curve(residual_run)["box"]  # the learned rows, robust as the reference
    assert list(c["timesteps"]) == [64.0]
    assert float(c["analytic_final_error_m"]) == float(curve[0]["final_error_m"])
    assert plot_curves([residual_run], tmp_path / "curve.png").stat().st_size > 0
    by_path = registry.make(str(residual_run))  # a run folder runs on robust's env too
    assert by_path.env_kwargs()["push_length_action"] and by_path.belief is not None
    trials = _fake_seed_runs(tmp_path, residual_run, {0: 0.30, 1: 0.10, 2: 0.20})
    folder = tmp_path / "pretrained"
    folder.mkdir()
    dst = ship.ship_seeds(trials, "robust+residual", folder=folder)
    shipped = yaml.safe_load(dst.with_suffix(".yml").read_text())
    assert shipped["median_seed"] == 2 and shipped["seed"] == 2  # the median, not the best (1)
    assert [s["seed"] for s in shipped["seeds"]] == [0, 1, 2]
    assert [s["score_final_error_m"] for s in shipped["seeds"]] == [0.3, 0.1, 0.2]
    assert shipped["compute"]["wall_s"] == 60.0
    pushes = [s["training_pushes"] for s in shipped["seeds"]]
    assert shipped["compute"]["training_pushes"] == sum(pushes) and min(pushes) >= 64
    for s in (0, 1, 2):
        assert (folder / f"robust_residual_seed{s}.zip").exists()
    assert (folder / "robust_residual.zip").read_bytes() == (
        trials / "seed2" / "best_model.zip"
    ).read_bytes()

    logs = ship.copy_logs(trials, tmp_path / "logs", seeds=True)  # what is committed of runs
    assert {p.relative_to(tmp_path / "logs").as_posix() for p in logs} >= {
        f"seed{s}/{f}" for s in (0, 1, 2) for f in ("config.yml", "evaluations.csv", "command.txt")
    }
    assert not list((tmp_path / "logs").rglob("*.zip"))

    monkeypatch.setattr(pretrained, "PRETRAINED_DIR", folder)
    pretrained.config_of.cache_clear()
    try:
        runs = pretrained.training_runs("robust+residual")
        assert runs == [(0, "robust+residual@seed0"), (1, "robust+residual@seed1"),
                        (2, "robust+residual@seed2")]  # fmt: skip
        spec = registry.make("robust+residual@seed1")
        assert spec.env_kwargs()["push_length_action"] and spec.extra == "rl"
        env = gym.make(push_env.ENV_ID, **spec.env_kwargs())
        policy = spec.build(env.unwrapped.task)
        obs, _ = env.reset(seed=0)
        action, _ = policy.predict(obs, episode_start=np.array([True]), deterministic=True)
        assert env.action_space.contains(action)
        with pytest.raises(ValueError, match="unknown policy"):
            registry.make("robust+residual@seed7")
    finally:
        pretrained.config_of.cache_clear()


def test_ship_seeds_errors(tmp_path, capsys, residual_run):
    from agents import ship

    _fake_seed_runs(tmp_path, residual_run, {0: 0.1})
    with pytest.raises(ValueError, match="only best_model.zip is evaluated as saved"):
        ship.ship_seeds(tmp_path / "trials", "robust+residual", model="model.zip")

    assert ship.main([str(tmp_path), "--seeds", "--name", "robust+residual"]) == 2
    assert "no seed<S>/ runs" in capsys.readouterr().err
    with pytest.raises(ValueError, match="'nope'"):
        ship.ship_seeds(tmp_path, "nope")
