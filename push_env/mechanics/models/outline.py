"""A polygon's outline for batched disc-pusher queries: the nearest point of each line's
disc, where a stroke first touches the object, and whether a disc starts inside it.

Every query takes (N,) rows and computes on (N, E) arrays of same-shape operands (E edges),
with the edge constants cached per batch size: on the small arrays of a model step numpy's
cost is per call, so broadcasting a per-edge constant costs several times a same-shape call.
Shared by the disc model (:mod:`.disc`) and the calibrated table (:mod:`.table`).
"""

from __future__ import annotations

import numpy as np

from push_env.mechanics.geometry import Polygon
from push_env.mechanics.models._inputs import clip as _clip

__all__ = ["Outline", "spread"]


class Outline:
    """The polygon's edges, for vectorized nearest-point, first-touch and overlap queries."""

    def __init__(self, polygon: Polygon, pusher_radius: float) -> None:
        a = np.asarray(polygon.edge_starts, dtype=float)
        e = np.asarray(polygon.edge_ends, dtype=float) - a
        ln = np.hypot(e[:, 0], e[:, 1])
        u = e / ln[:, None]
        self.a, self.u, self.ln = a, u, ln
        self.out = np.stack([u[:, 1], -u[:, 0]], axis=1)  # outward normal of a CCW edge
        self.radius = float(pusher_radius)
        # per-edge constants, contiguous, and as (n, E) arrays by batch size (see _full)
        self._a0, self._a1 = a[:, 0].copy(), a[:, 1].copy()
        self._u0, self._u1 = u[:, 0].copy(), u[:, 1].copy()
        self._by_n: dict[int, tuple[np.ndarray, ...]] = {}
        self._last: tuple[int, tuple[np.ndarray, ...]] = (-1, ())
        b = a + u * ln[:, None]  # the edges' ends, for the crossing number of overlaps
        self._y1 = b[:, 1].copy()
        self._bx = b[:, 0] - a[:, 0]
        self._by = b[:, 1] - a[:, 1]
        self.bound_radius = float(np.max(np.hypot(*np.asarray(polygon.vertices).T)))
        # (10, E) for compiled kernels: start x, y, unit direction x, y, length, outward
        # normal x, y, end y, end minus start x, y
        rows = [a.T, u.T, ln[None], self.out.T, np.stack([self._y1, self._bx, self._by])]
        self.edges = np.ascontiguousarray(np.vstack(rows))

    def _full(self, n: int) -> tuple[np.ndarray, ...]:
        """The per-edge constants as (n, E) arrays (same-shape operands take numpy's fastest
        loops): a_x, a_y, u_x, u_y, length, the flat index of each row's first edge, outward
        normal x, y, end y, end - start x, y."""
        last = self._last  # one read: a pair that belongs together, even across threads
        if n == last[0]:  # the substeps of a push ask for one size again and again
            return last[1]
        size = 1 << max(n - 1, 0).bit_length()  # kept for powers of two, their first n rows
        full = self._by_n.get(size)
        if full is None:
            e = len(self.ln)
            cols = (self._a0, self._a1, self._u0, self._u1, self.ln)
            full = tuple(np.ascontiguousarray(np.broadcast_to(v, (size, e))) for v in cols)
            full += (np.arange(0, size * e, e),)
            cols = (self.out[:, 0], self.out[:, 1], self._y1, self._bx, self._by)
            full += tuple(np.ascontiguousarray(np.broadcast_to(v, (size, e))) for v in cols)
            self._by_n[size] = full
        sliced = tuple(v[:n] for v in full)
        self._last = (n, sliced)
        return sliced

    def closest(
        self, cx: np.ndarray, cy: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Nearest outline point (qx, qy), unit normal (mx, my) from it to c, distance."""
        q, m, dist = self.closest_rows(cx, cy)
        return q[0], q[1], m[0], m[1], dist

    def closest_rows(
        self, cx: np.ndarray, cy: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`closest` as rows: point (2, N), unit normal (2, N), distance (N,)."""
        a0, a1, u0, u1 = self._full(len(cx))[:4]
        gx, gy, tk, flat, dist = self._nearest(cx, cy)
        q = np.empty((2, len(cx)))
        np.multiply(tk, u0.ravel()[flat], out=q[0])
        q[0] += a0.ravel()[flat]
        np.multiply(tk, u1.ravel()[flat], out=q[1])
        q[1] += a1.ravel()[flat]
        m = np.empty((2, len(cx)))
        safe = dist > 1e-9
        if safe.all():
            inv = 1.0 / dist
            np.multiply(gx, inv, out=m[0])
            np.multiply(gy, inv, out=m[1])
        else:
            k = flat - self._full(len(cx))[5]
            inv = np.where(safe, 1.0 / np.where(safe, dist, 1.0), 0.0)
            m[0] = np.where(safe, gx * inv, self.out[k, 0])
            m[1] = np.where(safe, gy * inv, self.out[k, 1])
        return q, m, dist

    def _nearest(
        self, cx: np.ndarray, cy: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The offsets (gx, gy) of centres c from their nearest outline points, those points'
        parameters along their edges, their flat indices in (N, E) and the distances."""
        a0, a1, u0, u1, ln, first = self._full(len(cx))[:6]
        rx = cx[:, None] - a0
        ry = cy[:, None] - a1
        t = rx * u0
        t += ry * u1
        _clip(t, 0.0, ln, out=t)
        rx -= t * u0  # now the offsets from each edge's nearest point
        ry -= t * u1
        d2 = rx * rx
        d2 += ry * ry
        flat = d2.argmin(axis=1)
        flat += first
        dist = np.sqrt(d2.ravel()[flat])
        return rx.ravel()[flat], ry.ravel()[flat], t.ravel()[flat], flat, dist

    def lines_on_edges(
        self, cx: np.ndarray, cy: np.ndarray, dx: np.ndarray, dy: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Each line (N,) against each edge, (N, E) arrays: its start relative to the edge's
        first vertex (rx, ry), its direction (ddx, ddy), and the direction's component along
        the edge's outward normal (md: negative when the line approaches the face)."""
        a0, a1, _, _, _, _, o0, o1 = self._full(len(cx))[:8]
        e = len(self.ln)
        rx, ry = spread(cx, e), spread(cy, e)
        rx -= a0
        ry -= a1
        ddx, ddy = spread(dx, e), spread(dy, e)
        md = ddx * o0
        md += ddy * o1
        return rx, ry, ddx, ddy, md

    def first_touch(
        self,
        cx: np.ndarray,
        cy: np.ndarray,
        dx: np.ndarray,
        dy: np.ndarray,
        t_min: float | np.ndarray = -np.inf,
    ) -> np.ndarray:
        """Smallest t >= t_min at which the disc centred at c + t d comes to touch the outline
        (inf: never): a face (the centre at distance R from the edge's line, its foot inside
        the edge, approaching from outside) or a vertex. A disc already overlapping the
        object at t_min is not detected here (see :meth:`overlaps`)."""
        a0, a1, u0, u1, ln, _, o0, o1, _, _, _ = self._full(len(cx))
        rad = self.radius
        rx, ry, ddx, ddy, md = self.lines_on_edges(cx, cy, dx, dy)
        mr = rx * o0
        mr += ry * o1
        approaching = md < -1e-12
        tf = np.where(approaching, (rad - mr) / np.where(approaching, md, -1.0), np.inf)
        tfx = np.where(approaching, tf, 0.0)
        foot = (rx + tfx * ddx) * u0
        foot += (ry + tfx * ddy) * u1
        approaching &= foot >= 0.0
        approaching &= foot <= ln
        tf = np.where(approaching, tf, np.inf)
        b = rx * ddx
        b += ry * ddy
        rr = rx * rx
        rr += ry * ry
        rr -= rad * rad
        disc = b * b - rr
        tv = np.where(disc >= 0.0, -b - np.sqrt(np.maximum(disc, 0.0)), np.inf)
        if np.ndim(t_min) == 0:
            t_min = float(t_min)
        else:
            t_min = np.asarray(t_min, dtype=float).reshape(-1, 1)
        tf = np.where(tf >= t_min, tf, np.inf)
        tv = np.where(tv >= t_min, tv, np.inf)
        return np.minimum(tf.min(axis=1), tv.min(axis=1))

    def overlaps(self, cx: np.ndarray, cy: np.ndarray) -> np.ndarray:
        """Whether a disc centred at c overlaps the object (closer than R, or inside)."""
        dist = self._nearest(cx, cy)[4]
        _, y0, _, _, _, _, _, _, y1, bx, by = self._full(len(cx))
        # crossing number of a ray towards +x
        e = len(self.ln)
        py = spread(cy, e)
        straddle = (y0 <= py) != (y1 <= py)
        with np.errstate(divide="ignore", invalid="ignore"):
            py -= y0
            py *= bx
            py /= by
            py += self._a0  # the crossing's x
        straddle &= py > spread(cx, e)
        inside = np.bitwise_xor.reduce(straddle, axis=1)  # an odd number of crossings
        return inside | (dist < self.radius - 1e-9)


def spread(v: np.ndarray, e: int) -> np.ndarray:
    """(N,) values as an (N, e) array, each row one value repeated (a fresh array)."""
    return v.repeat(e).reshape(-1, e)
