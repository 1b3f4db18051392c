"""Produce the shipped calibration data of ``push_env/data`` (a maintainer's script).

The robust planners load, for the named shapes, the fitted disc-model parameters
(``calibration.json``) and the residual tables (``residual_<shape>_<digest>.npz``) shipped in
the package. Nothing writes there at run time (``sensorless-push calibrate --save`` writes to
the user cache); this script is the one producer. A maintainer runs it from a git checkout
after a change to the world or the models, checks the printed held-out errors, runs the test
suite (its pinned planner numbers follow the shipped data), and commits the files::

    python -m calibrate.ship                       # every shape, into the checkout's push_env/data
    python -m calibrate.ship --shapes box --out out/data    # somewhere else (to compare)

Each shape is identified in the nominal world (``WorldParams()``) from 400 random pushes
(seed 0; held-out: 200 of seed 10000) plus the residual grid: about 30 s per shape. The
held-out errors of every model that docs/robust.md renders (``docs/calibration/held_out.json``)
are the same identification's, recorded with the tree that made them by
``python benchmarks/held_out.py``.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import push_env
from calibrate.identify import HELD_OUT_SEED_OFFSET
from calibrate.report import calibration_report, format_report, save_report
from push_env.mechanics.geometry import SHAPES

SHIPPED_SEED = 0  # identification seed of the shipped data
HELD_OUT_FILE = "docs/calibration/held_out.json"  # every model's held-out errors (docs/robust.md)
HELD_OUT_SHAPES = ("box", "triangle", "z_shape")  # the shapes docs/robust.md's table shows


def source_data_dir() -> Path:
    """``push_env/data`` of the source tree this package runs from; ValueError when the
    package is not a git checkout (an installed package is never written to)."""
    package = Path(push_env.__file__).resolve().parent
    if not (package.parent / ".git").exists():
        raise ValueError(f"{package} is not in a git checkout: pass --out explicitly")
    return package / "data"


def ship(shapes: Sequence[str], folder: Path, *, residual: bool = True) -> list[Path]:
    """Identify every shape of ``shapes`` and store it in ``folder``; returns the files."""
    written: list[Path] = []
    for shape in shapes:
        report = calibration_report(shape, seed=SHIPPED_SEED, residual=residual)
        print(format_report(report))
        written += save_report(report, folder)
    return sorted(set(written))


def held_out_doc(shapes: Sequence[str] = HELD_OUT_SHAPES) -> dict[str, Any]:
    """Every model's held-out one-push errors on ``shapes``, from the shipped identification
    (seed :data:`SHIPPED_SEED`, residual grid included): the JSON docs/robust.md renders."""
    doc: dict[str, Any] = {"seed": SHIPPED_SEED, "shapes": {}}
    for shape in shapes:
        report = calibration_report(shape, seed=SHIPPED_SEED, residual=True)
        doc["shapes"][shape] = {
            "train_pushes": len(report.train),
            "held_out_pushes": len(report.test),
            "held_out_seed": report.seed + HELD_OUT_SEED_OFFSET,
            "rows": [{"model": name, **errors} for name, errors in report.rows],
        }
    return doc


def main(argv: Sequence[str] | None = None) -> int:
    """Command line of :func:`ship`."""
    parser = argparse.ArgumentParser(prog="python -m calibrate.ship", description=__doc__)
    parser.add_argument("--shapes", nargs="+", default=list(SHAPES), choices=list(SHAPES))
    parser.add_argument("--out", type=Path, default=None, help="folder (default: push_env/data)")
    args = parser.parse_args(argv)
    try:
        folder = args.out if args.out is not None else source_data_dir()
    except ValueError as exc:
        print(f"calibrate.ship: error: {exc}", file=sys.stderr)
        return 2
    for path in ship(args.shapes, folder):
        print(f"  wrote {path}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
