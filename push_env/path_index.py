"""Closest points on a path for a batch, fast: :meth:`Path.project` over candidate segments.

:meth:`push_env.mechanics.paths.Path.project` tests every point against every segment (400 on
the S-curve, about 1 ms for 256 points). :class:`PathIndex` asks a k-d tree
(:class:`scipy.spatial.cKDTree`) for each point's ``K`` nearest waypoints and tests only the
segments that end at one of them. A segment with neither end among them has both ends at
least the K-th distance ``d_K`` away, so none of its points is nearer than
``sqrt(d_K^2 - L_max^2 / 4)`` (``L_max``: the longest segment; the nearest point of a segment
is within half its length of one end); a point whose best candidate is nearer than that is
certain, and the rare others are projected by :meth:`Path.project` itself. The
candidates are tested with the same arithmetic, in path order, so the result is
:meth:`Path.project`'s bit for bit (first of exact ties included).
"""

from __future__ import annotations

import numpy as np

from push_env.mechanics.models._inputs import clip
from push_env.mechanics.paths import Path

__all__ = ["PathIndex"]

NEAREST_WAYPOINTS = 4  # K: waypoints asked of the tree per point (their segments are tested)


class PathIndex:
    """Batched projection onto ``path`` (see the module docstring)."""

    def __init__(self, path: Path) -> None:
        from scipy.spatial import cKDTree  # only when a batch is projected

        self.path = path
        self._tree = cKDTree(path.waypoints)
        self._k = min(NEAREST_WAYPOINTS, len(path.waypoints))
        self._half2 = 0.25 * float(path._seg_len.max()) ** 2
        self._last = len(path.waypoints) - 2  # index of the last segment
        # per segment, contiguous: start, direction (end - start), 1 / length^2
        self._wx, self._wy = path.waypoints[:, 0].copy(), path.waypoints[:, 1].copy()
        self._sx, self._sy = path._seg[:, 0].copy(), path._seg[:, 1].copy()
        self._inv = np.asarray(path._inv_len2, dtype=float).copy()

    def project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(progress [m], signed lateral distance [m]) of points (N, 2): ``Path.project``'s."""
        path = self.path
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        dist, near = self._tree.query(p, k=self._k)
        dist, near = dist.reshape(len(p), -1), near.reshape(len(p), -1)
        cand = np.sort(clip(np.concatenate([near - 1, near], axis=1), 0, self._last), axis=1)
        sx, sy, inv = self._sx[cand], self._sy[cand], self._inv[cand]  # (N, 2K), contiguous
        width = cand.shape[1]
        rx = p[:, 0].repeat(width).reshape(-1, width)
        rx -= self._wx[cand]
        ry = p[:, 1].repeat(width).reshape(-1, width)
        ry -= self._wy[cand]
        t = rx * sx
        t += ry * sy
        t *= inv
        clip(t, 0.0, 1.0, out=t)
        gx = rx - t * sx
        gy = ry - t * sy
        d2 = gx * gx
        d2 += gy * gy
        pick = d2.argmin(axis=1)  # first of the smallest, candidates in path order
        pick += np.arange(0, d2.size, width)
        b = cand.ravel()[pick]
        t_b, gxb, gyb = t.ravel()[pick], gx.ravel()[pick], gy.ravel()[pick]
        side = np.sign(sx.ravel()[pick] * gyb - sy.ravel()[pick] * gxb)
        progress = path.cumulative[b] + t_b * path._seg_len[b]
        lateral = side * np.hypot(gxb, gyb)
        if self._k < len(path.waypoints):
            bound2 = dist[:, -1] ** 2 - self._half2  # no segment outside the candidates is nearer
            unsure = np.flatnonzero(~(d2.ravel()[pick] < bound2))
            if unsure.size:
                progress[unsure], lateral[unsure], _ = path.project(p[unsure])
        return progress, lateral
