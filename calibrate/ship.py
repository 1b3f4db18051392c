"""Produce the shipped calibration data of ``push_env/data`` (a maintainer's script).

The robust planners load, for the named shapes, the fitted disc-model parameters
(``calibration.json``) and the residual tables (``residual_<shape>_<digest>.npz``) shipped in
the package. Nothing writes there at run time (``sensorless-push calibrate --save`` writes to
the user cache); this script is the one producer. A maintainer runs it from a git checkout
after a change to the world or the models, checks the printed held-out errors, runs the test
suite (its pinned planner numbers follow the shipped data), and commits the files::

    python -m calibrate.ship --held-out docs/calibration/held_out.json   # what is shipped
    python -m calibrate.ship                       # every shape, into the checkout's push_env/data
    python -m calibrate.ship --shapes box --out out/data    # somewhere else (to compare)

Each shape is identified in the nominal world (``WorldParams()``) from 400 random pushes
(seed 0; held-out: 200 of seed 10000) plus the residual grid: about 30 s per shape.
"""

from __future__ import annotations

import argparse
import json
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
HELD_OUT_COMMAND = f"python -m calibrate.ship --held-out {HELD_OUT_FILE}"


def source_data_dir() -> Path:
    """``push_env/data`` of the source tree this package runs from; ValueError when the
    package is not a git checkout (an installed package is never written to)."""
    package = Path(push_env.__file__).resolve().parent
    if not (package.parent / ".git").exists():
        raise ValueError(f"{package} is not in a git checkout: pass --out explicitly")
    return package / "data"


def ship(
    shapes: Sequence[str], folder: Path, *, residual: bool = True, held_out: Path | None = None
) -> list[Path]:
    """Identify every shape of ``shapes`` and store it in ``folder``; returns the files. With
    ``held_out``: every model's held-out one-push errors as JSON there (docs/robust.md's
    table is rendered from it)."""
    written: list[Path] = []
    doc: dict[str, Any] = {"command": HELD_OUT_COMMAND, "seed": SHIPPED_SEED, "shapes": {}}
    for shape in shapes:
        report = calibration_report(shape, seed=SHIPPED_SEED, residual=residual)
        print(format_report(report))
        written += save_report(report, folder)
        doc["shapes"][shape] = {
            "train_pushes": len(report.train),
            "held_out_pushes": len(report.test),
            "held_out_seed": report.seed + HELD_OUT_SEED_OFFSET,
            "rows": [{"model": name, **errors} for name, errors in report.rows],
        }
    if held_out is not None:
        held_out.parent.mkdir(parents=True, exist_ok=True)
        held_out.write_text(json.dumps(doc, indent=1) + "\n")
        written.append(held_out)
    return sorted(set(written))


def main(argv: Sequence[str] | None = None) -> int:
    """Command line of :func:`ship`."""
    parser = argparse.ArgumentParser(prog="python -m calibrate.ship", description=__doc__)
    parser.add_argument("--shapes", nargs="+", default=list(SHAPES), choices=list(SHAPES))
    parser.add_argument("--out", type=Path, default=None, help="folder (default: push_env/data)")
    parser.add_argument(
        "--held-out", type=Path, default=None, help=f"held-out errors as JSON ({HELD_OUT_FILE})"
    )
    args = parser.parse_args(argv)
    try:
        folder = args.out if args.out is not None else source_data_dir()
    except ValueError as exc:
        print(f"calibrate.ship: error: {exc}", file=sys.stderr)
        return 2
    for path in ship(args.shapes, folder, held_out=args.held_out):
        print(f"  wrote {path}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
