"""``--randomize PRESET_OR_JSON`` on ``reproduce`` and ``train.py``: parsed like evaluate's,
validated as gym.make validates it (one line, exit 2), and recorded with the run."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from experiments.reproduce.plan import ASSUMPTIONS, Plan
from push_env.randomize import PRESETS
from sensorless_push import cli

BAD = [
    ("windy", "not a preset"),  # neither a preset nor JSON
    ('{"com_offset": 0.03', "not a preset"),  # broken JSON
    ("[0.03]", "must be an object"),
    ('{"com_ofset": 0.03}', "unknown randomize key 'com_ofset'"),  # gym.make's own error
    ('{"floor_friction": [0.5, 0.2]}', "floor_friction"),
]


def _one_line(err: str, message: str) -> None:
    assert len(err.strip().splitlines()) == 1, err
    assert message in err and "Traceback" not in err


@pytest.mark.parametrize(("value", "message"), BAD)
def test_reproduce_refuses_a_bad_randomize_in_one_line(tmp_path, capsys, value, message):
    code = cli.main(["reproduce", "--quick", "--out", str(tmp_path), "--randomize", value])
    assert code == 2
    _one_line(capsys.readouterr().err, message)
    assert not any(tmp_path.iterdir())  # refused before anything ran


@pytest.mark.parametrize(("value", "message"), BAD)
def test_train_refuses_a_bad_randomize_in_one_line(tmp_path, capsys, value, message):
    pytest.importorskip("stable_baselines3")
    from agents.training import main

    out = tmp_path / "run"
    assert main(["--randomize", value, "--out", str(out), "--no-progress"]) == 2
    _one_line(capsys.readouterr().err, message)
    assert not out.exists()


def test_robustness_names_a_bad_preset_in_one_line(capsys):
    assert cli.main(["robustness", "--presets", "com,windy", "--no-progress"]) == 2
    _one_line(capsys.readouterr().err, "unknown preset 'windy'")


def test_the_reproduction_plan_runs_every_configuration_in_the_given_world():
    base = PRESETS["com"]
    nominal, randomized = Plan(1, quick=True).groups(), Plan(1, quick=True, randomize=base).groups()
    assert list(nominal) == list(randomized)
    sweeps = {a.name: a for a in ASSUMPTIONS}
    for name, specs in randomized.items():
        for plain, spec in zip(nominal[name], specs, strict=True):
            want = {**base, **json.loads(plain.task_json)["randomize"]}
            assert json.loads(spec.task_json)["randomize"] == want
    # an assumption's own key wins over the base world's
    com = Plan(1, quick=True, randomize={"com_offset": 0.01}).groups()
    v = sweeps["com_offset"].quick[-1]
    assert json.loads(com[f"com_offset/{v}/paper"][0].task_json)["randomize"] == {"com_offset": v}


def test_reproduce_passes_the_preset_to_every_episode(tmp_path, monkeypatch):
    """The CLI's ``--randomize all`` reaches every episode spec (the run stops at the sweep)."""
    import experiments.reproduce as reproduce

    seen = []

    def stop(specs, **_):
        seen.extend(specs)
        raise KeyboardInterrupt

    monkeypatch.setattr(reproduce, "run_specs", stop)
    with pytest.raises(KeyboardInterrupt):
        cli.main(["reproduce", "--quick", "--out", str(tmp_path), "--randomize", "all"])
    assert seen
    plain = {k: (list(v) if isinstance(v, tuple) else v) for k, v in PRESETS["all"].items()}
    for spec in seen:
        randomize = json.loads(spec.task_json)["randomize"]
        assert set(randomize) == set(plain)
        untouched = [k for k in plain if randomize[k] == plain[k]]
        assert len(untouched) >= len(plain) - 1  # an assumption's sweep changes at most its key


@pytest.mark.slow
def test_reproduce_records_its_world(tmp_path):
    out = tmp_path / "rep"
    assert cli.main(["reproduce", "--quick", "--episodes", "1", "--out", str(out),
                     "--randomize", "com", "--no-progress"]) == 0  # fmt: skip
    doc = json.loads((out / "results.json").read_text())
    assert doc["meta"]["randomize"] == PRESETS["com"]
    assert "--randomize" in doc["meta"]["command"] and "com_offset" in doc["meta"]["command"]
    assert "randomized world" in (out / "results.md").read_text()


def test_train_trains_in_the_randomized_world_and_records_it(tmp_path):
    pytest.importorskip("stable_baselines3")
    from stable_baselines3.common.callbacks import BaseCallback

    from agents.training import main

    class Worlds(BaseCallback):
        """The CoM offset of the training env's world at every step."""

        def __init__(self) -> None:
            super().__init__()
            self.offsets: list[np.ndarray] = []

        def _on_step(self) -> bool:
            truth = self.training_env.get_attr("world_truth")[0]
            self.offsets.append(np.asarray(truth["com_offset"]))
            return True

    out = tmp_path / "run"
    worlds = Worlds()
    argv = ["--algo", "ppo", "--timesteps", "64", "--n-envs", "1", "--out", str(out),
            "--eval-freq", "0", "--no-progress", "--randomize", "com",
            "-params", "n_steps:32", "batch_size:32", "n_epochs:1"]  # fmt: skip
    assert main(argv, callbacks=[worlds]) == 0
    config = yaml.safe_load((out / "config.yml").read_text())
    assert config["env_kwargs"]["randomize"] == PRESETS["com"]
    assert config["task"]["randomize"] == PRESETS["com"]
    assert yaml.safe_load((out / "args.yml").read_text())["randomize"] == "com"
    assert "--randomize com" in (out / "command.txt").read_text()
    radii = [float(np.hypot(*o)) for o in worlds.offsets]
    assert len(radii) >= 64 and all(0 < r <= PRESETS["com"]["com_offset"] for r in radii)
    assert len({round(r, 9) for r in radii}) > 1  # a new world at each reset


def test_train_without_randomize_trains_in_the_nominal_world(tmp_path):
    pytest.importorskip("stable_baselines3")
    from agents.training import build_parser, run_config

    args = build_parser().parse_args([])
    args.timesteps, args.n_envs, args.vec_env = 64, 1, "dummy"
    config = run_config(args, {"env_kwargs": {}})
    assert "randomize" not in config["env_kwargs"] and config["task"]["randomize"] == {}
