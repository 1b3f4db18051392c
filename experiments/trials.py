"""Training seeds and hyperparameter grids as trials:
``python -m experiments.trials --algo dqn --seeds 0,1,2 [--grid learning_rate=1e-4,5e-4]``
(``--backend ray`` for Ray Tune trials).

Each trial is one ordinary ``train.py`` run (its folder ``OUT/seed<S>``, or
``OUT/<key>=<value>_seed<S>`` with a grid, has the config, args, command, TensorBoard log,
evaluations and model, as a single run's), with every other option passed through; a grid
point's values go to training as ``-params key:value``. ``--backend local`` runs the trials as
units of :mod:`experiments.sweep` (``--workers`` processes; 1: one after another);
``--backend ray`` runs them as Ray Tune trials (one CPU each, on a local Ray of ``--workers``
CPUs or the cluster at ``--address``) and saves Tune's trial table as ``OUT/trials.csv``.
``OUT/trials.json`` and ``OUT/trials.csv`` list the trials either way: seed, grid values, run
folder, steps, wall time, and the learned policy's mean final error at the last evaluation
(Tune's own trial table goes to ``OUT/tune/trials.csv``).

``--search [FILE] --trials N [--search-seed S]`` searches ranges instead of a grid (Optuna's
TPE sampler, through Tune's ``OptunaSearch`` on Ray): see :mod:`experiments.search`.
"""

from __future__ import annotations

import argparse
import itertools
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from experiments.sweep import BACKENDS, RAY_EXTRA, ray_installed, run_units
from experiments.training_runs import (
    RUN_KEYS,
    evaluation_errors,
    init_ray,
    seed_argv,
    train_unit,
    trial_argv,
    write_table,
)
from push_env.seeds import check_not_reporting

__all__ = [
    "RUN_KEYS",
    "add_trial_options",
    "evaluation_errors",
    "init_ray",
    "main",
    "run_seeds",
    "seed_argv",
    "split_argv",
    "train_unit",
    "trial_argv",
    "write_table",
]


def _trial(config: dict[str, Any]) -> None:
    """A Tune trial: one run, reported once at the end."""
    from ray import tune

    point = config["trial"]
    argv = trial_argv(config["argv"], point["seed"], Path(config["out"]), point["params"])
    tune.report({"seed": point["seed"], **point["params"], **train_unit(tuple(argv))})


def run_seeds(
    argv: Sequence[str],
    seeds: Sequence[int],
    out: str | Path,
    *,
    grid: dict[str, list[str]] | None = None,
    backend: str = "local",
    workers: int = 1,
    address: str | None = None,
) -> list[dict[str, Any]]:
    """Train one run per seed and grid point into ``out``; a row per trial (seed, the grid
    values under ``params``, run, num_timesteps, final_error_m), seeds within grid points."""
    out = Path(out).resolve()  # Tune runs each trial in a folder of its own
    out.mkdir(parents=True, exist_ok=True)
    keys = list(grid or {})
    points = [dict(zip(keys, vs, strict=True)) for vs in itertools.product(*(grid or {}).values())]
    trials = [{"seed": s, "params": p} for p in points for s in seeds]
    if backend == "local":
        units = [tuple(trial_argv(argv, t["seed"], out, t["params"])) for t in trials]
        done = run_units(train_unit, units, workers=workers, desc="trials")
        rows = [{**t, **r} for t, r in zip(trials, done, strict=True)]
    else:
        rows = _tune(argv, trials, out, workers, address)
    write_table(rows, out)
    return rows


def _tune(
    argv: Sequence[str],
    trials: list[dict[str, Any]],
    out: Path,
    workers: int,
    address: str | None,
) -> list[dict[str, Any]]:
    """The trials as a Tune grid; Tune's trial table goes to ``out/tune/trials.csv``."""
    from ray import tune

    init_ray(workers, address)
    tuner = tune.Tuner(
        tune.with_resources(_trial, {"cpu": 1}),
        param_space={"trial": tune.grid_search(trials), "argv": list(argv), "out": str(out)},
        run_config=tune.RunConfig(name="trials", storage_path=str(out / "tune"), verbose=0),
    )
    results = tuner.fit()
    results.get_dataframe().to_csv(out / "tune" / "trials.csv", index=False)
    errors = [str(r.error) for r in results if r.error is not None]
    if errors:
        raise RuntimeError(f"{len(errors)} trials failed: {errors}")
    by_run = {r.metrics["run"]: r.metrics for r in results}
    rows = []
    for t in trials:
        m = by_run[trial_argv(argv, t["seed"], out, t["params"])[-1]]
        rows.append({**t, **{k: m[k] for k in RUN_KEYS}})
    return rows


def add_trial_options(p: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """Add the options that make several runs trials (``--seeds --grid --search --trials
    --search-seed --search-last --backend --workers --address``) to ``p``: the parser of
    :func:`split_argv`, or a group of train.py's ``--help``."""
    p.add_argument(
        "--seeds", default=None, help="comma list of training seeds, e.g. 0,1,2: one run each"
    )
    p.add_argument(
        "--grid",
        action="append",
        default=[],
        metavar="KEY=V1,V2",
        help="a hyperparameter grid (repeatable): one run per grid point and seed",
    )
    p.add_argument(
        "--search",
        nargs="?",
        const="",
        default=None,
        metavar="FILE",
        help="search the ranges of FILE (default agents/hyperparams/search/ALGO.yml)",
    )
    p.add_argument("--trials", type=int, default=10, help="configs a search tries")
    p.add_argument("--search-seed", type=int, default=0, help="seed of the search's sampler")
    p.add_argument(
        "--search-last",
        type=int,
        default=1,
        metavar="K",
        help="a trial's objective: the mean final error over each run's last K evaluations "
        "(default 1: the last; more steadies the score of an agent whose evaluations swing)",
    )
    p.add_argument(
        "--backend",
        choices=BACKENDS,
        default="local",
        help="local: worker processes; ray: Ray Tune trials",
    )
    p.add_argument("--workers", type=int, default=1, help="trials at once (processes or CPUs)")
    p.add_argument("--address", default=None, help="a Ray cluster (with --backend ray)")


def split_argv(argv: Sequence[str]) -> tuple[argparse.Namespace, list[str]]:
    """The trial options (:func:`add_trial_options`, ``--out`` and ``--algo``) and the rest
    (train.py's)."""
    p = argparse.ArgumentParser(prog="experiments.trials", add_help=False, allow_abbrev=False)
    add_trial_options(p)
    p.add_argument("--out", default=None)
    p.add_argument("--algo", default="ppo")  # fmt: skip
    args, rest = p.parse_known_args(list(argv))
    if "--seed" in rest:
        p.error("--seeds replaces --seed")
    for g in args.grid:
        if "=" not in g or not g.partition("=")[2]:
            p.error(f"--grid wants KEY=V1,V2,..., got {g!r}")
    if args.search is None:
        if args.seeds is None:
            p.error("the following arguments are required: --seeds")
    else:
        if args.grid:
            p.error("--search and --grid are alternatives")
        if args.trials < 1:
            p.error(f"--trials must be at least 1, got {args.trials}")
        if args.search_last < 1:
            p.error(f"--search-last must be at least 1, got {args.search_last}")
        args.seeds = args.seeds or "0"
    return args, ["--algo", args.algo, *rest]


def _load_search(args: argparse.Namespace, rest: list[str], out: Path) -> dict[str, Any]:
    """The checked ranges of ``--search``; a ValueError names what is wrong, the ranges or a
    training that would end without an evaluation (a trial's result)."""
    from agents.models import load_hyperparams
    from agents.training import build_parser, parse_set
    from experiments import search_ranges

    train, _ = build_parser().parse_known_args(rest)
    path = Path(args.search) if args.search else search_ranges.default_file(args.algo)
    ranges = search_ranges.load_ranges(path)
    search_ranges.check_keys(ranges, args.algo, train.hyperparams)
    trial_argv(rest, 0, out, {k: "" for k in ranges})  # a key also in -params: an error now
    if "reward_final" in ranges and train.reward_final is not None:
        raise ValueError("--reward-final and the searched reward_final both set the reward")
    hp = {**load_hyperparams(args.algo, path=train.hyperparams), **parse_set(train.set)}
    steps = train.timesteps or int(hp["n_timesteps"])
    if train.eval_episodes <= 0 or not 0 < train.eval_freq <= steps:
        raise ValueError(
            "a search needs an evaluation: --eval-episodes > 0 and 0 < --eval-freq <= "
            f"--timesteps, got {train.eval_episodes}, {train.eval_freq} and {steps}"
        )
    made = steps // train.eval_freq
    if made < args.search_last:
        raise ValueError(
            f"--search-last {args.search_last} needs as many evaluations, but --timesteps "
            f"{steps} with --eval-freq {train.eval_freq} makes {made}"
        )
    return ranges


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m experiments.trials ... --seeds 0,1,2`` (or ``--search``): exit 2 with one
    line when Ray is asked for and missing, or a search's range file is wrong."""
    args, rest = split_argv(sys.argv[1:] if argv is None else argv)
    if args.backend == "ray" and not ray_installed():
        what = "python -m experiments.trials --backend ray"
        print(f'{what} needs the {RAY_EXTRA} extra: pip install -e ".[ray]"', file=sys.stderr)
        return 2
    seeds = [int(s) for s in args.seeds.split(",") if s.strip()]
    try:
        check_not_reporting(seeds, "train.py --seeds")
    except ValueError as exc:
        print(f"train.py: error: {exc}", file=sys.stderr)
        return 2
    out = Path(args.out or f"runs/{args.algo}_{'search' if args.search is not None else 'trials'}")
    if args.search is not None:
        return _main_search(args, rest, seeds, out.resolve())
    grid = {k: v.split(",") for k, _, v in (g.partition("=") for g in args.grid)}
    rows = run_seeds(
        rest,
        seeds,
        out,
        grid=grid,
        backend=args.backend,
        workers=args.workers,
        address=args.address,
    )
    for r in rows:
        grid_s = "".join(f"{k}={v}, " for k, v in r["params"].items())
        print(
            f"{grid_s}seed {r['seed']}: {r['num_timesteps']} steps, final error "
            f"{r['final_error_m']:.3f} m, {r['run']}"
        )
    return 0


def _main_search(args: argparse.Namespace, rest: list[str], seeds: list[int], out: Path) -> int:
    """``--search``: the trials, the table, the best config printed and in ``OUT/best.yml``."""
    from experiments import search

    try:
        ranges = _load_search(args, rest, out)
    except ValueError as exc:
        print(f"experiments.trials: error: {exc}", file=sys.stderr)
        return 2
    out.mkdir(parents=True, exist_ok=True)
    rows = search.run_search(
        rest,
        ranges,
        args.trials,
        seeds,
        out,
        search_seed=args.search_seed,
        last=args.search_last,
        backend=args.backend,
        workers=args.workers,
        address=args.address,
        progress="--no-progress" not in rest,
    )
    write_table(rows, out)
    for r in rows:
        params = ", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}"
                           for k, v in r["params"].items())  # fmt: skip
        print(
            f"trial {r['trial']} ({params}), seed {r['seed']}: final error "
            f"{r['final_error_m']:.3f} m, {r['wall_s']:.0f} s, {r['run']}"
        )
    print(search.summary(rows, search.write_best(rows, out)))
    print(f"plot: {search.plot(rows, out)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
