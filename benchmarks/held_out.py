"""Every push model's held-out one-push error, per shape, as a JSON record.

The shipped calibration (``python -m calibrate.ship``) identifies each shape from 400 random
pushes of seed 0 and tests every model on 200 pushes it never saw (seed 10000). This script
repeats that identification for the shapes of docs/robust.md's table
(:data:`calibrate.ship.HELD_OUT_SHAPES`, about 30 s each) without writing the package's data,
and records the errors (:func:`calibrate.ship.held_out_doc`), stamped with the tree's
provenance (commit the code first: a record from a dirty tree says so).

    PYTHONPATH=. OMP_NUM_THREADS=1 SENSORLESS_PUSH_CACHE=off python benchmarks/held_out.py \\
        --out docs/calibration/held_out.json
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

from record import write_record

from calibrate.ship import HELD_OUT_SHAPES, held_out_doc


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=None, help="write the record here")
    args = parser.parse_args(argv)
    doc = held_out_doc(HELD_OUT_SHAPES)
    for shape, entry in doc["shapes"].items():
        for row in entry["rows"]:
            cells = "  ".join(f"{k} {v:.4g}" for k, v in row.items() if k != "model")
            print(f"{shape:9s} {row['model']:28s} {cells}")
    if args.out is not None:
        write_record(doc, args.out, "held_out.py", argv)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
