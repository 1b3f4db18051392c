"""The model world's one-push error against pymunk, per shape, as a JSON record.

For each shipped shape, ``PUSHES`` held-out pushes from rest
(:func:`calibrate.world_models.one_push_errors` with seed ``SEED``: contacts uniform on the
reachable perimeter, strokes uniform in 1 mm to a step, directions off the normal by 2 deg and
contacts by 1 cm, std) are made by the model world's push model (nominal world, no noise) and
by pymunk; the record holds the quantiles of the position and orientation errors and the noise
std per full step they imply. It also refits that std for the default task on the pushes that
``push_env.model_world.MODEL_ERROR_STD`` was sized on (seed ``NOISE_SEED``), so the rendered page
can say whether the constant is still what the model measures.

    PYTHONPATH=. OMP_NUM_THREADS=1 SENSORLESS_PUSH_CACHE=off python benchmarks/model_fidelity.py \\
        --out docs/results/transfer_model/one_push.json

Prints the table; ``--out`` writes the record, stamped with the tree's provenance (commit the
code first: a record from a dirty tree says so).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

import numpy as np
from record import write_record

from calibrate.world_models import model_error_std, one_push_errors
from push_env.tasks import Task

SHAPES = ("box", "triangle", "z_shape")
PUSHES = 400  # held-out pushes per shape
SEED = 7  # seed of the held-out pushes (not the noise's sizing sample)
NOISE_SEED = 1  # the sample MODEL_ERROR_STD was sized on (push_env/model_world.py)
QUANTILES = {"p50": 50.0, "p90": 90.0, "max": 100.0}


def shape_errors(shape: str, pushes: int = PUSHES, seed: int = SEED) -> dict[str, Any]:
    """Quantiles of the one-push position error [m] (norm) and orientation error [rad] (abs)
    of ``shape``, and the noise std per full step [m, m, rad] they fit."""
    task = Task.make(shape=shape)
    err, length = one_push_errors(task, pushes, seed)
    position = np.hypot(err[:, 0], err[:, 1])
    angle = np.abs(err[:, 2])
    scale = length / task.step_size
    std = np.sqrt((err**2).sum(axis=0) / (scale**2).sum())
    return {
        "shape": shape,
        "pushes": pushes,
        "seed": seed,
        "position_m": {k: float(np.percentile(position, q)) for k, q in QUANTILES.items()},
        "orientation_rad": {k: float(np.percentile(angle, q)) for k, q in QUANTILES.items()},
        "noise_std": [float(x) for x in std],
    }


def measure(pushes: int = PUSHES, seed: int = SEED) -> dict[str, Any]:
    """The record: every shape's errors and the default task's noise refit."""
    t0 = time.perf_counter()
    shapes = [shape_errors(s, pushes, seed) for s in SHAPES]
    refit = model_error_std(Task.make(), pushes, NOISE_SEED)
    return {
        "pushes": pushes,
        "seed": seed,
        "shapes": shapes,
        "noise_refit": {"seed": NOISE_SEED, "pushes": pushes, "std": [float(x) for x in refit]},
        "wall_s": round(time.perf_counter() - t0, 1),
    }


def main(argv: list[str] | None = None) -> int:
    """Measure, print the table, write the record with ``--out``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pushes", type=int, default=PUSHES, help="held-out pushes per shape")
    parser.add_argument("--seed", type=int, default=SEED, help="seed of the held-out pushes")
    parser.add_argument("--out", type=Path, default=None, help="JSON record to write")
    args = parser.parse_args(argv)
    doc = measure(args.pushes, args.seed)
    for s in doc["shapes"]:
        p, o = s["position_m"], s["orientation_rad"]
        print(
            f"{s['shape']:9s} position p50/p90/max [mm] "
            + " / ".join(f"{1e3 * p[k]:.2f}" for k in QUANTILES)
            + "   orientation [deg] "
            + " / ".join(f"{np.degrees(o[k]):.3f}" for k in QUANTILES)
        )
    print(f"noise std refit on seed {NOISE_SEED} [m, m, rad]: {doc['noise_refit']['std']}")
    if args.out is not None:
        write_record(doc, args.out, "model_fidelity.py", argv)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
