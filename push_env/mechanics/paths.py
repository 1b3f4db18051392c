"""Reference paths for the pushed object: polylines parametrised by arc length."""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["PATHS", "Path", "make_path"]

_ZERO, _ONE = np.zeros(()), np.ones(())  # 0-d bounds: ufuncs convert a Python float per call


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

    def final_error(self, xy: np.ndarray) -> float:
        """[m] Distance of the point ``xy`` from the path's end: an episode's final error, of
        the object's true position (the env's ``info["final_error"]``)."""
        return float(np.hypot(*(np.asarray(xy, dtype=float)[:2] - self.waypoints[-1])))

    @cached_property
    def _lists(self) -> tuple[list[float], list[float], float]:
        return self.cumulative.tolist(), self._seg_len.tolist(), self.length

    @cached_property
    def _rows(self) -> tuple[list[tuple[float, ...]], np.ndarray, np.ndarray, np.ndarray, float]:
        """One point's projection, precomputed: per segment (wx, wy, sx, sy, 1/len^2) as
        floats; ``m`` (2S, 3) so that ``m @ (px, py, 1)`` = (2 r.s, |r|^2 - |p|^2) with
        r = p - w; ``half_inv`` = 1 / (2 len^2), ``len2`` = len^2 (S,); max |w|^2."""
        w, sg = self.waypoints[:-1], self._seg
        rows = list(zip(*(v.tolist() for v in (w[:, 0], w[:, 1], sg[:, 0], sg[:, 1])),
                        self._inv_len2.tolist(), strict=True))  # fmt: skip
        ws = w[:, 0] * sg[:, 0] + w[:, 1] * sg[:, 1]
        ww = w[:, 0] * w[:, 0] + w[:, 1] * w[:, 1]
        m = np.concatenate(
            [
                np.stack([2.0 * sg[:, 0], 2.0 * sg[:, 1], -2.0 * ws], axis=1),
                np.stack([-2.0 * w[:, 0], -2.0 * w[:, 1], ww], axis=1),
            ]
        )
        return rows, m, 0.5 * self._inv_len2, self._seg_len**2, float(ww.max())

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
        if isinstance(s, float | int):  # one arc length: plain floats, the same arithmetic
            i, f = self._locate(s)
            wx, wy, sx, sy, _ = self._rows[0][int(i)]
            fr = float(f)
            return np.array([wx + fr * sx, wy + fr * sy])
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
        if pts.shape == (2,) and math.isfinite(pts[0]) and math.isfinite(pts[1]):
            return self._project_one(float(pts[0]), float(pts[1]), pts)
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

    def _project_one(self, px: float, py: float, pt: np.ndarray) -> tuple[float, float, np.ndarray]:
        """`project` of one point, bit for bit: the squared distances to all segments from one
        matrix product (rounded differently), then the exact arithmetic of `project` in floats
        on the segments within rounding of the nearest (the first of exact ties wins)."""
        rows, m, half_inv, len2, w2max = self._rows
        n = len(rows)
        q = m @ (px, py, 1.0)
        dot2, rr = q[:n], q[n:]
        t = np.multiply(dot2, half_inv)  # r.s / len^2, then clipped to [0, 1]
        np.maximum(t, _ZERO, out=t)
        np.minimum(t, _ONE, out=t)
        u = np.multiply(t, len2)
        np.subtract(dot2, u, out=u)
        np.multiply(u, t, out=u)
        np.subtract(rr, u, out=u)  # |r - t s|^2 - |p|^2
        best = int(u.argmin())
        # rounding of the expanded form: far below 1e-9 of the magnitudes in the sum
        within = u <= float(u[best]) + 1e-9 * (1.0 + px * px + py * py + w2max)
        near = [best] if np.count_nonzero(within) == 1 else within.nonzero()[0].tolist()
        k_b, t_b, gx_b, gy_b, d2_b = -1, 0.0, 0.0, 0.0, math.inf
        for k in near:
            wx, wy, sx, sy, inv = rows[k]
            rx, ry = px - wx, py - wy
            tk = min(max((rx * sx + ry * sy) * inv, 0.0), 1.0)
            gx, gy = rx - tk * sx, ry - tk * sy
            d2 = gx * gx + gy * gy
            if d2 < d2_b:
                k_b, t_b, gx_b, gy_b, d2_b = k, tk, gx, gy, d2
        sx, sy = rows[k_b][2], rows[k_b][3]
        cross = sx * gy_b - sy * gx_b
        side = 1.0 if cross > 0 else (-1.0 if cross < 0 else 0.0)
        cum, seg_len, _ = self._lists
        progress = cum[k_b] + t_b * seg_len[k_b]
        lateral = side * float(np.hypot(gx_b, gy_b))  # numpy's hypot: math.hypot rounds apart
        return progress, lateral, np.array([pt[0] - gx_b, pt[1] - gy_b])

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
