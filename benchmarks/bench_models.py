"""Time one planning decision (1000 candidate pushes on the 0.7 m box) for both push models.

Run: ``python benchmarks/bench_models.py``. Prints microseconds per decision for the
vectorized ``predict`` and for the per-candidate reference ``predict_loop``, and the speed-up.
Targets: paper < 100 us, limit surface (20 substeps) < 500 us, each >= 20x the loop.
"""

from __future__ import annotations

import argparse
import math
import sys
import timeit
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout, no install

from push_env.constants import N_CANDIDATES, STEP_SIZE  # noqa: E402
from push_env.models import (  # noqa: E402
    LimitSurfaceModel,
    PaperModel,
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


def best_us(fn, number: int, repeat: int) -> float:
    """Best time of ``repeat`` runs of ``number`` calls, in microseconds per call."""
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--candidates", type=int, default=N_CANDIDATES)
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()

    points, normals = box_candidates(args.candidates)
    pose = np.array([1.0, 2.0, 0.3])
    models = [PaperModel(), LimitSurfaceModel(friction_radius=square_friction_radius(SIDE))]
    print(f"{args.candidates} candidates on the {SIDE} m box, push {STEP_SIZE} m, "
          f"best of {args.repeat} repeats")
    ok = True
    for model in models:
        vec = model.predict(pose, points, normals, STEP_SIZE)
        ref = predict_loop(model, pose, points, normals, STEP_SIZE)
        err = float(np.abs(vec - ref).max())
        t_vec = best_us(lambda m=model: m.predict(pose, points, normals, STEP_SIZE),
                        number=200, repeat=args.repeat)
        t_loop = best_us(lambda m=model: predict_loop(m, pose, points, normals, STEP_SIZE),
                         number=2, repeat=max(3, args.repeat // 2))
        ratio = t_loop / t_vec
        target = TARGET_US[model.name]
        met = t_vec < target and ratio >= TARGET_SPEEDUP
        ok &= met
        print(f"{model.name:>14}: predict {t_vec:8.1f} us/decision (target < {target:.0f}), "
              f"loop {t_loop:10.1f} us, speed-up {ratio:6.1f}x (target >= {TARGET_SPEEDUP:.0f}x), "
              f"max |vec - loop| {err:.1e}  {'OK' if met else 'MISSED'}")
        rot = np.degrees(vec[:, 2] - pose[2])
        print(f"{'':>16}rotation over candidates: {rot.min():+.2f} .. {rot.max():+.2f} deg "
              f"(max |rot| {math.degrees(np.abs(vec[:, 2] - pose[2]).max()):.2f} deg)")
    print("all targets met" if ok else "some targets missed")


if __name__ == "__main__":
    main()
