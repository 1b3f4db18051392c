"""Training seeds as trials: ``python -m experiments.trials --algo dqn --seeds 0,1,2``
(``--backend ray`` for Ray Tune trials).

Each seed is one ordinary ``train.py`` run (its folder ``OUT/seed<S>`` has the config, args,
command, TensorBoard log, evaluations and model, as a single run's), with every other option
passed through. ``--backend local`` runs the seeds as units of :mod:`experiments.sweep`
(``--workers`` processes; 1: one after another here); ``--backend ray`` runs them as Ray Tune
trials (one CPU each, on a local Ray of ``--workers`` CPUs or the cluster at ``--address``)
and saves Tune's trial table as ``OUT/trials.csv``. ``OUT/trials.json`` lists the runs either way.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from experiments.sweep import BACKENDS, RAY_EXTRA, ray_installed, run_units


def seed_argv(argv: Sequence[str], seed: int, out: Path) -> list[str]:
    """``argv`` (train.py options, without ``--seed``/``--out``) for one seed's run folder."""
    return [*argv, "--seed", str(seed), "--out", str(out / f"seed{seed}")]


_TRAIN = "import sys; from agents.training import main; sys.exit(main(sys.argv[1:]))"


def train_unit(argv: tuple[str, ...]) -> dict[str, Any]:
    """One training run (a sweep unit) in a process of its own, as ``python train.py ARGV``
    (training owns its process's Ctrl-C handler, which a Tune trial's thread cannot set): its
    folder and the steps it trained."""
    import subprocess

    import yaml

    argv = list(argv)
    subprocess.run([sys.executable, "-c", _TRAIN, *argv], check=True)
    run = Path(argv[argv.index("--out") + 1])
    cfg = yaml.safe_load((run / "config.yml").read_text())
    return {"run": str(run), "num_timesteps": int(cfg["training"]["num_timesteps"])}


def _trial(config: dict[str, Any]) -> None:
    """A Tune trial: one seed's run, reported once at the end."""
    from ray import tune

    argv = seed_argv(config["argv"], config["seed"], Path(config["out"]))
    tune.report({"seed": config["seed"], **train_unit(tuple(argv))})


def run_seeds(
    argv: Sequence[str],
    seeds: Sequence[int],
    out: str | Path,
    *,
    backend: str = "local",
    workers: int = 1,
    address: str | None = None,
) -> list[dict[str, Any]]:
    """Train one run per seed into ``out/seed<S>``; a row (seed, run, num_timesteps) per seed."""
    out = Path(out).resolve()  # Tune runs each trial in a folder of its own
    out.mkdir(parents=True, exist_ok=True)
    if backend == "local":
        units = [tuple(seed_argv(argv, s, out)) for s in seeds]
        rows = run_units(train_unit, units, workers=workers, desc="seeds")
        rows = [{"seed": s, **r} for s, r in zip(seeds, rows, strict=True)]
    else:
        import ray
        from ray import tune

        if not ray.is_initialized():
            if address is not None:
                ray.init(address=address, log_to_driver=False)
            else:
                ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
        tuner = tune.Tuner(
            tune.with_resources(_trial, {"cpu": 1}),
            param_space={
                "seed": tune.grid_search(list(seeds)),
                "argv": list(argv),
                "out": str(out),
            },
            run_config=tune.RunConfig(name="seeds", storage_path=str(out / "tune"), verbose=0),
        )
        grid = tuner.fit()
        table = grid.get_dataframe()
        table.to_csv(out / "trials.csv", index=False)
        errors = [str(r.error) for r in grid if r.error is not None]
        if errors:
            raise RuntimeError(f"{len(errors)} trials failed: {errors}")
        rows = sorted(
            ({k: r.metrics[k] for k in ("seed", "run", "num_timesteps")} for r in grid),
            key=lambda r: r["seed"],
        )
    (out / "trials.json").write_text(json.dumps(rows, indent=1) + "\n")
    return rows


def split_argv(argv: Sequence[str]) -> tuple[argparse.Namespace, list[str]]:
    """The trial options (``--seeds --backend --workers --address --out``) and the rest."""
    p = argparse.ArgumentParser(prog="experiments.trials", add_help=False, allow_abbrev=False)
    p.add_argument("--seeds", required=True, help="comma list of training seeds, e.g. 0,1,2")
    p.add_argument("--backend", choices=BACKENDS, default="local")
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--address", default=None)
    p.add_argument("--out", default=None)
    p.add_argument("--algo", default="ppo")
    args, rest = p.parse_known_args(list(argv))
    if "--seed" in rest:
        p.error("--seeds replaces --seed")
    return args, ["--algo", args.algo, *rest]


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m experiments.trials ... --seeds 0,1,2``: exit 2 with one line when Ray is
    asked for and missing."""
    args, rest = split_argv(sys.argv[1:] if argv is None else argv)
    if args.backend == "ray" and not ray_installed():
        what = "python -m experiments.trials --backend ray"
        print(f'{what} needs the {RAY_EXTRA} extra: pip install -e ".[ray]"', file=sys.stderr)
        return 2
    seeds = [int(s) for s in args.seeds.split(",") if s.strip()]
    out = args.out or f"runs/{args.algo}_seeds"
    rows = run_seeds(
        rest, seeds, out, backend=args.backend, workers=args.workers, address=args.address
    )
    for r in rows:
        print(f"seed {r['seed']}: {r['num_timesteps']} steps, {r['run']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
