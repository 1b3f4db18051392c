"""The sweep layer (experiments.sweep): same results for any backend and number of workers,
a retry per failed unit, failures named, partial results on Ctrl-C; and evaluate, compare and
reproduce on Ray give the JSON of a local run (timing fields aside)."""

from __future__ import annotations

import json
import math
import sys
import time
from pathlib import Path
from typing import Any

import pytest

from experiments import sweep
from experiments.evaluation import episode_units, run_episodes
from experiments.reproduce import plan, run
from sensorless_push import cli

TIMING = {"wall_s", "decision_s", "decision_ms"}  # keys whose values are wall times


def _untimed(obj: Any) -> Any:
    """A JSON document without its timing fields."""
    if isinstance(obj, dict):
        return {k: _untimed(v) for k, v in obj.items() if k not in TIMING}
    if isinstance(obj, list):
        return [_untimed(v) for v in obj]
    return obj


# ----------------------------------------------------------------- unit functions (module level)
def _work(unit: tuple[int, float]) -> float:
    """A small deterministic computation."""
    k, x = unit
    return sum(math.sin(x * i) for i in range(1000 + k))


def _flaky(unit: tuple[str, int]) -> int:
    """Fails the first time it sees its unit (a marker file says it was seen), then succeeds."""
    marker, k = unit
    path = Path(marker)
    if not path.exists():
        path.write_text("seen")
        raise RuntimeError(f"first attempt of unit {k}")
    return 10 * k


def _bad_three(unit: int) -> int:
    if unit == 3:
        raise ValueError("unit 3 is broken")
    return unit * unit


def _interrupt_at_three(unit: int) -> int:
    if unit == 3:
        raise KeyboardInterrupt
    return unit + 100


# ----------------------------------------------------------------------------- local backend
@pytest.mark.parametrize("workers", [1, 2])
def test_local_results_are_those_of_a_loop_in_the_units_order(workers):
    units = [(k, 0.1 * k) for k in range(12)]
    expected = [_work(u) for u in units]
    assert sweep.run_units(_work, units, workers=workers, progress=False) == expected


def test_evaluate_episodes_are_the_same_on_one_or_two_workers():
    # robust on the default step: its calibrated tables are shipped (a table built in this
    # process and one reloaded from the cache differ in their last bits: see docs/sweeps.md)
    for policy, task in (("analytic", {"step_size": 0.3}), ("random", {}), ("robust", {})):
        units = episode_units(policy, task, range(3))
        one, two = (
            [_untimed(r.metrics()) for r in run_episodes(units, workers=w, progress=False)]
            for w in (1, 2)
        )
        assert one == two and [e["seed"] for e in one] == [0, 1, 2]
    assert len(episode_units("random", {}, range(3))) == 1  # chained: one unit, in order


@pytest.mark.parametrize("workers", [1, 2])
def test_a_unit_that_fails_once_is_retried(tmp_path, workers):
    units = [(str(tmp_path / f"seen{k}"), k) for k in range(4)]
    assert sweep.run_units(_flaky, units, workers=workers, progress=False) == [0, 10, 20, 30]
    assert all((tmp_path / f"seen{k}").exists() for k in range(4))


@pytest.mark.parametrize("workers", [1, 2])
def test_a_unit_that_always_fails_is_named_and_the_others_are_kept(workers):
    with pytest.raises(sweep.SweepFailed) as info:
        sweep.run_units(_bad_three, list(range(6)), workers=workers, progress=False)
    exc = info.value
    assert list(exc.failures) == ["3"] and "unit 3 is broken" in exc.failures["3"]
    assert "3: ValueError: unit 3 is broken" in str(exc)
    assert exc.results == [0, 1, 4, None, 16, 25]


def test_ctrl_c_leaves_the_results_gathered_so_far():
    with pytest.raises(sweep.SweepInterrupted) as info:
        sweep.run_units(_interrupt_at_three, list(range(6)), progress=False)
    assert info.value.done == {0, 1, 2}
    assert info.value.results == [100, 101, 102, None, None, None]
    assert isinstance(info.value, KeyboardInterrupt)


def test_evaluate_after_ctrl_c_prints_the_finished_episodes(monkeypatch, capsys):
    from experiments import evaluation

    real = evaluation.run_episode_unit

    def interrupt_at_seed_2(unit):
        if unit.seeds == (2,):
            raise KeyboardInterrupt
        return real(unit)

    monkeypatch.setattr(evaluation, "run_episode_unit", interrupt_at_seed_2)
    argv = ["evaluate", "--policy", "analytic", "--episodes", "4", "--step-size", "0.4", "--json"]
    assert cli.main(argv) == 130
    doc = json.loads(capsys.readouterr().out)
    assert doc["interrupted"] is True and [e["seed"] for e in doc["episodes"]] == [0, 1]


def test_evaluate_names_an_episode_that_fails_twice(monkeypatch, capsys):
    from experiments import evaluation

    real = evaluation.run_episode_unit

    def broken_seed_1(unit):
        if unit.seeds == (1,):
            raise RuntimeError("the world exploded")
        return real(unit)

    monkeypatch.setattr(evaluation, "run_episode_unit", broken_seed_1)
    argv = ["evaluate", "--policy", "analytic", "--episodes", "3", "--step-size", "0.4", "--json"]
    assert cli.main(argv) == 1
    err = capsys.readouterr().err
    assert "1 of 3 units failed twice" in err and "seed 1: RuntimeError: the world exploded" in err


def test_bad_backend_options():
    with pytest.raises(ValueError, match="backend"):
        sweep.run_units(_work, [(0, 0.0)], backend="slurm")
    with pytest.raises(ValueError, match="workers"):
        sweep.run_units(_work, [(0, 0.0)], workers=0)
    argv = ["evaluate", "--policy", "analytic", "--episodes", "1", "--address", "auto"]
    assert cli.main(argv) == 2


def test_backend_ray_without_the_extra_is_one_line_and_exit_2(monkeypatch, capsys):
    from sensorless_push.commands import _backend

    monkeypatch.setattr(_backend, "ray_installed", lambda: False)
    for command in (
        ["evaluate", "--policy", "analytic", "--episodes", "1"],
        ["compare", "--episodes", "1", "--no-plot"],
        ["reproduce", "--quick", "--out", "unused"],
    ):
        assert cli.main([*command, "--backend", "ray"]) == 2
        err = capsys.readouterr().err
        assert err == (
            f"sensorless-push {command[0]} --backend ray needs the ray extra: "
            'pip install -e ".[ray]"\n'
        )


# ----------------------------------------------------------------------------------- Ray
@pytest.fixture(scope="module")
def local_ray():
    """A local Ray of 2 CPUs for this module, shut down at the end."""
    ray = pytest.importorskip("ray")
    ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])  # this file's unit functions
    t0 = time.perf_counter()
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    print(f"ray.init: {time.perf_counter() - t0:.1f} s")
    yield ray
    ray.shutdown()


def test_ray_gives_the_local_results(local_ray, tmp_path):
    units = [(k, 0.1 * k) for k in range(12)]
    assert sweep.run_units(_work, units, backend="ray", progress=False) == [_work(u) for u in units]
    flaky = [(str(tmp_path / f"seen{k}"), k) for k in range(3)]
    assert sweep.run_units(_flaky, flaky, backend="ray", progress=False) == [0, 10, 20]
    with pytest.raises(sweep.SweepFailed) as info:
        sweep.run_units(_bad_three, list(range(5)), backend="ray", progress=False)
    assert list(info.value.failures) == ["3"] and info.value.results == [0, 1, 4, None, 16]


def _cli_json(capsys, *argv: str) -> dict:
    assert cli.main(list(argv)) == 0
    return json.loads(capsys.readouterr().out)


def test_evaluate_on_ray_writes_the_local_json(local_ray, capsys):
    argv = ("evaluate", "--policy", "robust", "--episodes", "3", "--json")
    local = _cli_json(capsys, *argv)
    ray_doc = _cli_json(capsys, *argv, "--backend", "ray", "--workers", "2")
    assert _untimed(ray_doc) == _untimed(local)


def test_compare_on_ray_writes_the_local_json(local_ray, capsys):
    argv = ("compare", "--episodes", "2", "--tasks", "default,triangle", "--observations",
            "belief", "--policies", "analytic,random", "--no-plot", "--json")  # fmt: skip
    local = _cli_json(capsys, *argv, "--workers", "2")
    ray_doc = _cli_json(capsys, *argv, "--backend", "ray")
    assert len(local["rows"]) == 4 and _untimed(ray_doc) == _untimed(local)


def test_reproduce_episodes_on_ray_are_the_local_ones(local_ray):
    specs = [
        plan.EpisodeSpec.make(m, s, plan.task(step_size=0.4, randomize=r))
        for m in plan.PLANNERS
        for r in ({}, {"push_angle_noise": math.radians(3)})
        for s in (0, 1)
    ]
    local = run.run_specs(specs, workers=1, progress=False)
    on_ray = run.run_specs(specs, backend="ray", workers=2, progress=False)
    assert list(on_ray) == specs and all(local[s].same_as(on_ray[s]) for s in specs)


def _reproduce_json(tmp_path: Path, name: str, *extra: str) -> dict:
    out = tmp_path / name
    argv = ["reproduce", "--quick", "--out", str(out), "--no-progress", *extra]
    assert cli.main(argv) == 0
    doc = json.loads((out / "results.json").read_text())
    meta = doc.pop("meta")
    return {
        "meta": {k: meta[k] for k in ("quick", "episodes", "seeds", "distinct_episodes")},
        **doc,
    }


@pytest.mark.slow
def test_reproduce_quick_on_ray_writes_the_local_results(local_ray, tmp_path, capsys):
    local = _reproduce_json(tmp_path, "local")
    on_ray = _reproduce_json(tmp_path, "ray", "--backend", "ray")
    assert _untimed(on_ray) == _untimed(local)


def _curve(run: Path) -> list[list[str]]:
    """A run's evaluations.csv without its wall-time column."""
    rows = [line.split(",") for line in (run / "evaluations.csv").read_text().splitlines()]
    drop = rows[0].index("wall_s")
    return [r[:drop] + r[drop + 1 :] for r in rows]


@pytest.mark.slow
def test_training_seeds_as_tune_trials_are_the_local_runs(local_ray, tmp_path):
    # about 40 s: two seeds x two learning rates of tiny DQN runs, locally and as Tune trials
    from experiments import trials

    argv = ["--algo", "dqn", "--timesteps", "256", "--n-envs", "1", "--eval-freq", "128",
            "--eval-episodes", "1", "--no-analytic", "--no-progress",
            "-params", "learning_starts:64", "batch_size:32"]  # fmt: skip
    grid = {"learning_rate": ["0.0005", "0.005"]}
    local = trials.run_seeds(argv, [0, 1], tmp_path / "local", grid=grid, workers=2)
    on_ray = trials.run_seeds(argv, [0, 1], tmp_path / "ray", grid=grid, backend="ray")
    assert [(r["params"]["learning_rate"], r["seed"]) for r in on_ray] == [
        ("0.0005", 0), ("0.0005", 1), ("0.005", 0), ("0.005", 1)]  # fmt: skip
    assert (tmp_path / "ray" / "trials.csv").exists()
    for a, b in zip(local, on_ray, strict=True):
        for name in ("model.zip", "config.yml", "args.yml", "command.txt"):
            assert (Path(b["run"]) / name).exists(), name
        assert a["num_timesteps"] == b["num_timesteps"] == 256
        assert _curve(Path(a["run"])) == _curve(Path(b["run"]))
        assert a["final_error_m"] == b["final_error_m"] > 0
    assert _curve(Path(local[0]["run"])) != _curve(Path(local[1]["run"]))
    assert _curve(Path(local[0]["run"])) != _curve(Path(local[2]["run"]))


@pytest.mark.slow
def test_the_rllib_example_trains_ppo_for_a_few_iterations(local_ray):
    # about 20 s: examples/rllib_ppo.py, 3 iterations of 400 pushes on the new API stack
    import importlib.util

    pytest.importorskip("ray.rllib.algorithms.ppo")
    path = Path(__file__).parents[1] / "examples" / "rllib_ppo.py"
    spec = importlib.util.spec_from_file_location("rllib_ppo", path)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    rows = example.train(3, batch=400, max_pushes=60)
    assert [r["iteration"] for r in rows] == [1, 2, 3]
    assert all(math.isfinite(r["episode_return_mean"]) for r in rows)
    assert all(0 < r["episode_len_mean"] <= 60 for r in rows)


def test_train_seeds_options(monkeypatch, capsys):
    from experiments import trials

    args, rest = trials.split_argv(["--seeds", "0,1", "--algo", "dqn", "--timesteps", "9"])
    assert (args.seeds, args.backend, rest) == (
        "0,1",
        "local",
        ["--algo", "dqn", "--timesteps", "9"],
    )
    assert trials.seed_argv(rest, 1, Path("o"))[-4:] == ["--seed", "1", "--out", "o/seed1"]
    got = trials.trial_argv(["-params", "gamma:0.9"], 2, Path("o"), {"learning_rate": "1e-4"})
    assert got == ["-params", "learning_rate:1e-4", "gamma:0.9", "--seed", "2",
                   "--out", "o/learning_rate=1e-4_seed2"]  # fmt: skip
    with pytest.raises(ValueError, match="gamma"):
        trials.trial_argv(["-params", "gamma:0.9"], 0, Path("o"), {"gamma": "0.95"})
    with pytest.raises(SystemExit):
        trials.split_argv(["--seeds", "0,1", "--seed", "3"])
    monkeypatch.setattr(trials, "ray_installed", lambda: False)
    assert trials.main(["--seeds", "0", "--backend", "ray"]) == 2
    assert capsys.readouterr().err.endswith('needs the ray extra: pip install -e ".[ray]"\n')


def test_train_py_help_lists_the_trial_options_it_accepts():
    """Every option experiments.trials parses (but --out and --algo, which train.py's own help
    lists) is in ``python train.py --help``, and the help exits 0 without training."""
    import argparse
    import subprocess

    from experiments import trials

    done = subprocess.run(
        [sys.executable, "train.py", "--help"],
        cwd=Path(__file__).resolve().parents[1],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    parser = argparse.ArgumentParser(add_help=False)
    trials.add_trial_options(parser)
    flags = [f for a in parser._actions for f in a.option_strings]
    assert "--search-last" in flags and "--seeds" in flags
    missing = [f for f in flags if f"  {f} " not in done.stdout and f"  {f}\n" not in done.stdout]
    assert not missing, f"train.py --help lacks {missing}"
