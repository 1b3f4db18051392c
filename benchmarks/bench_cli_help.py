"""Wall time of ``python -m sensorless_push --help`` and of one sub-command's ``--help``
(fresh interpreters, the median of ``--runs``), and the heavy modules each imported.

    python benchmarks/bench_cli_help.py [--runs 5]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
HEAVY = ("numpy", "scipy", "gymnasium", "pymunk", "torch", "matplotlib")
PROBE = (
    "import sys\nfrom sensorless_push import cli\n"
    "try:\n    cli.main(sys.argv[1:])\nexcept SystemExit:\n    pass\n"
    f"print(','.join(m for m in {HEAVY!r} if m in sys.modules), file=sys.stderr)"
)


def timed(argv: list[str], runs: int) -> tuple[float, str]:
    """(median wall seconds, heavy modules imported) of the CLI with ``argv``."""
    walls, heavy = [], ""
    for _ in range(runs):
        t0 = time.perf_counter()
        proc = subprocess.run(
            [sys.executable, "-c", PROBE, *argv], cwd=ROOT, capture_output=True, text=True
        )
        walls.append(time.perf_counter() - t0)
        heavy = proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else ""
    return statistics.median(walls), heavy


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=5, help="interpreters per command (default 5)")
    n = p.parse_args().runs
    for argv in (["--help"], ["evaluate", "--help"]):
        wall, heavy = timed(argv, n)
        print(f"sensorless-push {' '.join(argv)}: {wall:.2f} s (median of {n}); "
              f"heavy modules: {heavy or 'none'}")  # fmt: skip
