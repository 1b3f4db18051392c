"""Reference paths for the pushed object: polylines parametrised by arc length."""

from __future__ import annotations

import bisect
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["PATHS", "Path", "make_path"]


@dataclass(frozen=True, eq=False)
class Path:
    """A polyline (M, 2) with no zero-length segments; build it with `Path.from_waypoints`."""

    waypoints: np.ndarray

    def __post_init__(self) -> None:
        w = np.array(self.waypoints, dtype=float)
        w.flags.writeable = False
        object.__setattr__(self, "waypoints", w)
        if w.ndim != 2 or w.shape[1] != 2 or len(w) < 2:
            raise ValueError(f"waypoints must have shape (M>=2, 2), got {w.shape}")

    @classmethod
    def from_waypoints(cls, waypoints: ArrayLike) -> Path:
        """Validate (>= 2 finite points, positive length) and drop zero-length segments."""
        try:
            w = np.array(waypoints, dtype=float)
        except (TypeError, ValueError) as exc:
            raise ValueError(
                f"waypoints must be an array of shape (M, 2), got {waypoints!r}"
            ) from exc
        if w.ndim != 2 or w.shape[1] != 2 or len(w) < 2:
            raise ValueError(
                f"waypoints must have shape (M>=2, 2), got shape {w.shape}: {w.tolist()}"
            )
        bad = ~np.isfinite(w).all(axis=1)
        if bad.any():
            raise ValueError(f"waypoints must be finite, got {w[bad].tolist()}")
        w = w[np.concatenate([[True], np.any(np.diff(w, axis=0) != 0, axis=1)])]
        if len(w) < 2:
            raise ValueError(f"path has zero length: all waypoints equal {w[0].tolist()}")
        return cls(waypoints=w)

    @cached_property
    def _seg(self) -> np.ndarray:
        return np.diff(self.waypoints, axis=0)

    @cached_property
    def _inv_len2(self) -> np.ndarray:
        return 1.0 / self._seg_len**2

    @cached_property
    def _seg_len(self) -> np.ndarray:
        return np.linalg.norm(self._seg, axis=1)

    @cached_property
    def cumulative(self) -> np.ndarray:
        """Arc length at each waypoint, (M,), starting at 0."""
        return np.concatenate([[0.0], np.cumsum(self._seg_len)])

    @property
    def length(self) -> float:
        return float(self.cumulative[-1])

    @property
    def start(self) -> np.ndarray:
        return self.waypoints[0].copy()

    @property
    def end(self) -> np.ndarray:
        return self.waypoints[-1].copy()

    @cached_property
    def _lists(self) -> tuple[list[float], list[float], float]:
        return self.cumulative.tolist(), self._seg_len.tolist(), self.length

    def _locate(self, s: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Segment index and fraction along it for arc lengths s (clamped to [0, length])."""
        if isinstance(s, float | int):  # one arc length: plain Python is 10x faster
            cum, seg_len, length = self._lists
            v = float(s)
            if v != v:
                raise ValueError(f"arc length s must not be NaN, got {s!r}")
            v = min(max(v, 0.0), length)
            i = min(max(bisect.bisect_right(cum, v) - 1, 0), len(seg_len) - 1)
            return np.intp(i), np.float64(min(max((v - cum[i]) / seg_len[i], 0.0), 1.0))
        s = np.asarray(s, dtype=float)
        if np.isnan(s).any():
            raise ValueError(f"arc length s must not be NaN, got {s.tolist()}")
        s = np.clip(s, 0.0, self.length)
        idx = np.clip(np.searchsorted(self.cumulative, s, side="right") - 1, 0, len(self._seg) - 1)
        return idx, np.clip((s - self.cumulative[idx]) / self._seg_len[idx], 0.0, 1.0)

    def point_at(self, s: ArrayLike) -> np.ndarray:
        """Points at arc length(s) s, clamped to [0, length]: (...) -> (..., 2)."""
        idx, frac = self._locate(s)
        return self.waypoints[idx] + frac[..., None] * self._seg[idx]

    def tangent_at(self, s: ArrayLike) -> np.ndarray:
        """Unit tangents at arc length(s) s (the segment starting there at a waypoint)."""
        idx, _ = self._locate(s)
        return self._seg[idx] / self._seg_len[idx][..., None]

    def project(
        self, points: ArrayLike
    ) -> tuple[np.ndarray | float, np.ndarray | float, np.ndarray]:
        """Closest points on the path: (progress, signed lateral distance, closest point).

        Progress is the arc length of the closest point; lateral is positive left of the
        direction of travel. Points (..., 2) -> (...), (...), (..., 2).
        """
        pts = np.asarray(points, dtype=float)
        if pts.ndim == 0 or pts.shape[-1] != 2:
            raise ValueError(f"points must have shape (..., 2), got {pts.shape}")
        flat = pts.reshape(-1, 2)
        # per component, (N, S) arrays: a few passes over N x S floats, no (N, S, 2) temporaries
        w = self.waypoints[:-1]
        sx, sy = self._seg[:, 0], self._seg[:, 1]
        rx = flat[:, :1] - w[:, 0]
        ry = flat[:, 1:] - w[:, 1]
        t = np.clip((rx * sx + ry * sy) * self._inv_len2, 0.0, 1.0)
        gx = rx - t * sx
        gy = ry - t * sy
        best = np.argmin(gx * gx + gy * gy, axis=1)
        rows = np.arange(len(flat))
        t_b, gxb, gyb = t[rows, best], gx[rows, best], gy[rows, best]
        side = np.sign(sx[best] * gyb - sy[best] * gxb)
        progress = self.cumulative[best] + t_b * self._seg_len[best]
        lateral = side * np.hypot(gxb, gyb)
        closest = flat - np.stack([gxb, gyb], axis=1)
        shape = pts.shape[:-1]
        if not shape:
            return float(progress[0]), float(lateral[0]), closest[0]
        return progress.reshape(shape), lateral.reshape(shape), closest.reshape(shape + (2,))

    def resample(self, spacing: float) -> np.ndarray:
        """Points every `spacing` metres from the start, plus the end point (for plotting)."""
        if not (np.isfinite(spacing) and spacing > 0):
            raise ValueError(f"spacing must be positive and finite, got {spacing!r}")
        s = np.arange(0.0, self.length, spacing)
        if self.length - s[-1] > 1e-9 * spacing:
            s = np.append(s, self.length)
        return self.point_at(s)


# --- Named paths --------------------------------------------------------------------------
_S_WAVELENGTH = 3.5944  # [m] one sine period of amplitude 0.4 m has arc length 4.00 m (paper IV)
_x = np.linspace(0.0, _S_WAVELENGTH, 401)
_phi = np.linspace(0.0, np.pi / 2, 201)
PATHS: dict[str, np.ndarray] = {
    # the paper's 4 m S-shaped path: y = 0.4 sin(2 pi x / 3.5944)
    "s_curve": np.stack([_x, 0.4 * np.sin(2 * np.pi * _x / _S_WAVELENGTH)], axis=1),
    "straight": np.array([(0.0, 0.0), (4.0, 0.0)]),
    # quarter circle, radius 2 m, from (0, 0) heading +x, turning left about (0, 2)
    "arc": np.stack([2.0 * np.sin(_phi), 2.0 - 2.0 * np.cos(_phi)], axis=1),
}
for _w in PATHS.values():
    _w.flags.writeable = False


def make_path(path: str | ArrayLike) -> Path:
    """A named path from PATHS, or a Path from a waypoint array."""
    if isinstance(path, str):
        if path not in PATHS:
            raise ValueError(f"unknown path {path!r}; known paths: {sorted(PATHS)}")
        return Path.from_waypoints(PATHS[path])
    return Path.from_waypoints(path)
