"""The observation of :func:`push_env.step_terms.observe`, row by row for numba (compiled by
:mod:`._kernels`, which documents the bit-for-bit rules): the path points ahead
(``Path.point_at``: ``searchsorted`` as a bisection, the same clips), the tangent, the
rotations into the object frame, the clip and the float32 rounding, in ``observe``'s order."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["observe_rows", "path_points"]


def path_points(path: Any) -> tuple[np.ndarray, ...]:
    """The path's constants the kernel reads, contiguous: waypoint x, y (segment starts),
    segment x, y (end - start), segment length [m], arc length at every waypoint [m]."""
    w, seg = path.waypoints[:-1], path._seg
    cols = (w[:, 0], w[:, 1], seg[:, 0], seg[:, 1], path._seg_len, path.cumulative)
    return tuple(np.ascontiguousarray(v, dtype=float) for v in cols)


def _locate(s: float, cum: np.ndarray, seg_len: np.ndarray, total: float) -> tuple[int, float]:
    """``Path._locate`` of one arc length: segment index and fraction along it."""
    s = s if s > 0.0 else 0.0
    s = s if s < total else total
    lo, hi = 0, cum.size  # searchsorted(cum, s, side="right"): the first index with cum > s
    while lo < hi:
        mid = (lo + hi) // 2
        if cum[mid] <= s:
            lo = mid + 1
        else:
            hi = mid
    i = lo - 1
    i = i if i > 0 else 0
    i = i if i < seg_len.size - 1 else seg_len.size - 1
    f = (s - cum[i]) / seg_len[i]
    f = f if f > 0.0 else 0.0
    f = f if f < 1.0 else 1.0
    return i, f


def observe_rows(
    pose: np.ndarray,
    progress: np.ndarray,
    pushes: np.ndarray,
    lookahead: np.ndarray,
    wx: np.ndarray,
    wy: np.ndarray,
    sx: np.ndarray,
    sy: np.ndarray,
    seg_len: np.ndarray,
    cum: np.ndarray,
    scales: np.ndarray,
    low: np.ndarray,
    high: np.ndarray,
    out: np.ndarray,
) -> None:  # pragma: no cover - compiled (the numpy twin is step_terms.observe)
    """Observations (N, 8 + 2K) float32 into ``out``; ``scales``: path length [m], max
    pushes; ``low``, ``high``: the bounds as float64."""
    total, max_pushes = scales[0], scales[1]
    k = lookahead.size
    row = np.empty(out.shape[1])
    for r in range(pose.shape[0]):
        x, y, th = pose[r, 0], pose[r, 1], pose[r, 2]
        c = math.cos(th)
        s = math.sin(th)
        row[0] = x
        row[1] = y
        row[2] = c
        row[3] = s
        p = progress[r]
        for j in range(k):
            i, f = _locate(p + lookahead[j], cum, seg_len, total)
            dx = (wx[i] + f * sx[i]) - x
            dy = (wy[i] + f * sy[i]) - y
            row[4 + 2 * j] = dx * c + dy * s
            row[5 + 2 * j] = -dx * s + dy * c
        i, f = _locate(p, cum, seg_len, total)
        tx = sx[i] / seg_len[i]
        ty = sy[i] / seg_len[i]
        row[4 + 2 * k] = c * tx + s * ty
        row[5 + 2 * k] = -s * tx + c * ty
        row[6 + 2 * k] = p / total
        row[7 + 2 * k] = pushes[r] / max_pushes
        for j in range(out.shape[1]):
            v = row[j]
            v = v if v > low[j] else low[j]
            v = v if v < high[j] else high[j]
            out[r, j] = np.float32(v)
