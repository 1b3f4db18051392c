"""Hyperparameter search over ranges: ``python train.py --algo dqn --search [FILE] --trials N
--seeds 0 [--backend ray]`` (through :mod:`experiments.trials`).

The ranges are data, one YAML per algorithm (``agents/hyperparams/search/<algo>.yml``), a
mapping of hyperparameter to one range::

    learning_rate: {loguniform: [1.0e-5, 1.0e-3]}
    gamma: {uniform: [0.9, 0.999]}
    target_update_interval: {int: [500, 5000]}          # inclusive; logint: on a log scale
    batch_size: {choice: [32, 64, 128]}                 # any YAML values, lists included

Optuna's TPE sampler, seeded, suggests the configs: with ``--backend local`` directly (ask and
tell, ``--workers`` trials at a time as sweep units), with ``--backend ray`` through Tune's
``OptunaSearch`` (the same define-by-run function and sampler, ``--workers`` trials at a time).
A trial trains one ordinary run per seed (``OUT/trial<K>_seed<S>``, the config as
``-params key:value``); its objective is the mean over its seeds of the learned policy's final
error at the run's last evaluation (``--search-last K``: the mean over its last K evaluations,
for agents whose evaluations swing). Trials report once, at the end (the training runs in a
process of its own), so there is no intermediate result for an ASHA scheduler or a pruner to
act on. The best config goes to ``OUT/best.yml`` as a hyperparameter YAML for ``train.py
--hyperparams``.
"""

from __future__ import annotations

import functools
import json
import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import yaml

from experiments.search_ranges import decode, define, param_text
from experiments.sweep import run_units
from experiments.training_runs import init_ray, train_unit, trial_argv, write_table
from push_env.seeds import check_not_reporting

__all__ = [
    "TPE_STARTUP",
    "best_trial",
    "objective",
    "plot",
    "run_search",
    "sampler",
    "search_local",
    "summary",
    "trial_units",
    "write_best",
]

#: trials the TPE sampler draws at random before it suggests (Optuna's default n_startup_trials)
TPE_STARTUP = 10


def sampler(seed: int) -> Any:
    """The seeded TPE sampler of both backends."""
    import optuna

    return optuna.samplers.TPESampler(seed=seed, n_startup_trials=TPE_STARTUP)


# ----------------------------------------------------------------------------------- trials
def trial_units(
    argv: Sequence[str], number: int, params: dict[str, Any], seeds: Sequence[int], out: Path
) -> list[tuple[str, ...]]:
    """A trial's training runs, one per seed: ``OUT/trial<K>_seed<S>``."""
    text = {k: param_text(v) for k, v in params.items()}
    return [tuple(trial_argv(argv, s, out, text, name=f"trial{number:03d}_seed{s}")) for s in seeds]


def objective(runs: Sequence[dict[str, Any]], last: int = 1) -> float:
    """A trial's objective: over its runs, the mean of each run's final error [m] at its last
    ``last`` evaluations; a run with fewer evaluations is an error (a search needs
    ``--eval-freq`` <= ``--timesteps``)."""
    scores = []
    for r in runs:
        errs = r["evaluation_errors_m"][-last:]
        if len(errs) < last or not all(math.isfinite(e) for e in errs):
            raise RuntimeError(
                f"{r['run']} made {len(r['evaluation_errors_m'])} evaluations, the objective "
                f"needs {last}: use --eval-freq <= --timesteps / {last}"
            )
        scores.append(sum(errs) / len(errs))
    return sum(scores) / len(scores)


def _rows(
    number: int, params: dict[str, Any], seeds: Sequence[int], runs: list[dict], last: int
) -> list:
    """The table rows of one trial (a row per seed), each with the trial's objective."""
    value = objective(runs, last)
    return [
        {"trial": number, "seed": s, "params": params, **r, "objective_m": value, "last": last}
        for s, r in zip(seeds, runs, strict=True)
    ]


def search_local(
    ranges: dict[str, dict[str, Any]],
    n_trials: int,
    seed: int,
    run: Callable[[list[tuple[int, dict[str, Any]]]], list[float]],
    batch: int = 1,
) -> list[tuple[int, dict[str, Any], float]]:
    """Optuna's ask and tell: ``batch`` trials at a time, ``run([(number, config), ...])``
    gives their objectives; (number, config, objective) per trial."""
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(direction="minimize", sampler=sampler(seed))
    done = []
    while len(done) < n_trials:
        asked = [study.ask() for _ in range(min(batch, n_trials - len(done)))]
        for t in asked:
            define(t, ranges)
        points = [(t.number, decode(ranges, t.params)) for t in asked]
        for t, (_, config), value in zip(asked, points, run(points), strict=True):
            study.tell(t, value)
            done.append((t.number, config, value))
    return done


def run_search(
    argv: Sequence[str],
    ranges: dict[str, dict[str, Any]],
    n_trials: int,
    seeds: Sequence[int],
    out: Path,
    *,
    search_seed: int = 0,
    last: int = 1,
    backend: str = "local",
    workers: int = 1,
    address: str | None = None,
    progress: bool = True,
) -> list[dict[str, Any]]:
    """Search ``n_trials`` configs, training each on ``seeds``; a row per run (trial, seed,
    params, run, num_timesteps, final_error_m, evaluation_errors_m, wall_s, and the trial's
    objective_m over the last ``last`` evaluations), in trial order."""
    if n_trials < 1:
        raise ValueError(f"--trials must be at least 1, got {n_trials}")
    check_not_reporting(seeds, "train.py --search --seeds")
    if backend != "local":
        return _search_tune(argv, ranges, n_trials, seeds, out, search_seed, last, workers, address)
    from tqdm import tqdm

    rows: list[dict[str, Any]] = []
    bar = tqdm(total=n_trials * len(seeds), desc="search", unit="run", disable=not progress)

    def run(points: list[tuple[int, dict[str, Any]]]) -> list[float]:
        units = [u for k, c in points for u in trial_units(argv, k, c, seeds, out)]
        done = iter(run_units(train_unit, units, workers=workers, progress=False))
        values = []
        for k, config in points:
            runs = [next(done) for _ in seeds]
            trial = _rows(k, config, seeds, runs, last)
            rows.extend(trial)
            values.append(trial[0]["objective_m"])
        write_table(rows, out)  # the table so far, should a later trial fail
        bar.update(len(units))
        return values

    with bar:
        search_local(ranges, n_trials, search_seed, run, batch=workers)
    return rows


def _search_trial(config: dict[str, Any]) -> None:
    """A Tune trial of the search: its runs, one after another, reported once at the end."""
    from ray import tune

    ranges, seeds, number = config["ranges"], config["seeds"], config["trial_number"]
    params = decode(ranges, config)
    units = trial_units(config["argv"], number, params, seeds, Path(config["out"]))
    runs = [train_unit(u) for u in units]
    rows = _rows(number, params, seeds, runs, config["last"])
    tune.report(
        {"objective": rows[0]["objective_m"], "trial_number": number, "rows": json.dumps(rows)}
    )


def _search_tune(
    argv: Sequence[str],
    ranges: dict[str, dict[str, Any]],
    n_trials: int,
    seeds: Sequence[int],
    out: Path,
    seed: int,
    last: int,
    workers: int,
    address: str | None,
) -> list[dict[str, Any]]:
    """The search as Tune trials, suggested by ``OptunaSearch`` (``workers`` at a time)."""
    from ray import tune
    from ray.tune.search import ConcurrencyLimiter
    from ray.tune.search.optuna import OptunaSearch

    init_ray(workers, address)
    searcher = OptunaSearch(
        space=functools.partial(define, ranges=ranges),
        metric="objective",
        mode="min",
        sampler=sampler(seed),
    )
    tuner = tune.Tuner(
        tune.with_resources(_search_trial, {"cpu": 1}),
        param_space={
            "argv": list(argv),
            "out": str(out),
            "seeds": list(seeds),
            "ranges": ranges,
            "last": last,
        },
        tune_config=tune.TuneConfig(
            search_alg=ConcurrencyLimiter(searcher, max_concurrent=max(1, workers)),
            num_samples=n_trials,
        ),
        run_config=tune.RunConfig(name="search", storage_path=str(out / "tune"), verbose=0),
    )
    results = tuner.fit()
    results.get_dataframe().to_csv(out / "tune" / "trials.csv", index=False)
    errors = [str(r.error) for r in results if r.error is not None]
    if errors:
        raise RuntimeError(f"{len(errors)} trials failed: {errors}")
    by_number = {r.metrics["trial_number"]: json.loads(r.metrics["rows"]) for r in results}
    return [row for k in sorted(by_number) for row in by_number[k]]


# --------------------------------------------------------------------------------- the best
def best_trial(rows: Sequence[dict[str, Any]]) -> tuple[int, float, list[dict[str, Any]]]:
    """(number, objective, rows) of the trial of lowest objective (first on ties)."""
    trials: dict[int, list[dict[str, Any]]] = {}
    for r in rows:
        trials.setdefault(r["trial"], []).append(r)
    scores = {k: v[0]["objective_m"] for k, v in trials.items()}
    best = min(scores, key=lambda k: (scores[k], k))
    return best, scores[best], trials[best]


def _shown(path: Path) -> Path:
    """``path`` relative to the working directory when it is under it (a command to copy)."""
    try:
        return Path(path).resolve().relative_to(Path.cwd().resolve())
    except ValueError:
        return Path(path)


def write_best(rows: Sequence[dict[str, Any]], out: Path) -> Path:
    """``OUT/best.yml``: the best trial's hyperparameters (as its run trained with them), in
    the hyperparameter YAML's form."""
    from agents.models import dump_yaml
    from push_env import ENV_ID

    number, score, runs = best_trial(rows)
    config = yaml.safe_load((Path(runs[0]["run"]) / "config.yml").read_text())
    seeds = ", ".join(str(r["seed"]) for r in runs)
    header = (
        f"# Best of {len({r['trial'] for r in rows})} search trials: trial {number}, mean final "
        f"error {score:.4f} m over training seeds {seeds}\n"
        f"# at the {_evaluations(runs[0]['last'])} of {runs[0]['num_timesteps']} steps "
        "(evaluation episodes: the training callback's seeds, 10000 on).\n"
        f"# Searched: {', '.join(runs[0]['params'])}.\n"
        "# n_timesteps is the base YAML's. Train with\n"
        f"# python train.py --algo {config['algo']} --hyperparams {_shown(out / 'best.yml')}\n"
    )
    path = out / "best.yml"
    with open(path, "w") as f:
        f.write(header)
        # the table's key is the one train.py reads (SensorlessPush-v0), whatever env the run
        # trained on (SensorlessPushPlanner-v0 for the planner's information)
        dump_yaml({ENV_ID: config["hyperparams"]}, f)
    return path


def plot(rows: Sequence[dict[str, Any]], out: Path) -> Path:
    """``OUT/search.png``: each trial's objective in trial order, and the best so far."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import ticker

    trials: dict[int, list[dict[str, Any]]] = {}
    for r in rows:
        trials.setdefault(r["trial"], []).append(r)
    numbers = sorted(trials)
    scores = [trials[k][0]["objective_m"] for k in numbers]
    best = [min(scores[: i + 1]) for i in range(len(scores))]
    fig, ax = plt.subplots(figsize=(6, 3.5))
    errors = [objective([r], r["last"]) for r in rows]  # each run's own score
    for r, e in zip(rows, errors, strict=True):  # each run, when a trial has several seeds
        ax.plot(r["trial"], e, ".", color="0.7", zorder=1)
    ax.plot(numbers, scores, "o", label="trial (mean over its seeds)", zorder=2)
    ax.step(numbers, best, where="post", color="C3", label="best so far")
    wide = min(errors) > 0 and max(errors) > 10 * min(errors)  # a log axis only when it helps
    ax.set(xlabel="trial", ylabel="final error [m]", yscale="log" if wide else "linear")
    ax.yaxis.set_major_formatter(ticker.ScalarFormatter())
    ax.xaxis.set_major_locator(ticker.MaxNLocator(integer=True))
    title = f"final error at the {_evaluations(rows[0]['last'])}"
    ax.set_title(f"Hyperparameter search: {title}", fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = out / "search.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def summary(rows: Sequence[dict[str, Any]], path: Path) -> str:
    """What the command prints at the end: the best trial and where its YAML is."""
    number, score, runs = best_trial(rows)
    params = ", ".join(f"{k}: {param_text(v)}" for k, v in runs[0]["params"].items())
    return (
        f"best: trial {number}, final error {score:.3f} m at the "
        f"{_evaluations(runs[0]['last'])} ({params}); wrote {path}"
    )


def _evaluations(last: int) -> str:
    """'last evaluation' or 'last K evaluations (their mean)'."""
    return "last evaluation" if last == 1 else f"last {last} evaluations (their mean)"
