"""Planar frames: the one angle wrap, rotations, body <-> world transforms, pose composition.

Pure numpy. A pose is ``[x, y, theta]`` (m, m, rad) of a body frame in the world; body-frame
points and displacements are expressed in that frame (origin at the body's reference point,
axes rotated by theta).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "compose",
    "rotate_vectors",
    "rotation",
    "to_local",
    "to_world",
    "wrap_angle",
    "wrap_angle_atan2",
    "wrap_angle_mod",
]

_PI = math.pi
_TWO_PI = 2.0 * math.pi
_SAFE = 3.14  # [rad] |theta| below this: (theta + pi) / 2 pi is in (0, 1) after rounding


def wrap_angle(theta: ArrayLike) -> float | np.ndarray:
    """Wrap angles to [-pi, pi): a float for a Python/NumPy scalar, else an array of its shape.

    ``theta - 2 pi floor((theta + pi) / 2 pi)``: angles already in [-pi, pi) come back
    bit-for-bit unchanged (``theta - 0.0``), which the pinned planner numbers rely on (the
    ``mod(theta + pi, 2 pi) - pi`` form rounds in-range angles in their last bit). A Python
    float takes a pure-Python path of the same arithmetic (numpy's per-call cost on scalars
    dominates the belief update).
    """
    if isinstance(theta, float | int):
        w = theta - _TWO_PI * math.floor((theta + _PI) / _TWO_PI)
        return w - _TWO_PI if w >= _PI else float(w)
    th = np.asarray(theta, dtype=float)
    if th.size and th.ndim and th.min() > -_SAFE and th.max() < _SAFE:
        return th.copy()  # floor(...) is exactly 0 there: the same bits, 2 passes instead of 7
    w = th - _TWO_PI * np.floor((th + _PI) / _TWO_PI)
    w = np.where(w >= _PI, w - _TWO_PI, w)  # rounding may land exactly on pi
    return float(w) if w.ndim == 0 else w


def wrap_angle_mod(theta: ArrayLike) -> float | np.ndarray:
    """:func:`wrap_angle` computed as ``mod(theta + pi, 2 pi) - pi`` (within 1 ulp of it).

    Not a second convention to choose: it rounds in-range angles in the last bit, and the
    world's true pose (``PushWorld.pose``) has always been wrapped this way, so the pinned
    closed-loop numbers (tests/test_planner.py, test_robust.py) depend on those bits. Measured:
    switching the world to :func:`wrap_angle` moves the 20-seed true-pose mean final error of
    the paper planner from 0.017142815 m to 0.017037127 m. Use :func:`wrap_angle` in new code.
    """
    if isinstance(theta, float | int):
        w = (theta + _PI) % _TWO_PI - _PI
        return w - _TWO_PI if w >= _PI else float(w)
    w = np.mod(np.asarray(theta, dtype=float) + _PI, _TWO_PI) - _PI
    w = np.where(w >= _PI, w - _TWO_PI, w)  # mod may round up to exactly 2 pi
    return float(w) if w.ndim == 0 else w


def wrap_angle_atan2(theta: ArrayLike) -> np.ndarray:
    """:func:`wrap_angle` as ``angle(exp(i theta))``, in (-pi, pi] (within 1 ulp of it).

    Kept, like :func:`wrap_angle_mod`, for its bits: the calibrated disc model's poses (and
    the calibration fit) have always been wrapped this way, and the robust planner's rollouts
    change in the last bits with either other form (measured on seeds 0-2).
    """
    return np.angle(np.exp(1j * np.asarray(theta, dtype=float)))


def rotation(theta: float | np.ndarray) -> np.ndarray:
    """Rotation matrices: scalar theta -> (2, 2), theta of shape (...) -> (..., 2, 2)."""
    theta = np.asarray(theta, dtype=float)
    c, s = np.cos(theta), np.sin(theta)
    if theta.ndim == 0:  # the same numbers, without the stacking (5x faster: env.step's case)
        return np.array([[c, -s], [s, c]])
    return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)


def _as_points(points: ArrayLike) -> np.ndarray:
    pts = np.asarray(points, dtype=float)
    if pts.ndim == 0 or pts.shape[-1] != 2:
        raise ValueError(f"points must have shape (..., 2), got {pts.shape}")
    return pts


def _transform(theta: np.ndarray, xy: np.ndarray, pts: np.ndarray, inverse: bool) -> np.ndarray:
    """Apply R(theta) p + xy (or R^T (p - xy)) with the broadcasting rules of `to_world`."""
    if theta.ndim == 0:  # one pose, any number of points
        rot = rotation(theta)
        return (pts - xy) @ rot if inverse else pts @ rot.T + xy
    n = theta.shape[0]
    if pts.ndim == 1:  # one point in each of N frames -> (N, 2)
        pts = np.broadcast_to(pts, (n, 2))
    elif pts.ndim == 2 and pts.shape[0] != n:  # K points in each of N frames -> (N, K, 2)
        pts = np.broadcast_to(pts, (n,) + pts.shape)
    elif pts.ndim > 3 or pts.shape[0] != n:
        raise ValueError(f"points of shape {pts.shape} do not broadcast with {n} poses")
    shift = xy if pts.ndim == 2 else xy[:, None, :]
    rot = rotation(theta)
    if inverse:
        return np.einsum("nji,n...j->n...i", rot, pts - shift)
    return np.einsum("nij,n...j->n...i", rot, pts) + shift


def _split_pose(pose: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    pose = np.asarray(pose, dtype=float)
    if pose.ndim not in (1, 2) or pose.shape[-1] != 3:
        raise ValueError(f"pose must have shape (3,) or (N, 3), got {pose.shape}")
    return pose[..., 2], pose[..., :2]


def to_world(pose: ArrayLike, local_points: ArrayLike) -> np.ndarray:
    """Body-frame points -> world points.

    pose (3,) with points (K, 2) or (2,) -> same shape; poses (N, 3) with points (N, 2)
    -> (N, 2) (paired); poses (N, 3) with points (K, 2), K != N -> (N, K, 2); poses (N, 3)
    with one point (2,) -> (N, 2).
    """
    theta, xy = _split_pose(pose)
    return _transform(theta, xy, _as_points(local_points), inverse=False)


def to_local(pose: ArrayLike, world_points: ArrayLike) -> np.ndarray:
    """World points -> body-frame points; inverse of `to_world`, same broadcasting."""
    theta, xy = _split_pose(pose)
    return _transform(theta, xy, _as_points(world_points), inverse=True)


def rotate_vectors(theta: float | ArrayLike, vectors: ArrayLike) -> np.ndarray:
    """Rotate direction vectors by theta (scalar or (N,)); broadcasting as in `to_world`."""
    theta = np.asarray(theta, dtype=float)
    xy = np.zeros(theta.shape + (2,))
    return _transform(theta, xy, _as_points(vectors), inverse=False)


def compose(
    pose: ArrayLike, rel: ArrayLike, wrap: Callable[[np.ndarray], Any] = wrap_angle
) -> np.ndarray:
    """World pose(s) after the body-frame displacement(s) ``rel`` = [dx, dy, dtheta] from ``pose``.

    ``pose`` and ``rel`` are (3,) or (N, 3) and broadcast; the result is (N, 3), or (3,) when
    both are (3,). ``x' = x + R(theta) (dx, dy)``, ``theta' = wrap(theta + dtheta)``
    (``wrap``: one of this module's wraps; the default is the convention).
    """
    p = np.asarray(pose, dtype=float)
    r = np.asarray(rel, dtype=float)
    if p.shape[-1:] != (3,) or p.ndim > 2 or r.shape[-1:] != (3,) or r.ndim > 2:
        raise ValueError(f"pose and rel must have shape (3,) or (N, 3), got {p.shape}, {r.shape}")
    single = p.ndim == 1 and r.ndim == 1
    p2, r2 = np.atleast_2d(p), np.atleast_2d(r)
    c, s = np.cos(p2[:, 2]), np.sin(p2[:, 2])
    out = np.empty(np.broadcast_shapes(p2.shape, r2.shape))
    out[:, 0] = p2[:, 0] + c * r2[:, 0] - s * r2[:, 1]
    out[:, 1] = p2[:, 1] + s * r2[:, 0] + c * r2[:, 1]
    out[:, 2] = wrap(p2[:, 2] + r2[:, 2])
    return out[0] if single else out
