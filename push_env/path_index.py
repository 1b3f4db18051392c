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

    def project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(progress [m], signed lateral distance [m]) of points (N, 2): ``Path.project``'s."""
        path = self.path
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        dist, near = self._tree.query(p, k=self._k)
        dist, near = dist.reshape(len(p), -1), near.reshape(len(p), -1)
        cand = np.sort(clip(np.concatenate([near - 1, near], axis=1), 0, self._last), axis=1)
        w, s, inv = path.waypoints[cand], path._seg[cand], path._inv_len2[cand]
        sx, sy = s[..., 0], s[..., 1]
        rx = p[:, :1] - w[..., 0]
        ry = p[:, 1:] - w[..., 1]
        t = clip((rx * sx + ry * sy) * inv, 0.0, 1.0)
        gx = rx - t * sx
        gy = ry - t * sy
        d2 = gx * gx + gy * gy
        pick = np.argmin(d2, axis=1)  # first of the smallest, candidates in path order
        rows = np.arange(len(p))
        b = cand[rows, pick]
        t_b, gxb, gyb = t[rows, pick], gx[rows, pick], gy[rows, pick]
        side = np.sign(sx[rows, pick] * gyb - sy[rows, pick] * gxb)
        progress = path.cumulative[b] + t_b * path._seg_len[b]
        lateral = side * np.hypot(gxb, gyb)
        if self._k < len(path.waypoints):
            bound2 = dist[:, -1] ** 2 - self._half2  # no segment outside the candidates is nearer
            unsure = np.flatnonzero(~(d2[rows, pick] < bound2))
            if unsure.size:
                progress[unsure], lateral[unsure], _ = path.project(p[unsure])
        return progress, lateral
