"""The first touch and start overlap of pusher lines
(``_LineModel._stroke_overlap`` with :meth:`push_env.mechanics.models.outline.Outline.first_touch`
and ``overlaps``), row by row for numba (compiled by :mod:`._kernels`, which documents the
bit-for-bit rules)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["stroke_rows"]


def _first_touch(
    cx: float, cy: float, dx: float, dy: float, edges: np.ndarray, rad: float, t_min: float
) -> float:  # pragma: no cover - compiled (the numpy twin is Outline.first_touch)
    """One line's Outline.first_touch, its arithmetic in that order."""
    best_f = np.inf
    best_v = np.inf
    rad2 = rad * rad
    for j in range(edges.shape[1]):
        a0, a1, u0, u1, ln = edges[0, j], edges[1, j], edges[2, j], edges[3, j], edges[4, j]
        o0, o1 = edges[5, j], edges[6, j]
        rx = cx - a0
        ry = cy - a1
        md = dx * o0 + dy * o1
        mr = rx * o0 + ry * o1
        tf = np.inf
        if md < -1e-12:
            t = (rad - mr) / md
            foot = (rx + t * dx) * u0 + (ry + t * dy) * u1
            if foot >= 0.0 and foot <= ln:
                tf = t
        b = rx * dx + ry * dy
        rr = rx * rx + ry * ry - rad2
        disc = b * b - rr
        tv = -b - math.sqrt(disc) if disc >= 0.0 else np.inf
        if tf >= t_min and tf < best_f:
            best_f = tf
        if tv >= t_min and tv < best_v:
            best_v = tv
    return best_f if best_f < best_v else best_v


def _overlaps(cx: float, cy: float, edges: np.ndarray, rad: float) -> bool:  # pragma: no cover
    """One disc centre's Outline.overlaps (compiled): inside, or nearer the outline than R."""
    bd2 = np.inf
    inside = False
    for j in range(edges.shape[1]):
        a0, a1, u0, u1, ln = edges[0, j], edges[1, j], edges[2, j], edges[3, j], edges[4, j]
        rx = cx - a0
        ry = cy - a1
        t = rx * u0 + ry * u1
        t = t if t > 0.0 else 0.0
        t = t if t < ln else ln
        rx = rx - t * u0
        ry = ry - t * u1
        d2 = rx * rx + ry * ry
        if d2 < bd2 or j == 0:
            bd2 = d2
        if (a1 <= cy) != (edges[7, j] <= cy):  # the crossing number of a ray towards +x
            if ((cy - a1) * edges[8, j]) / edges[9, j] + a0 > cx:
                inside = not inside
    return inside or math.sqrt(bd2) < rad - 1e-9


def stroke_rows(
    cx: np.ndarray,
    cy: np.ndarray,
    dx: np.ndarray,
    dy: np.ndarray,
    length: np.ndarray,
    edges: np.ndarray,
    rad: float,
    gap: float,
    bound: float,
    t0: np.ndarray,
    stroke: np.ndarray,
    overlap: np.ndarray,
) -> None:  # pragma: no cover - compiled (the numpy twin is _LineModel._stroke_overlap)
    """Row by row, _LineModel._stroke_overlap's arithmetic in its order (see there)."""
    for i in range(cx.size):
        t, s, over = _stroke_one(cx[i], cy[i], dx[i], dy[i], length[i], edges, rad, gap, bound)
        t0[i] = t
        stroke[i] = s
        overlap[i] = over


def _stroke_one(
    x: float,
    y: float,
    ux: float,
    uy: float,
    ln: float,
    edges: np.ndarray,
    rad: float,
    gap: float,
    bound: float,
) -> tuple[float, float, bool]:  # pragma: no cover - compiled
    """One line's first touch, stroke and start overlap (see :func:`stroke_rows`)."""
    t_start = -(rad + gap)
    back = 2.0 * (rad + bound)
    over = _overlaps(x + t_start * ux, y + t_start * uy, edges, rad)
    t = _first_touch(x, y, ux, uy, edges, rad, t_start - back if over else t_start)
    reach = gap + 2.0 * ln
    touched = math.isfinite(t) and (over or t <= t_start + reach) and ln > 0.0
    s = t_start + gap + ln - t if over else ln
    return t, (s if s >= 0.0 else 0.0) if touched else 0.0, over
