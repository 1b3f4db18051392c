"""The pusher lines of a model-world step, row by row for numba (compiled by
:mod:`._kernels`, which documents the bit-for-bit rules): the contact on the polygon
(``Polygon.point_at``), the planned contact and normal in the world from the believed pose,
the executed ones (``perturb_push``'s errors), and the line in the true object's frame, in
``ModelBatch.step``'s order; and the true poses after the pushes."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["move_rows", "polygon_arrays", "push_rows"]


def polygon_arrays(polygon: Any) -> tuple[np.ndarray, ...]:
    """The polygon's constants the kernel reads: perimeter [m] (1,), arc length at each vertex
    (V + 1,), edge lengths, start x, y, end minus start x, y, outward normal x, y (V,)."""
    a, b, out = polygon.edge_starts, polygon.edge_ends, polygon.edge_outward_normals
    cols = (
        np.array([polygon.perimeter]),
        polygon.cumulative_lengths,
        polygon.edge_lengths,
        a[:, 0],
        a[:, 1],
        b[:, 0] - a[:, 0],
        b[:, 1] - a[:, 1],
        out[:, 0],
        out[:, 1],
    )
    return tuple(np.ascontiguousarray(v, dtype=float) for v in cols)


def push_rows(
    s: np.ndarray,
    belief: np.ndarray,
    true: np.ndarray,
    z: np.ndarray,
    noise: np.ndarray,
    perimeter: np.ndarray,
    cum: np.ndarray,
    edge_len: np.ndarray,
    ax: np.ndarray,
    ay: np.ndarray,
    ex: np.ndarray,
    ey: np.ndarray,
    ox: np.ndarray,
    oy: np.ndarray,
    out: np.ndarray,
) -> bool:  # pragma: no cover - compiled (the numpy twin is in ModelBatch.step)
    """Into ``out`` (14, N): contact point and inward normal in the object frame, the planned
    contact in the world, the executed contact and direction, the line (cx, cy, dx, dy) in
    the true object's frame. ``noise``: contact noise [m], angle noise [rad] (0: none).
    False (``out`` unfinished) where ``Polygon.point_at`` would raise (s outside [0, 1])."""
    n_v = edge_len.size
    for i in range(s.size):
        if not (s[i] >= 0 and s[i] <= 1):
            return False
    for i in range(s.size):
        dist = 0.0 if s[i] >= 1 else s[i] * perimeter[0]
        lo, hi = 0, cum.size  # searchsorted(cum, dist, side="right")
        while lo < hi:
            mid = (lo + hi) // 2
            if cum[mid] <= dist:
                lo = mid + 1
            else:
                hi = mid
        k = min(max(lo - 1, 0), n_v - 1)
        f = (dist - cum[k]) / edge_len[k]
        f = f if f > 0.0 else 0.0
        f = f if f < 1.0 else 1.0
        px = ax[k] + f * ex[k]
        py = ay[k] + f * ey[k]
        nx = 0.0 - ox[k]
        ny = 0.0 - oy[k]
        cb = math.cos(belief[i, 2])
        sb = math.sin(belief[i, 2])
        c0 = belief[i, 0] + (cb * px - sb * py)
        c1 = belief[i, 1] + (sb * px + cb * py)
        w0 = cb * nx - sb * ny
        w1 = sb * nx + cb * ny
        e0, e1, d0, d1 = c0, c1, w0, w1
        if noise[0] != 0.0:
            g = noise[0] * z[i, 0]
            e0 = c0 + g * w1
            e1 = c1 + g * -w0
        if noise[1] != 0.0:
            ca = math.cos(noise[1] * z[i, 1])
            sa = math.sin(noise[1] * z[i, 1])
            d0 = ca * w0 - sa * w1
            d1 = sa * w0 + ca * w1
        ct = math.cos(true[i, 2])
        st = math.sin(true[i, 2])
        rx = e0 - true[i, 0]
        ry = e1 - true[i, 1]
        row = (px, py, nx, ny, c0, c1, e0, e1, d0, d1)
        for j in range(10):
            out[j, i] = row[j]
        out[10, i] = ct * rx + st * ry
        out[11, i] = -st * rx + ct * ry
        out[12, i] = ct * d0 + st * d1
        out[13, i] = -st * d0 + ct * d1
    return True


def move_rows(
    rows: np.ndarray,
    rel: np.ndarray,
    z: np.ndarray,
    length: np.ndarray,
    std: np.ndarray,
    step_size: float,
    true: np.ndarray,
) -> None:  # pragma: no cover - compiled (the numpy twin is in ModelBatch.step)
    """The true poses of the envs ``rows`` after their pushes, in place: the displacement
    ``rel`` (len(rows), 3) plus the model-error noise ``std`` z scaled by the stroke, composed
    with the pose (``frames.compose``) and its angle wrapped as ``wrap_angle_atan2`` does
    (``atan2(sin, cos)``, the C library's, as numpy's complex ``exp`` and ``angle``)."""
    for r in range(rows.size):
        i = rows[r]
        scale = length[i] / step_size
        r0 = rel[r, 0] + std[0] * z[i, 2] * scale
        r1 = rel[r, 1] + std[1] * z[i, 3] * scale
        r2 = rel[r, 2] + std[2] * z[i, 4] * scale
        px, py, th = true[i, 0], true[i, 1], true[i, 2]
        c = math.cos(th)
        s = math.sin(th)
        a = th + r2
        true[i, 0] = px + c * r0 - s * r1
        true[i, 1] = py + s * r0 + c * r1
        true[i, 2] = math.atan2(math.sin(a), math.cos(a))
