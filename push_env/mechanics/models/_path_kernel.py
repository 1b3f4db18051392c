"""The projection of points onto a path (:meth:`push_env.mechanics.paths.Path.project`), row
by row for numba (compiled by :mod:`._kernels`, which documents the bit-for-bit rules).

Segments are taken in blocks of ``BLOCK`` consecutive ones, each within a circle about its
waypoints. The segments of the block whose circle is nearest are tested first: the nearest
of all is no farther than the nearest of those, so a block whose circle's near side is beyond
that (with a margin far above rounding) holds no segment that could be nearest, nor tie. Only
the other blocks' segments are then tested, in path order, with ``Path.project``'s
arithmetic, and the first of the nearest is kept, as there.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["BLOCK", "path_arrays", "project_rows"]

BLOCK = 16  # [-] consecutive segments in one bounding circle
_MARGIN = 1e-9  # [-] relative; a block is skipped only if beyond the bound by this much
_ABS_MARGIN = 1e-12  # [m] and by this absolute distance


def path_arrays(path: Any) -> tuple[np.ndarray, ...]:
    """The path's per-segment constants the kernel reads, contiguous: start x, y, direction
    x, y (end - start), 1 / length^2, arc length at the start, length; then per block the
    centre x, y and radius [m] of a circle holding its segments."""
    w, seg = path.waypoints, path._seg
    cols = [w[:-1, 0], w[:-1, 1], seg[:, 0], seg[:, 1], path._inv_len2, path.cumulative[:-1]]
    cols.append(path._seg_len)
    centre, radius = [], []
    for b in range(0, len(seg), BLOCK):
        pts = w[b : b + BLOCK + 1]  # the block's segments' ends
        c = pts.mean(axis=0)
        centre.append(c)
        radius.append(np.hypot(*(pts - c).T).max() * (1 + 1e-12) + 1e-12)
    cols += [np.array(centre)[:, 0], np.array(centre)[:, 1], np.array(radius)]
    return tuple(np.ascontiguousarray(v, dtype=float) for v in cols)


def project_rows(
    px: np.ndarray,
    py: np.ndarray,
    wx: np.ndarray,
    wy: np.ndarray,
    sx: np.ndarray,
    sy: np.ndarray,
    inv: np.ndarray,
    cum: np.ndarray,
    seg_len: np.ndarray,
    bx: np.ndarray,
    by: np.ndarray,
    br: np.ndarray,
    progress: np.ndarray,
    lateral: np.ndarray,
) -> None:  # pragma: no cover - compiled (the numpy twin is Path.project)
    """Progress [m] and signed lateral distance [m] of each point (px, py) into the outputs."""
    n_seg = wx.size
    near = np.empty(bx.size)  # each block's circle: distance of its near side
    for i in range(px.size):
        x, y = px[i], py[i]
        first = 0
        for b in range(bx.size):
            near[b] = math.sqrt((x - bx[b]) ** 2 + (y - by[b]) ** 2) - br[b]
            if near[b] < near[first]:
                first = b
        ub2 = np.inf  # the nearest of the nearest circle's segments bounds the nearest of all
        for j in range(first * BLOCK, min((first + 1) * BLOCK, n_seg)):
            ub2 = min(ub2, _d2(x, y, wx[j], wy[j], sx[j], sy[j], inv[j])[0])
        limit = math.sqrt(ub2) * (1.0 + _MARGIN) + _ABS_MARGIN
        best = -1
        bd2 = np.inf
        bt = bgx = bgy = 0.0
        for b in range(bx.size):
            if near[b] > limit:
                continue
            for j in range(b * BLOCK, min((b + 1) * BLOCK, n_seg)):
                d2, t, gx, gy = _d2(x, y, wx[j], wy[j], sx[j], sy[j], inv[j])
                if d2 < bd2 or best < 0:  # the first of the nearest
                    best, bd2, bt, bgx, bgy = j, d2, t, gx, gy
        cross = sx[best] * bgy - sy[best] * bgx
        side = 1.0 if cross > 0.0 else -1.0 if cross < 0.0 else 0.0
        progress[i] = cum[best] + bt * seg_len[best]
        lateral[i] = side * math.hypot(bgx, bgy)


def _d2(
    x: float, y: float, wx: float, wy: float, sx: float, sy: float, inv: float
) -> tuple[float, float, float, float]:  # pragma: no cover - compiled
    """Path.project's squared distance from (x, y) to one segment, its parameter along it
    and the offset from its nearest point."""
    rx = x - wx
    ry = y - wy
    t = (rx * sx + ry * sy) * inv
    t = t if t > 0.0 else 0.0  # numpy's clip: max(t, 0) then min(., 1)
    t = t if t < 1.0 else 1.0
    gx = rx - t * sx
    gy = ry - t * sy
    return gx * gx + gy * gy, t, gx, gy
