"""Pushes made in a PushWorld of the task, from rest: the data every calibration is made of.

This is the part of :mod:`calibrate` that drives pymunk. It always builds its OWN world from
the task's parameters (shape, floor and contact friction, mass, pusher), never an env's:

- :func:`random_lines` and :func:`push_lines`: pushes along given pusher lines (contact,
  direction, stroke) and their outcomes; :func:`collect` draws random ones, the data the
  parametric model is fitted on and tested on (held out, another seed);
- :func:`world_touch_fn`: pushes that start touching, for a table of what the world does
  (the residual table of :class:`calibrate.task_models.TaskModels`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from calibrate.fit import PushData
from push_env.mechanics.frames import rotate_vectors
from push_env.mechanics.geometry import Polygon
from push_env.world import PushWorld
from push_env.world_params import WorldParams

MAX_ANGLE = math.radians(8.0)  # [rad] identification pushes within this of the inward normal
SHORT_FRACTION = 0.3  # share of identification pushes shorter than the step
SHORT_RANGE = (0.1, 1.0)  # [steps] range of the shorter strokes' lengths


def random_lines(
    polygon: Polygon,
    pusher_radius: float,
    n: int,
    *,
    seed: int = 0,
    step_size: float = 0.18,
    max_angle: float = MAX_ANGLE,
    short_fraction: float = SHORT_FRACTION,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``n`` random pusher lines: contacts (N, 2), directions (N, 2), strokes (N,) [m].

    Contacts are uniform on the perimeter (those the disc cannot reach redrawn); the direction
    is the inward normal turned by a uniform angle within ``max_angle`` (what a pose error of
    the belief does to a push); the stroke is ``step_size`` or, for a share
    ``short_fraction``, uniform in ``SHORT_RANGE`` steps.
    """
    if int(n) != n or n < 1:
        raise ValueError(f"n must be a positive integer, got {n!r}")
    if not (math.isfinite(max_angle) and 0 <= max_angle < math.pi / 2):
        raise ValueError(f"max_angle must be in [0, pi/2), got {max_angle!r}")
    if not 0 <= short_fraction <= 1:
        raise ValueError(f"short_fraction must be in [0, 1], got {short_fraction!r}")
    rng = np.random.default_rng(seed)
    contacts, directions, lengths = [], [], []
    while len(lengths) < n:
        s = float(rng.uniform())
        if not polygon.is_convex and not bool(polygon.reachable(s, pusher_radius)):
            continue
        point, normal, _ = polygon.point_at(s)
        d = rotate_vectors(float(rng.uniform(-max_angle, max_angle)), normal)
        length = step_size
        if rng.uniform() < short_fraction:
            length = step_size * float(rng.uniform(*SHORT_RANGE))
        contacts.append(point)
        directions.append(d)
        lengths.append(length)
    return np.array(contacts), np.array(directions), np.array(lengths)


def push_lines(
    polygon: Polygon,
    params: WorldParams,
    contact: np.ndarray,
    direction: np.ndarray,
    length: np.ndarray,
) -> PushData:
    """Make the pushes along the lines (contact, direction) of strokes ``length`` [m] in a
    fresh world, each from rest at the origin with the disc ``pusher_radius + approach_gap``
    behind its contact (as the env does), and record their outcomes."""
    world = PushWorld(polygon, params)
    back = params.pusher_radius + params.approach_gap
    contact, direction = np.asarray(contact, float), np.asarray(direction, float)
    length = np.asarray(length, float)
    outcomes = np.zeros((len(length), 3))
    for i in range(len(length)):
        world.set_pose(np.zeros(3))
        res = world.push(contact[i] - back * direction[i], direction[i], float(length[i]))
        outcomes[i] = res.pose_after
    return PushData(contact, direction, length, outcomes)


def collect(
    polygon: Polygon,
    params: WorldParams,
    n: int,
    *,
    seed: int = 0,
    step_size: float = 0.18,
    max_angle: float = MAX_ANGLE,
    short_fraction: float = SHORT_FRACTION,
) -> PushData:
    """``n`` world pushes along :func:`random_lines` (same arguments) and their outcomes."""
    lines = random_lines(
        polygon,
        params.pusher_radius,
        n,
        seed=seed,
        step_size=step_size,
        max_angle=max_angle,
        short_fraction=short_fraction,
    )
    return push_lines(polygon, params, *lines)


def world_touch_fn(polygon: Polygon, params: WorldParams) -> Any:
    """``fn(ux, uy, dx, dy, stroke) -> (N, 3)``: pushes in a fresh world, for a table.

    Each push starts from rest at the origin with the disc ``approach_gap`` behind the centre
    u at which it touches, and strokes ``stroke`` past contact.
    """
    world = PushWorld(polygon, params)
    zero = np.zeros(3)

    def fn(
        ux: np.ndarray, uy: np.ndarray, dx: np.ndarray, dy: np.ndarray, stroke: np.ndarray
    ) -> np.ndarray:
        out = np.zeros((len(ux), 3))
        for i in range(len(ux)):
            if stroke[i] <= 0:
                continue
            d = np.array([dx[i], dy[i]])
            world.set_pose(zero)
            start = np.array([ux[i], uy[i]]) - params.approach_gap * d
            out[i] = world.push(start, d, float(stroke[i])).pose_after
        return out

    return fn
