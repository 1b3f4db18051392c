"""Time one planning decision (1000 candidate pushes on the 0.7 m box) for both push models.

Run: ``python benchmarks/bench_models.py``. Prints microseconds per decision for the
vectorized ``predict`` and for the per-candidate reference ``predict_loop``, and the speed-up.
Targets: paper < 100 us, limit surface (20 substeps) < 500 us, each >= 20x the loop.
"""

from __future__ import annotations

import argparse
import sys
import time
import timeit
from collections.abc import Callable
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout, no install

from push_env.constants import N_CANDIDATES, STEP_SIZE  # noqa: E402
from push_env.mechanics.models import (  # noqa: E402
    LimitSurfaceModel,
    PaperModel,
    PushModel,
    predict_loop,
    square_friction_radius,
)

SIDE = 0.7  # [m] the paper's cubic paper box (paper II.C / IV)
TARGET_US = {"paper": 100.0, "limit_surface": 500.0}
TARGET_SPEEDUP = 20.0


def box_candidates(n: int, side: float = SIDE) -> tuple[np.ndarray, np.ndarray]:
    """``n`` contacts evenly spaced along the box perimeter and their inward normals."""
    h = side / 2.0
    u = (np.arange(n) + 0.5) / n * 4.0  # perimeter coordinate in faces, counter-clockwise
    face = np.floor(u).astype(int)
    f = u - face  # position along the face, 0..1
    # faces: bottom (y=-h), right (x=h), top (y=h), left (x=-h), each walked counter-clockwise
    start = np.array([[-h, -h], [h, -h], [h, h], [-h, h]])
    along = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])
    inward = np.array([[0.0, 1.0], [-1.0, 0.0], [0.0, -1.0], [1.0, 0.0]])
    points = start[face] + side * f[:, None] * along[face]
    return points, inward[face]


def best_us(fn: Callable[[], object], number: int, repeat: int, cpu: bool = False) -> float:
    """Best time of ``repeat`` runs of ``number`` calls, in microseconds per call.

    ``cpu``: process CPU time instead of wall-clock time (less sensitive to other processes).
    """
    timer = time.process_time if cpu else time.perf_counter
    return min(timeit.repeat(fn, number=number, repeat=repeat, timer=timer)) / number * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--candidates", type=int, default=N_CANDIDATES)
    parser.add_argument("--repeat", type=int, default=60)
    args = parser.parse_args()

    points, normals = box_candidates(args.candidates)
    pose = np.array([1.0, 2.0, 0.3])
    limit_surface = LimitSurfaceModel(friction_radius=square_friction_radius(SIDE))
    # (label, model, extra predict kwargs): the planner pushes along the inward normals; the
    # last case passes the normals explicitly (the general path, pushes at an angle allowed)
    cases = [
        ("paper", PaperModel(), {}),
        ("limit_surface", limit_surface, {}),
        ("limit_surface+normal", limit_surface, {"normal": normals}),
    ]
    print(
        f"{args.candidates} candidates on the {SIDE} m box, push {STEP_SIZE} m, best of "
        f"{args.repeat} repeats (wall clock; CPU time in brackets)"
    )
    ok = True
    for label, model, kw in cases:

        def vectorized(m: PushModel = model, kw: dict = kw) -> np.ndarray:
            return m.predict(pose, points, normals, STEP_SIZE, **kw)

        def loop(m: PushModel = model, kw: dict = kw) -> np.ndarray:
            return predict_loop(m, pose, points, normals, STEP_SIZE, **kw)

        err = float(np.abs(vectorized() - loop()).max())
        t_vec = best_us(vectorized, number=5, repeat=args.repeat)
        t_cpu = best_us(vectorized, number=5, repeat=args.repeat, cpu=True)
        t_loop = best_us(loop, number=1, repeat=max(3, args.repeat // 6))
        ratio = t_loop / t_vec
        target = TARGET_US[model.name]
        met = t_vec < target and ratio >= TARGET_SPEEDUP
        ok &= met
        print(
            f"{label:>21}: predict {t_vec:6.1f} us [{t_cpu:6.1f}] (target < {target:.0f}), "
            f"loop {t_loop:8.1f} us, speed-up {ratio:5.1f}x (target >= {TARGET_SPEEDUP:.0f}x), "
            f"max |vec - loop| {err:.1e}  {'OK' if met else 'MISSED'}"
        )
    rot = np.degrees(cases[1][1].predict(pose, points, normals, STEP_SIZE)[:, 2] - pose[2])
    print(f"limit-surface rotation over the candidates: {rot.min():+.2f} .. {rot.max():+.2f} deg")
    print("all targets met" if ok else "some targets missed")


if __name__ == "__main__":
    main()
