"""Ship a trained run as a pretrained agent: ``agents/pretrained/<stem>.zip`` + ``<stem>.yml``.

    python -m agents.ship RUN_DIR --name learned [--model best_model.zip]
    python -m agents.ship TRIALS_DIR --seeds --name robust+residual [--model model.zip]

The ``.yml`` is the run's ``config.yml`` plus the command line(s) that trained it and the
learning curve (``evaluations.csv``), so the shipped model says how it was made.

With ``--seeds``, ``TRIALS_DIR`` holds one run per training seed (``seed<S>/``, as
``train.py --seeds`` writes them): every seed's model ships as ``<stem>_seed<S>.zip`` (the
arena pools them, :func:`agents.pretrained.training_runs`) and ``<stem>.zip`` is the **median**
seed by its evaluation score (the mean final error of the periodic evaluation that saved its
``best_model.zip``, the weights that evaluation saw; the lower middle of an even count), not the
best. The ``.yml`` records every seed's score and compute (training pushes,
wall time) under ``seeds``, and their sums under ``compute``.

    python -m agents.ship RUN_OR_TRIALS_DIR [--seeds] --logs studies/NAME

copies a run's (or every seed's) logs without the models or checkpoints: ``config.yml``,
``args.yml``, ``command.txt``, the evaluations and the ``best_model.yml``; with ``--seeds`` also
``trials.json`` / ``trials.csv``: what is committed of runs still in training.
"""

from __future__ import annotations

import argparse
import csv
import shutil
import sys
from pathlib import Path
from typing import Any

import yaml

from agents.models import dump_yaml
from agents.pretrained import AGENTS, PRETRAINED_DIR, write_manifest
from agents.runs import BEST_META


def ship(
    run: str | Path, name: str, model: str = "best_model.zip", folder: Path | None = None
) -> Path:
    """Copy ``run/model`` to the pretrained folder under agent ``name`` (its SHA-256 manifest
    rewritten); returns the zip."""
    run = Path(run)
    stem = _stem(name)
    cfg = shipped_config(run, model)
    dst = (folder or PRETRAINED_DIR) / f"{stem}.zip"
    for old in dst.parent.glob(f"{stem}_seed*.zip"):  # a multi-seed agent shipped before
        old.unlink()
    shutil.copyfile(run / model, dst)
    _write(dst, name, model, cfg)
    write_manifest(dst.parent)
    return dst


def ship_seeds(
    trials: str | Path, name: str, model: str = "best_model.zip", folder: Path | None = None
) -> Path:
    """Ship the median training seed of the runs ``trials/seed<S>/`` under agent ``name``, and
    every seed's model beside it (the SHA-256 manifest rewritten); returns the median's zip."""
    trials = Path(trials)
    stem = _stem(name)
    runs = sorted(trials.glob("seed*/config.yml"), key=lambda p: int(p.parent.name[4:]))
    if not runs:
        raise FileNotFoundError(f"no seed<S>/ runs in {trials}")
    configs = [shipped_config(p.parent, model) for p in runs]
    seeds = [seed_summary(p.parent, c, model, stem) for p, c in zip(runs, configs, strict=True)]
    order = sorted(range(len(seeds)), key=lambda i: (seeds[i]["score_final_error_m"], i))
    median = order[(len(order) - 1) // 2]
    folder = folder or PRETRAINED_DIR
    for old in folder.glob(f"{stem}_seed*.zip"):
        old.unlink()
    for p, s in zip(runs, seeds, strict=True):
        shutil.copyfile(p.parent / model, folder / s["model"])
    cfg = configs[median]
    cfg["median_seed"] = seeds[median]["seed"]
    cfg["seeds"] = seeds
    cfg["compute"] = {
        "training_pushes": sum(s["training_pushes"] for s in seeds),
        "wall_s": round(sum(s["wall_s"] for s in seeds), 1),
    }
    dst = folder / f"{stem}.zip"
    shutil.copyfile(runs[median].parent / model, dst)
    _write(dst, name, model, cfg, note=f"the median of {len(seeds)} training seeds")
    write_manifest(folder)
    return dst


LOG_FILES = ("config.yml", "args.yml", "command.txt", "evaluations.csv",
             "evaluations_discarded.csv", "best_model.yml")  # fmt: skip


def copy_logs(run: str | Path, dst: str | Path, seeds: bool = False) -> list[Path]:
    """Copy the logs of ``run`` (with ``seeds``: of its trials table and every ``seed<S>/``) to
    ``dst``; returns the files written."""
    run, dst = Path(run), Path(dst)
    pairs = [(run / f, dst / f) for f in ("trials.json", "trials.csv")] if seeds else []
    folders = sorted(run.glob("seed*/")) if seeds else [run]
    if not any((f / "config.yml").exists() for f in folders):
        raise FileNotFoundError(f"no run in {run}" + (" (seed<S>/)" if seeds else ""))
    for f in folders:
        out = dst / f.name if seeds else dst
        pairs += [(f / name, out / name) for name in LOG_FILES]
    written = []
    for src, target in pairs:
        if src.exists():
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(src, target)
            written.append(target)
    return written


def _stem(name: str) -> str:
    if name not in AGENTS:
        raise ValueError(f"name must be one of {sorted(AGENTS)}, got {name!r}")
    return AGENTS[name][0]


def seed_summary(run: Path, cfg: dict[str, Any], model: str, stem: str) -> dict[str, Any]:
    """One seed's line of a multi-seed agent: its score and compute."""
    score = _score(cfg, model)
    if score is None:
        raise ValueError(
            f"{run}: no evaluation of {model} to rank the seed by (only best_model.zip is "
            "evaluated as saved)"
        )
    training = cfg.get("training", {})
    return {
        "seed": int(cfg["seed"]),
        "model": f"{stem}_seed{cfg['seed']}.zip",
        "score_final_error_m": round(score, 5),
        "score_timesteps": cfg.get("shipped_timesteps"),
        "training_pushes": int(training.get("num_timesteps", 0)),
        "wall_s": float(training.get("wall_s", 0.0)),
        "sessions": len(training.get("sessions", [])),
    }


def _score(cfg: dict[str, Any], model: str) -> float | None:
    """The shipped model's evaluation score: mean final error over the tasks of the evaluation
    at ``shipped_timesteps`` (None: none)."""
    at = cfg.get("shipped_timesteps")
    errs = [
        e["final_error_m"]
        for e in cfg["evaluations"]
        if e["policy"] == "learned" and e["timesteps"] == at
    ]
    return sum(errs) / len(errs) if errs else None


def shipped_config(run: Path, model: str = "best_model.zip") -> dict[str, Any]:
    """The ``.yml`` of ``run/model`` shipped: the run's config, command, learning curve and
    the timesteps of the evaluation the model comes from (``shipped_timesteps``)."""
    src = run / model
    if not src.exists():
        raise FileNotFoundError(src)
    cfg: dict[str, Any] = yaml.safe_load((run / "config.yml").read_text())
    commands = (run / "command.txt").read_text().strip().splitlines()
    cfg["command"] = " && ".join(_relative(c) for c in commands)
    cfg["shipped_model"] = model
    curve = []
    if (run / "evaluations.csv").exists():
        with open(run / "evaluations.csv") as f:
            for r in csv.DictReader(f):
                curve.append(
                    {
                        "timesteps": int(r["timesteps"]),
                        "wall_s": float(r["wall_s"]),
                        "task": r["task"],
                        "policy": r["policy"],
                        "final_error_m": float(r["final_error_m"]),
                        "mean_lateral_error_m": float(r["mean_lateral_error_m"]),
                        "pushes": float(r["pushes"]),
                    }
                )
    cfg["evaluations"] = curve
    by_step: dict[int, list[float]] = {}
    for e in curve:
        if e["policy"] == "learned":
            by_step.setdefault(e["timesteps"], []).append(e["final_error_m"])
    meta = run / BEST_META
    if model == "best_model.zip" and meta.exists():  # written by the evaluation that saved it
        cfg["shipped_timesteps"] = int(yaml.safe_load(meta.read_text())["timesteps"])
    elif model == "best_model.zip" and by_step:  # older runs: the lowest mean final error
        cfg["shipped_timesteps"] = min(by_step, key=lambda t: sum(by_step[t]) / len(by_step[t]))
    # model.zip has no score: SB3 calls the evaluation at a step before the update that
    # follows it, so even the last evaluation saw other weights than the saved ones
    return cfg


def _write(dst: Path, name: str, model: str, cfg: dict[str, Any], note: str = "") -> None:
    with open(dst.with_suffix(".yml"), "w") as f:
        what = f"{note} ({model} of train.py runs)" if note else f"{model} of a train.py run"
        f.write(f"# Shipped agent {name!r}: {what}; see 'command'.\n")
        dump_yaml(cfg, f)


def _relative(command: str) -> str:
    """The command with the interpreter path shortened to ``python``."""
    head, _, rest = command.partition(" ")
    return f"python {rest}" if head.endswith(("python", "python3")) or "python" in head else command


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m agents.ship", description=__doc__)
    p.add_argument("run")
    p.add_argument("--name", choices=sorted(AGENTS), help="the agent to ship it as")
    p.add_argument("--logs", default=None, metavar="DIR", help="copy the logs there instead")
    p.add_argument("--model", default="best_model.zip")
    p.add_argument(
        "--seeds",
        action="store_true",
        help="RUN is a folder of seed<S>/ runs: ship the median seed and every seed beside it",
    )
    args = p.parse_args(argv)
    if (args.name is None) == (args.logs is None):
        p.error("give --name (ship) or --logs (copy the logs)")
    try:
        if args.logs:
            for path in copy_logs(args.run, args.logs, args.seeds):
                print(path)
            return 0
        dst = (ship_seeds if args.seeds else ship)(args.run, args.name, args.model)
    except (ValueError, FileNotFoundError) as exc:
        print(f"agents.ship: error: {exc}", file=sys.stderr)
        return 2
    print(dst)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
