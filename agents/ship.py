"""Ship a trained run as a pretrained agent: ``agents/pretrained/<stem>.zip`` + ``<stem>.yml``.

    python -m agents.ship RUN_DIR --name learned [--model best_model.zip]

The ``.yml`` is the run's ``config.yml`` plus the command line(s) that trained it and the
learning curve (``evaluations.csv``), so the shipped model says how it was made.
"""

from __future__ import annotations

import argparse
import csv
import shutil
from pathlib import Path
from typing import Any

import yaml

from agents.models import dump_yaml
from agents.pretrained import AGENTS, PRETRAINED_DIR


def ship(run: str | Path, name: str, model: str = "best_model.zip") -> Path:
    """Copy ``run/model`` to the pretrained folder under agent ``name``; returns the zip."""
    run = Path(run)
    if name not in AGENTS:
        raise ValueError(f"name must be one of {sorted(AGENTS)}, got {name!r}")
    stem = AGENTS[name][0]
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
    if model == "best_model.zip":  # the evaluation that saved it: lowest mean final error
        by_step: dict[int, list[float]] = {}
        for e in curve:
            if e["policy"] == "learned":
                by_step.setdefault(e["timesteps"], []).append(e["final_error_m"])
        if by_step:
            cfg["shipped_timesteps"] = min(by_step, key=lambda t: sum(by_step[t]) / len(by_step[t]))
    dst = PRETRAINED_DIR / f"{stem}.zip"
    shutil.copyfile(src, dst)
    with open(dst.with_suffix(".yml"), "w") as f:
        f.write(f"# Shipped agent {name!r}: {model} of a train.py run; see 'command'.\n")
        dump_yaml(cfg, f)
    return dst


def _relative(command: str) -> str:
    """The command with the interpreter path shortened to ``python``."""
    head, _, rest = command.partition(" ")
    return f"python {rest}" if head.endswith(("python", "python3")) or "python" in head else command


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m agents.ship", description=__doc__)
    p.add_argument("run")
    p.add_argument("--name", required=True, choices=sorted(AGENTS))
    p.add_argument("--model", default="best_model.zip")
    args = p.parse_args(argv)
    print(ship(args.run, args.name, args.model))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
