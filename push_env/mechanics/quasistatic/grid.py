"""The floor-pressure grid of the quasi-static reference: cells, their pressure and friction."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from push_env.mechanics.quasistatic._settings import DEFAULT_GRID, SUPERSAMPLE


# --- Pressure grid ------------------------------------------------------------------------
@dataclass(frozen=True)
class FrictionGrid:
    """Floor support cells: positions (K, 2) in the object frame and load shares (K,), sum 1."""

    points: np.ndarray
    weights: np.ndarray

    def __post_init__(self) -> None:
        pts = np.asarray(self.points, dtype=float)
        w = np.ascontiguousarray(self.weights, dtype=float)
        if pts.ndim != 2 or pts.shape[1] != 2 or w.shape != (len(pts),) or np.any(w < 0):
            raise ValueError("points must be (K, 2) and weights (K,) non-negative")
        object.__setattr__(self, "points", pts)
        object.__setattr__(self, "weights", w / w.sum())
        object.__setattr__(self, "x", np.ascontiguousarray(pts[:, 0]))
        object.__setattr__(self, "y", np.ascontiguousarray(pts[:, 1]))

    @property
    def centre_of_pressure(self) -> np.ndarray:
        return self.weights @ self.points


def _ccw(vertices: ArrayLike) -> np.ndarray:
    v = np.asarray(vertices, dtype=float)
    if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3:
        raise ValueError(f"vertices must have shape (N>=3, 2), got {v.shape}")
    w = np.roll(v, -1, axis=0)
    area2 = float((v[:, 0] * w[:, 1] - v[:, 1] * w[:, 0]).sum())
    if area2 == 0:
        raise ValueError("polygon has zero area")
    return v if area2 > 0 else v[::-1].copy()


def _inside(vertices: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Even-odd point-in-polygon test for pts (M, 2)."""
    px, py = pts[:, 0], pts[:, 1]
    inside = np.zeros(len(pts), dtype=bool)
    for a, b in zip(vertices, np.roll(vertices, -1, axis=0), strict=True):
        if a[1] == b[1]:
            continue
        crosses = (a[1] > py) != (b[1] > py)
        x_at = a[0] + (py - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
        inside ^= crosses & (px < x_at)
    return inside


def pressure_grid(
    vertices: ArrayLike,
    grid: int = DEFAULT_GRID,
    com_offset: ArrayLike | None = None,
    supersample: int = SUPERSAMPLE,
) -> FrictionGrid:
    """Square cells of side ``max(width, height) / grid`` over the polygon's bounding box.

    Each cell's share is the area of its part inside the polygon and its point that part's
    centroid (both from ``supersample``^2 samples per cell, so boundary cells count their
    inside fraction). With ``com_offset`` the pressure is linear, ``w_i (1 + g . a_i)`` with
    ``a_i`` from the area centroid and ``g`` putting the centre of pressure at ``com_offset``,
    the continuous form of ``push_env.mechanics.floor_cells.pressure_weights``.
    """
    if int(grid) != grid or grid < 1 or int(supersample) != supersample or supersample < 1:
        raise ValueError(
            f"grid and supersample must be positive integers, got {grid}, {supersample}"
        )
    v = _ccw(vertices)
    lo, hi = v.min(axis=0), v.max(axis=0)
    h = float((hi - lo).max()) / int(grid)
    nx, ny = (int(k) for k in np.maximum(np.ceil((hi - lo) / h - 1e-9), 1))
    ss = int(supersample)
    sx = lo[0] + (np.arange(nx * ss) + 0.5) * h / ss
    sy = lo[1] + (np.arange(ny * ss) + 0.5) * h / ss
    gx, gy = np.meshgrid(sx, sy)
    pts = np.stack([gx.ravel(), gy.ravel()], axis=1)
    inside = _inside(v, pts).reshape(ny, ss, nx, ss).astype(float)
    count = inside.sum(axis=(1, 3))
    cx = (inside * gx.reshape(ny, ss, nx, ss)).sum(axis=(1, 3))
    cy = (inside * gy.reshape(ny, ss, nx, ss)).sum(axis=(1, 3))
    keep = count > 0
    points = np.stack([cx[keep] / count[keep], cy[keep] / count[keep]], axis=1)
    weights = count[keep] / count[keep].sum()
    if com_offset is not None and np.any(np.asarray(com_offset, dtype=float)):
        cog = np.asarray(com_offset, dtype=float)
        centroid = weights @ points
        a = points - centroid
        m = (weights[:, None, None] * a[:, :, None] * a[:, None, :]).sum(0)
        g = np.linalg.solve(m, cog - centroid)
        weights = weights * (1.0 + a @ g)
        if np.any(weights < 0):
            raise ValueError(
                f"com_offset {cog.tolist()} lies too far out: the floor pressure turns negative"
            )
        weights = weights / weights.sum()
    return FrictionGrid(points, weights)
