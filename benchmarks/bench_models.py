"""Time one planning decision (1000 candidate pushes on the 0.7 m box) for both push models.

Run: ``python benchmarks/bench_models.py``. Prints microseconds per call for the vectorized
``predict`` and for the per-candidate reference ``predict_loop``, and the speed-up. Targets:
paper < 100 us, limit surface (20 substeps) < 500 us, each >= 20x the loop.

Then the whole paper-model decision of Algorithm 1 as ``baselines.SamplingPlanner.plan`` makes
it (project the pose on the path, the point one step ahead, predict the 1000 candidates, cost,
friction-cone check, argmin), against the same decision written as a plain-Python loop, timed
in the same run (targets: <= 100 us and >= 15x). "warm" is the planner's steady state (the same
candidates from a new pose each decision: the model reuses their body-frame motion), "cold" a
model that has not seen the candidates. Ratios, not absolute times, are comparable across
machines and loads.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
import timeit
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout, no install

from push_env.constants import CONTACT_FRICTION, N_CANDIDATES, STEP_SIZE  # noqa: E402
from push_env.mechanics.frames import wrap_angle  # noqa: E402
from push_env.mechanics.geometry import make_shape  # noqa: E402
from push_env.mechanics.models import (  # noqa: E402
    LimitSurfaceModel,
    PaperModel,
    PushModel,
    predict_loop,
    square_friction_radius,
)
from push_env.mechanics.paths import Path as RefPath  # noqa: E402
from push_env.mechanics.paths import make_path  # noqa: E402

SIDE = 0.7  # [m] the paper's cubic paper box (paper II.C / IV)
TARGET_US = {"paper": 100.0, "limit_surface": 500.0}
TARGET_SPEEDUP = 20.0
DECISION_TARGET_US = 100.0  # [us] target: the paper-model decision, projection included
DECISION_TARGET_SPEEDUP = 15.0  # [-] target: against the plain-Python loop, same run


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


def decision(
    model: PushModel, path: RefPath, pts: np.ndarray, nrm: np.ndarray, pose: np.ndarray
) -> int:
    """One decision of Algorithm 1 as SamplingPlanner.plan makes it (lookahead criterion)."""
    progress = float(path.project(pose[:2])[0])
    pred = model.predict(pose, pts, nrm, STEP_SIZE)
    tx, ty = path.point_at(progress + STEP_SIZE)
    dx = pred[:, 0] - tx
    dy = pred[:, 1] - ty
    cost = dx * dx + dy * dy
    turn = wrap_angle(pred[:, 2] - pose[2])
    cost[np.abs(turn) > math.atan(CONTACT_FRICTION)] += 1e3  # would leave the friction cone
    return int(np.argmin(cost))


def decision_loop(
    waypoints: list[tuple[float, float]], contacts: list[tuple[float, float, float, float]],
    pose: tuple[float, float, float],
) -> int:  # fmt: skip
    """The same decision as a plain-Python loop: projection, lookup, Eq. 1/2 per candidate."""
    x, y, th = pose
    best_d2, progress, arc = math.inf, 0.0, 0.0
    for (ax, ay), (bx, by) in zip(waypoints[:-1], waypoints[1:], strict=True):
        sx, sy = bx - ax, by - ay
        seg = math.hypot(sx, sy)
        t = min(max(((x - ax) * sx + (y - ay) * sy) / (seg * seg), 0.0), 1.0)
        d2 = (x - ax - t * sx) ** 2 + (y - ay - t * sy) ** 2
        if d2 < best_d2:
            best_d2, progress = d2, arc + t * seg
        arc += seg
    target, arc = progress + STEP_SIZE, 0.0
    tx, ty = waypoints[-1]
    for (ax, ay), (bx, by) in zip(waypoints[:-1], waypoints[1:], strict=True):
        seg = math.hypot(bx - ax, by - ay)
        if arc + seg >= target:
            f = (target - arc) / seg
            tx, ty = ax + f * (bx - ax), ay + f * (by - ay)
            break
        arc += seg
    c0, s0, h = math.cos(th), math.sin(th), STEP_SIZE
    max_rot = math.atan(CONTACT_FRICTION)
    best, best_cost = -1, math.inf
    for i, (rx, ry, dx, dy) in enumerate(contacts):  # Eq. 1/2 (docs/mechanics.md section 1)
        l2 = rx * rx + ry * ry
        inv_l = 1.0 / math.sqrt(l2)
        du = (rx * dx + ry * dy) * inv_l * -h
        dcn = (rx * dy - ry * dx) * inv_l * h
        q = math.sqrt(max(l2 - dcn * dcn, 0.0))
        t = du + q
        kf = 1.0 - t * inv_l
        gx, gy, rot = rx * kf, ry * kf, math.atan2(t * dcn, t * q)
        px, py = x + c0 * gx - s0 * gy, y + s0 * gx + c0 * gy
        cost = (px - tx) ** 2 + (py - ty) ** 2
        if abs(rot) > max_rot:
            cost += 1e3
        if cost < best_cost:
            best, best_cost = i, cost
    return best


def bench_decision(repeat: int, n: int) -> bool:
    """The decision-time target; prints its time and the ratio to the plain-Python loop."""
    box = make_shape("box")
    path = make_path("s_curve")
    pts, nrm, _ = box.point_at(box.sample_perimeter(n))
    pose = np.array([1.0, 0.45, 0.3])
    rows = [tuple(v) for v in np.concatenate([pts, nrm], axis=1).tolist()]
    wps = [tuple(w) for w in path.waypoints.tolist()]
    pose_t = (1.0, 0.45, 0.3)
    warm = PaperModel()
    choice = decision(warm, path, pts, nrm, pose)
    assert decision_loop(wps, rows, pose_t) == choice, "the loop must choose the same push"
    t_warm = best_us(lambda: decision(warm, path, pts, nrm, pose), number=20, repeat=repeat)
    t_cold = best_us(lambda: decision(PaperModel(), path, pts, nrm, pose), number=20, repeat=repeat)
    t_proj = best_us(lambda: path.project(pose[:2]), number=50, repeat=repeat)
    t_loop = best_us(lambda: decision_loop(wps, rows, pose_t), number=1, repeat=max(5, repeat // 3))
    ratio, ratio_cold = t_loop / t_warm, t_loop / t_cold
    met = t_warm <= DECISION_TARGET_US and ratio >= DECISION_TARGET_SPEEDUP
    print(
        f"paper decision ({n} candidates, projection included): warm {t_warm:6.1f} us "
        f"(target <= {DECISION_TARGET_US:.0f}), cold {t_cold:6.1f} us, "
        f"projection {t_proj:5.1f} us; "
        f"plain-Python loop {t_loop:7.1f} us: {ratio:5.1f}x warm, {ratio_cold:5.1f}x cold "
        f"(target >= {DECISION_TARGET_SPEEDUP:.0f}x)  {'OK' if met else 'MISSED'}"
    )
    try:  # the planner itself, on the default task (box, s_curve), when the floors above load
        import gymnasium as gym

        import push_env
        from baselines import SamplingPlanner

        planner = SamplingPlanner.from_env(gym.make(push_env.ENV_ID), model="paper")
        t_plan = best_us(lambda: planner.plan(pose), number=20, repeat=repeat)
        print(
            f"baselines.SamplingPlanner.plan ({len(planner.s)} candidates): {t_plan:6.1f} us, "
            f"{t_loop / t_plan:5.1f}x the loop"
        )
    except Exception as exc:  # noqa: BLE001 - a floor above this one: report and go on
        print(f"baselines.SamplingPlanner.plan not timed: {type(exc).__name__}: {exc}")
    return met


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
            # a fresh model each call: the paper model would reuse the last call's candidates
            return replace(m).predict(pose, points, normals, STEP_SIZE, **kw)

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
    ok &= bench_decision(args.repeat, args.candidates)
    print("all targets met" if ok else "some targets missed")


if __name__ == "__main__":
    main()
