"""One training run as a unit of work: its ``train.py`` argument list, the run in a process of
its own, and the table of finished runs. Shared by the trials (:mod:`experiments.trials`) and
the hyperparameter search (:mod:`experiments.search`)."""

from __future__ import annotations

import csv
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

__all__ = [
    "RUN_KEYS",
    "evaluation_errors",
    "init_ray",
    "seed_argv",
    "train_unit",
    "trial_argv",
    "write_table",
]

_TRAIN = "import sys; from agents.training import main; sys.exit(main(sys.argv[1:]))"


def trial_argv(
    argv: Sequence[str],
    seed: int,
    out: Path,
    params: dict[str, str] | None = None,
    name: str | None = None,
) -> list[str]:
    """``argv`` (train.py options, without ``--seed``/``--out``) for one trial's run folder
    ``out/name`` (default ``<key>=<value>_seed<S>``), with ``params`` added to ``-params``."""
    params = params or {}
    name = name or "_".join([*(f"{k}={v}" for k, v in params.items()), f"seed{seed}"])
    items = [f"{k}:{v}" for k, v in params.items()]
    argv = list(argv)
    if items:
        at = next((i for i, a in enumerate(argv) if a in ("-params", "--set")), None)
        if at is None:
            argv += ["-params", *items]
        else:
            given = {a.partition(":")[0] for a in argv[at + 1 :] if not a.startswith("-")}
            if given & set(params):
                raise ValueError(
                    f"-params and --grid/--search both set {sorted(given & set(params))}"
                )
            argv[at + 1 : at + 1] = items
    return [*argv, "--seed", str(seed), "--out", str(out / name)]


def seed_argv(argv: Sequence[str], seed: int, out: Path) -> list[str]:
    """:func:`trial_argv` without a grid."""
    return trial_argv(argv, seed, out)


def evaluation_errors(run: Path) -> list[float]:
    """The learned policy's mean final error [m] at each of the run's evaluations, in the order
    of its timesteps (empty: none)."""
    path = run / "evaluations.csv"
    if not path.exists():
        return []
    by_step: dict[int, list[float]] = {}
    for r in csv.DictReader(path.open()):
        if r["policy"] == "learned":
            by_step.setdefault(int(r["timesteps"]), []).append(float(r["final_error_m"]))
    return [sum(v) / len(v) for _, v in sorted(by_step.items())]


def train_unit(argv: tuple[str, ...]) -> dict[str, Any]:
    """One training run (a sweep unit) in a process of its own, as ``python train.py ARGV``
    (training owns its process's Ctrl-C handler, which a Tune trial's thread cannot set): its
    folder, the steps it trained, its final error and the process's wall time [s]."""
    import subprocess

    import yaml

    argv = list(argv)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", _TRAIN, *argv], check=True)
    wall = time.perf_counter() - t0
    run = Path(argv[argv.index("--out") + 1])
    cfg = yaml.safe_load((run / "config.yml").read_text())
    steps = int(cfg["training"]["num_timesteps"])
    errs = evaluation_errors(run)
    return {
        "run": str(run),
        "num_timesteps": steps,
        "final_error_m": errs[-1] if errs else float("nan"),
        "evaluation_errors_m": errs,
        "wall_s": round(wall, 1),
    }


RUN_KEYS = ("run", "num_timesteps", "final_error_m", "wall_s")


def write_table(rows: Sequence[dict[str, Any]], out: Path) -> None:
    """``out/trials.json`` (the rows) and ``out/trials.csv`` (a column per parameter, lists
    and mappings as JSON)."""
    from experiments.provenance import SIDECAR, provenance

    (out / "trials.json").write_text(json.dumps(list(rows), indent=1) + "\n")
    (out / SIDECAR).write_text(json.dumps(provenance(), indent=1) + "\n")
    keys = list(dict.fromkeys(k for r in rows for k in r["params"]))
    head = [k for k in ("trial", "seed") if any(k in r for r in rows)]

    def cell(v: Any) -> Any:
        return json.dumps(v) if isinstance(v, dict | list) else v

    with open(out / "trials.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow([*head, *keys, *RUN_KEYS])
        for r in rows:
            params = [cell(r["params"].get(k)) for k in keys]
            w.writerow([*(r[k] for k in head), *params, *(r[k] for k in RUN_KEYS)])


def init_ray(workers: int, address: str | None) -> None:
    """A local Ray of ``workers`` CPUs, or the cluster at ``address`` (unless Ray is up)."""
    import ray

    if ray.is_initialized():
        return
    if address is not None:
        ray.init(address=address, log_to_driver=False)
    else:
        ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
