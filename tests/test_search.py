"""Hyperparameter search (experiments.search through experiments.trials --search): range files
checked with errors that name the bad key, seeded suggestions (same seed, same configs) drawn
inside the ranges, the trial table and best.yml of a tiny search, and (-m slow) Tune's
OptunaSearch on Ray suggesting the configs of the local search."""

from __future__ import annotations

import csv
import json
import sys
import time
from pathlib import Path

import pytest
import yaml

from experiments import search, search_ranges, trials
from experiments.report import search as report_search

pytest.importorskip("optuna")

RANGES = {
    "learning_rate": {"loguniform": [1.0e-5, 1.0e-3]},
    "gamma": {"uniform": [0.9, 0.999]},
    "target_update_interval": {"logint": [100, 1000]},
    "exploration_fraction": {"uniform": [0.1, 0.5]},
    "batch_size": {"choice": [16, 32]},
    "policy_kwargs": {"choice": [{"net_arch": [16]}, {"net_arch": [32, 32]}]},
}
TINY = ["--algo", "dqn", "--timesteps", "128", "--n-envs", "1", "--eval-freq", "128",
        "--eval-episodes", "1", "--no-analytic", "--no-progress",
        "-params", "learning_starts:32", "buffer_size:1000",
        "env_kwargs:{action_type: discrete, n_actions: 16, max_pushes: 20}"]  # fmt: skip


def _fake(points):
    """An objective without training: smaller learning rates are better."""
    return [c["learning_rate"] * (1 + c["gamma"]) for _, c in points]


def _configs(seed: int, n: int = 12, batch: int = 1) -> list[dict]:
    return [c for _, c, _ in search.search_local(RANGES, n, seed, _fake, batch=batch)]


# ------------------------------------------------------------------------- range files
@pytest.mark.parametrize(
    ("table", "match"),
    [
        ({"gamma": 0.98}, "gamma: a range is one of"),
        ({"gamma": {"uniform": [0.9, 0.99], "int": [1, 2]}}, "gamma: a range is one of"),
        ({"gamma": {"normal": [0.9, 0.01]}}, "gamma: unknown range 'normal'"),
        ({"gamma": {"uniform": [0.99, 0.9]}}, r"gamma: uniform needs low < high, got \[0.99"),
        ({"gamma": {"uniform": [0.9]}}, r"gamma: uniform takes \[low, high\], got \[0.9\]"),
        ({"gamma": {"uniform": [0.9, "high"]}}, "gamma: a bound must be a number, got 'high'"),
        ({"gamma": {"uniform": [0.9, float("inf")]}}, "gamma: a bound must be a finite"),
        ({"learning_rate": {"loguniform": [0, 1e-3]}}, "learning_rate: loguniform needs low > 0"),
        ({"n_epochs": {"int": [3.5, 10]}}, "n_epochs: an int range takes integer bounds, got 3.5"),
        ({"n_epochs": {"int": [True, 10]}}, "n_epochs: a bound must be a number, got True"),
        ({"batch_size": {"choice": []}}, "batch_size: choice takes a non-empty list"),
        ({"batch_size": {"choice": [32, 32]}}, "batch_size: choice lists a value twice"),
        ({}, "expected a mapping of hyperparameter to range"),
        ([1, 2], "expected a mapping of hyperparameter to range"),
        ({3: {"uniform": [0, 1]}}, "a hyperparameter name must be a string, got 3"),
    ],
)
def test_bad_ranges_are_named(table, match):
    with pytest.raises(ValueError, match=match):
        search_ranges.check_ranges(table)


def test_range_files_load_and_name_what_is_wrong(tmp_path):
    for algo in ("dqn", "ppo", "sac"):  # the shipped files are valid, every key a hyperparameter
        ranges = search_ranges.load_ranges(search_ranges.default_file(algo))
        search_ranges.check_keys(ranges, algo)
    path = tmp_path / "r.yml"
    path.write_text("learning_rate: {loguniform: [1e-5, 1e-3]}\n")  # YAML reads 1e-5 as a string
    assert search_ranges.load_ranges(path) == {"learning_rate": {"loguniform": [1e-5, 1e-3]}}
    with pytest.raises(ValueError, match="no search range file"):
        search_ranges.load_ranges(tmp_path / "missing.yml")
    with pytest.raises(ValueError, match="not dqn hyperparameters: gama"):
        search_ranges.check_keys({"gama": {"uniform": [0.9, 0.99]}}, "dqn")
    with pytest.raises(ValueError, match="not dqn hyperparameters: env"):
        search_ranges.check_keys({"env": {"choice": [1, 2]}}, "dqn")


def test_search_options_and_one_line_errors(tmp_path, capsys):
    with pytest.raises(SystemExit):
        trials.split_argv(["--search", "--grid", "gamma=0.9,0.95"])
    with pytest.raises(SystemExit):
        trials.split_argv(["--search", "--trials", "0"])
    with pytest.raises(SystemExit):
        trials.split_argv(["--algo", "dqn"])  # neither --seeds nor --search
    args, rest = trials.split_argv(["--search", "--algo", "dqn", "--timesteps", "9"])
    assert (args.search, args.seeds, args.trials, rest) == ("", "0", 10, rest)
    bad = tmp_path / "bad.yml"
    bad.write_text("gamma: {uniform: [0.99, 0.9]}\n")
    out = str(tmp_path / "out")
    capsys.readouterr()
    assert trials.main(["--algo", "dqn", "--search", str(bad), "--out", out]) == 2
    assert capsys.readouterr().err == (
        "experiments.trials: error: gamma: uniform needs low < high, got [0.99, 0.9]\n"
    )
    argv = ["--algo", "dqn", "--search", "--out", out, "-params", "gamma:0.9"]
    assert trials.main(argv) == 2  # searched and fixed at once
    assert capsys.readouterr().err.endswith("-params and --grid/--search both set ['gamma']\n")
    for extra, got in [(["--timesteps", "300"], "10, 20000 and 300"),  # no evaluation in 300 steps
                       (["--eval-freq", "0"], "10, 0 and 200000"),
                       (["--eval-episodes", "0"], "0, 20000 and 200000")]:  # fmt: skip
        assert trials.main(["--algo", "dqn", "--search", "--out", out, *extra]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith("experiments.trials: error: a search ")
        assert err.endswith(f"got {got}\n")
    with pytest.raises(SystemExit):
        trials.split_argv(["--search", "--search-last", "0"])
    assert "--search-last must be at least 1, got 0" in capsys.readouterr().err
    # 200000 steps, an evaluation every 20000: 10 evaluations, not 11
    assert trials.main(["--algo", "dqn", "--search", "--out", out, "--search-last", "11"]) == 2
    assert capsys.readouterr().err == (
        "experiments.trials: error: --search-last 11 needs as many evaluations, but "
        "--timesteps 200000 with --eval-freq 20000 makes 10\n"
    )
    rf = tmp_path / "rf.yml"
    rf.write_text("reward_final: {choice: [0, 30]}\n")
    argv = ["--algo", "sac", "--observation", "calibrated", "--search", str(rf), "--out", out]
    assert trials.main([*argv, "--reward-final", "10"]) == 2  # searched and fixed at once
    assert capsys.readouterr().err.endswith(
        "--reward-final and the searched reward_final both set the reward\n"
    )
    assert not (tmp_path / "out").exists()


def test_the_objective_is_the_mean_of_each_runs_last_evaluations():
    runs = [
        {"run": "a", "evaluation_errors_m": [0.9, 0.2, 0.4]},
        {"run": "b", "evaluation_errors_m": [0.5, 0.1, 0.1]},
    ]
    assert search.objective(runs) == pytest.approx((0.4 + 0.1) / 2)
    assert search.objective(runs, last=2) == pytest.approx((0.3 + 0.1) / 2)
    with pytest.raises(RuntimeError, match="a made 3 evaluations, the objective needs 4"):
        search.objective(runs, last=4)
    rows = search._rows(7, {"gamma": 0.9}, [0, 1], runs, last=2)
    assert [r["objective_m"] for r in rows] == [pytest.approx(0.2)] * 2
    assert search.best_trial([*search._rows(3, {}, [0, 1], runs, 1), *rows])[:2] == (
        7,
        pytest.approx(0.2),
    )


def test_best_yml_is_read_by_train_py_whatever_env_the_run_trained_on(tmp_path, monkeypatch):
    # a run on the planner's information trains on SensorlessPushPlanner-v0, but train.py reads
    # the hyperparameter table's SensorlessPush-v0 entry: best.yml must be under that key
    from agents.models import load_hyperparams

    run = tmp_path / "trial000_seed0"
    run.mkdir()
    hp = {"policy": "MlpPolicy", "n_envs": 2, "env_kwargs": {}, "gamma": 0.93}
    config = {"algo": "dqn", "env_id": "SensorlessPushPlanner-v0", "hyperparams": hp}
    (run / "config.yml").write_text(yaml.safe_dump(config))
    r = {"run": str(run), "num_timesteps": 10, "evaluation_errors_m": [0.5, 0.2]}
    rows = search._rows(0, {"gamma": 0.93}, [0], [r], last=2)
    assert load_hyperparams("dqn", path=search.write_best(rows, tmp_path)) == hp
    monkeypatch.chdir(tmp_path)  # the command in its comment: relative under the working dir
    text = search.write_best(rows, tmp_path.resolve()).read_text()
    assert "--hyperparams best.yml\n" in text and str(tmp_path.resolve()) not in text


# ------------------------------------------------------------------------- suggestions
def test_same_seed_same_configs_inside_the_ranges():
    first, again, other = _configs(0), _configs(0), _configs(1)
    assert first == again  # past TPE's 10 random start-up trials, so both phases are seeded
    assert first != other
    assert len({json.dumps(c, sort_keys=True) for c in first}) == len(first)
    for config in first + other:
        assert list(config) == list(RANGES)
        assert all(search_ranges.contains(RANGES[k], v) for k, v in config.items()), config
    assert {json.dumps(c["policy_kwargs"]) for c in first} == {
        '{"net_arch": [16]}',
        '{"net_arch": [32, 32]}',
    }  # non-scalar choices come back as the YAML values
    # TPE's start-up trials are random draws in order: trials at a time (as --workers runs
    # them, locally or on Tune) change nothing there
    assert _configs(0, batch=3)[:10] == first[:10]


def test_suggested_values_reach_training_exactly():
    from agents.training import parse_set

    for config in _configs(2, n=5):
        items = [f"{k}:{search_ranges.param_text(v)}" for k, v in config.items()]
        assert parse_set(items) == config


# ------------------------------------------------------------------------ a tiny search
def test_a_tiny_search_writes_the_table_and_the_best_config(tmp_path, capsys):
    # about 20 s on 2 busy cores: 2 trials of 128 DQN steps, 2 at a time
    pytest.importorskip("stable_baselines3")
    from agents.models import load_hyperparams

    path = tmp_path / "ranges.yml"
    path.write_text(yaml.safe_dump(RANGES, sort_keys=False))
    out = tmp_path / "search"
    argv = ["--search", str(path), "--trials", "2", "--workers", "2", "--out", str(out), *TINY]
    assert trials.main(argv) == 0
    printed = capsys.readouterr().out
    rows = json.loads((out / "trials.json").read_text())
    assert [(r["trial"], r["seed"]) for r in rows] == [(0, 0), (1, 0)]
    assert rows[0]["params"] != rows[1]["params"]
    assert [r["params"] for r in rows] == _configs(0, n=2)  # the suggestions of the seed
    for r in rows:
        assert all(search_ranges.contains(RANGES[k], v) for k, v in r["params"].items())
        assert Path(r["run"]) == out / f"trial{r['trial']:03d}_seed0"
        trained = yaml.safe_load((Path(r["run"]) / "config.yml").read_text())["hyperparams"]
        assert {k: trained[k] for k in RANGES} == r["params"]  # what the run trained with
        assert r["num_timesteps"] == 128 and r["final_error_m"] > 0 and r["wall_s"] > 0
    with open(out / "trials.csv") as f:
        table = list(csv.DictReader(f))
    assert list(table[0]) == ["trial", "seed", *RANGES, *trials.RUN_KEYS]
    assert [json.loads(t["policy_kwargs"]) for t in table] == [
        r["params"]["policy_kwargs"] for r in rows
    ]
    best = min(rows, key=lambda r: r["final_error_m"])
    assert f"best: trial {best['trial']}, final error" in printed
    entry = load_hyperparams("dqn", path=out / "best.yml")
    assert entry == yaml.safe_load((Path(best["run"]) / "config.yml").read_text())["hyperparams"]
    assert {k: entry[k] for k in RANGES} == best["params"]
    assert (out / "search.png").stat().st_size > 0


# ----------------------------------------------------------------------------------- Ray
@pytest.fixture(scope="module")
def local_ray():
    """A local Ray of 2 CPUs for this module, shut down at the end."""
    ray = pytest.importorskip("ray")
    ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])
    t0 = time.perf_counter()
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    print(f"ray.init: {time.perf_counter() - t0:.1f} s")
    yield ray
    ray.shutdown()


@pytest.mark.slow
def test_optuna_search_on_tune_suggests_the_local_configs(local_ray, tmp_path):
    # about 60 s: 3 trials of 128 DQN steps on Tune (2 at a time) and locally (1 at a time)
    pytest.importorskip("ray.tune.search.optuna")
    argv = TINY
    on_ray = search.run_search(argv, RANGES, 3, [0], tmp_path / "ray", search_seed=4,
                               backend="ray", workers=2)  # fmt: skip
    local = search.run_search(argv, RANGES, 3, [0], tmp_path / "local", search_seed=4,
                              progress=False)  # fmt: skip
    assert [r["trial"] for r in on_ray] == [0, 1, 2]
    assert [r["params"] for r in on_ray] == [r["params"] for r in local]
    assert [r["final_error_m"] for r in on_ray] == [r["final_error_m"] for r in local]
    assert (tmp_path / "ray" / "tune" / "trials.csv").exists()
    for r in on_ray:
        assert Path(r["run"]) == tmp_path / "ray" / f"trial{r['trial']:03d}_seed0"
        assert (Path(r["run"]) / "model.zip").exists()


# ------------------------------------------------------------------ the committed search
@pytest.mark.parametrize("algo", list(report_search.SEARCHES))
def test_a_committed_search_recomputes_and_its_table_bolds_the_pick(algo):
    path = Path(__file__).parents[1] / report_search.SEARCHES[algo].trials
    rows = json.loads(path.read_text())
    for r in rows:  # every objective is the mean of its run's last evaluations
        assert r["objective_m"] == pytest.approx(search.objective([r], r["last"]))
    best = search.best_trial(rows)[0]
    text = report_search.search_table(rows, "cmd")
    bold = [line for line in text.splitlines() if "**" in line]
    assert len(bold) == 1 and bold[0].startswith(f"| {best} |")
    picked = yaml.safe_load(path.with_name("best.yml").read_text())
    params = next(r["params"] for r in rows if r["trial"] == best)
    hp = picked["SensorlessPush-v0"]
    assert {k: hp[k] for k in params} == params  # best.yml holds the pick's values


def test_a_search_table_says_when_the_search_stopped_before_its_trials():
    rows = [{"trial": k, "seed": 0, "params": {"gamma": 0.9 + k / 100}, "num_timesteps": 10,
             "last": 1, "evaluation_errors_m": [1.0 - k / 10], "objective_m": 1.0 - k / 10,
             "wall_s": 60.0} for k in range(3)]  # fmt: skip
    assert "`cmd --trials 3`: 3 trials, each" in report_search.search_table(rows, "cmd --trials 3")
    stopped = report_search.search_table(rows, "cmd --trials 10")
    assert "3 trials (of the 10 asked for: the search was stopped after them), each" in stopped
