"""A calibrated push model: a disc pusher on a polygon, quasi-static, with a post-push slide.

Pure numpy (no pymunk): the model the robust planners believe, and its identification from
recorded pushes (the pushes themselves are made in the world by ``calibrate/identify.py``).

What the plain models miss, and this one has:

- **The pusher is a disc** of radius ``pusher_radius``, not a point. It sweeps along its line
  until it first touches the object (a face or a vertex, whichever comes first) and then moves
  ``length`` further. At every substep the contact is the point of the outline nearest to the
  disc centre and the contact normal points from it to the centre, so the contact rolls along
  the face as the object turns (a disc on a face acts partly like a push through its centre).
- **The ellipsoidal limit surface** (docs/mechanics.md section 2) with an *effective* friction
  radius ``c`` and contact coefficient ``mu``, both fitted, because the world's joint-grid
  friction is not the ideal ellipsoid: sticking twists in closed form, sliding on the friction
  cone edge when the sticking force leaves the cone.
- **The slide after the pusher stops**: the object keeps its last twist for ``slide`` metres of
  translation and ``slide_rotation`` metres' worth of rotation (the object decelerates at about
  ``mu g``: ``v^2 / (2 mu g)`` = 6 mm at 0.2 m/s).

A table of any such model (:class:`push_env.mechanics.models.table.TabulatedModel`) gives the
same predictions some 20 times faster.

Conventions as in :mod:`push_env.mechanics.models`: pose ``[x, y, theta]`` of the object's
frame in the world; ``contact`` a point of the pusher-centre line and ``direction`` its unit
direction, both in the OBJECT frame; the disc centre starts ``pusher_radius + approach_gap`` behind
``contact`` (that is what the env does: ``contact`` is the planned contact on the believed
outline). ``length`` is the stroke past first contact.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from push_env.constants import APPROACH_GAP, CONTACT_FRICTION, PUSHER_RADIUS
from push_env.mechanics.frames import compose, wrap_angle_atan2
from push_env.mechanics.geometry import Polygon
from push_env.mechanics.models._inputs import (
    _prepare,
    check_substeps,
    line_inputs,
    pose_rows,
)
from push_env.mechanics.models._inputs import clip as _clip

__all__ = [
    "APPROACH_GAP",
    "CalibrationParams",
    "DiscPushModel",
    "NoMotion",
]

_EPS = 1e-12  # [-] a normal contact velocity below this cannot carry the push


@dataclass(frozen=True)
class CalibrationParams:
    """Parameters of :class:`DiscPushModel` (SI units). Defaults are the uncalibrated values."""

    friction_radius: float  # [m] c of the ellipsoidal limit surface (m_max = c f_max)
    contact_friction: float = CONTACT_FRICTION  # [-] pusher-object Coulomb coefficient
    slide: float = 0.0  # [m] translation after the pusher stops, per unit of final twist
    slide_rotation: float = 0.0  # [m] rotation after the pusher stops, per unit of final twist

    def __post_init__(self) -> None:
        for name in ("friction_radius", "contact_friction", "slide", "slide_rotation"):
            v = getattr(self, name)
            if not (isinstance(v, int | float | np.floating) and math.isfinite(v)):
                raise ValueError(f"{name} must be a finite number, got {v!r}")
        if self.friction_radius <= 0:
            raise ValueError(f"friction_radius must be positive, got {self.friction_radius!r}")
        if self.contact_friction < 0:
            raise ValueError(f"contact_friction must be >= 0, got {self.contact_friction!r}")

    @property
    def physical(self) -> np.ndarray:
        """The four physical parameters as a vector (what :func:`fit` optimizes)."""
        return np.array(
            [self.friction_radius, self.contact_friction, self.slide, self.slide_rotation]
        )

    def with_physical(self, x: ArrayLike) -> CalibrationParams:
        c, mu, sl, sr = (float(v) for v in np.asarray(x, dtype=float))
        return replace(self, friction_radius=c, contact_friction=mu, slide=sl, slide_rotation=sr)


class _Outline:
    """The polygon's edges, for vectorized nearest-point, first-touch and overlap queries."""

    def __init__(self, polygon: Polygon, pusher_radius: float) -> None:
        a = np.asarray(polygon.edge_starts, dtype=float)
        e = np.asarray(polygon.edge_ends, dtype=float) - a
        ln = np.hypot(e[:, 0], e[:, 1])
        u = e / ln[:, None]
        self.a, self.u, self.ln = a, u, ln
        self.out = np.stack([u[:, 1], -u[:, 0]], axis=1)  # outward normal of a CCW edge
        self.radius = float(pusher_radius)
        # contiguous per-edge columns: the queries broadcast them against N lines each call
        self._a0, self._a1 = a[:, 0].copy(), a[:, 1].copy()
        self._u0, self._u1 = u[:, 0].copy(), u[:, 1].copy()
        self._o0, self._o1 = self.out[:, 0].copy(), self.out[:, 1].copy()
        b = a + u * ln[:, None]  # the edges' ends, for the crossing number of overlaps
        self._y1 = b[:, 1].copy()
        self._bx = b[:, 0] - a[:, 0]
        self._by = b[:, 1] - a[:, 1]
        self.bound_radius = float(np.max(np.hypot(*np.asarray(polygon.vertices).T)))

    def closest(
        self, cx: np.ndarray, cy: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Nearest outline point (qx, qy), unit normal (mx, my) from it to c, distance."""
        gx, gy, tk, k, dist = self._nearest(cx, cy)
        qx = self._a0[k] + tk * self._u0[k]
        qy = self._a1[k] + tk * self._u1[k]
        mx, my = self._normal(gx, gy, k, dist)
        return qx, qy, mx, my, dist

    def _nearest(
        self, cx: np.ndarray, cy: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The nearest edge's offset (gx, gy) from its nearest point to c, that point's
        parameter along the edge, the edge and the distance (what :meth:`closest` builds on)."""
        u0, u1 = self._u0, self._u1
        rx = cx[:, None] - self._a0
        ry = cy[:, None] - self._a1
        t = rx * u0
        t += ry * u1
        _clip(t, 0.0, self.ln, out=t)
        rx -= t * u0  # rx, ry become gx, gy: the offset from the edge's nearest point
        ry -= t * u1
        d2 = rx * rx
        d2 += ry * ry
        k = d2.argmin(axis=1)
        flat = k + np.arange(0, d2.size, d2.shape[1])
        gx, gy, tk = rx.ravel()[flat], ry.ravel()[flat], t.ravel()[flat]
        dist = np.sqrt(d2.ravel()[flat])
        return gx, gy, tk, k, dist

    def _normal(
        self, gx: np.ndarray, gy: np.ndarray, k: np.ndarray, dist: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Unit normal from the nearest point to c (the edge's outward normal at distance 0)."""
        safe = dist > 1e-9
        if safe.all():
            inv = 1.0 / dist
            return gx * inv, gy * inv
        inv = np.where(safe, 1.0 / np.where(safe, dist, 1.0), 0.0)
        mx = np.where(safe, gx * inv, self._o0[k])
        my = np.where(safe, gy * inv, self._o1[k])
        return mx, my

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
        a, u, ln, out = self.a, self.u, self.ln, self.out
        rad = self.radius
        rx = cx[:, None] - a[:, 0]
        ry = cy[:, None] - a[:, 1]
        md = dx[:, None] * out[:, 0] + dy[:, None] * out[:, 1]
        mr = rx * out[:, 0] + ry * out[:, 1]
        approaching = md < -1e-12
        tf = np.where(approaching, (rad - mr) / np.where(approaching, md, -1.0), np.inf)
        tfx = np.where(approaching, tf, 0.0)
        foot = (rx + tfx * dx[:, None]) * u[:, 0] + (ry + tfx * dy[:, None]) * u[:, 1]
        tf = np.where(approaching & (foot >= 0.0) & (foot <= ln), tf, np.inf)
        b = rx * dx[:, None] + ry * dy[:, None]
        disc = b * b - (rx * rx + ry * ry - rad * rad)
        tv = np.where(disc >= 0.0, -b - np.sqrt(np.maximum(disc, 0.0)), np.inf)
        t_min = np.asarray(t_min, dtype=float).reshape(-1, 1)
        tf = np.where(tf >= t_min, tf, np.inf)
        tv = np.where(tv >= t_min, tv, np.inf)
        return np.minimum(tf.min(axis=1), tv.min(axis=1))

    def overlaps(self, cx: np.ndarray, cy: np.ndarray) -> np.ndarray:
        """Whether a disc centred at c overlaps the object (closer than R, or inside)."""
        dist = self._nearest(cx, cy)[4]
        # crossing number of a ray towards +x
        y0, y1 = self._a1, self._y1
        py = cy[:, None]
        straddle = (y0 <= py) != (y1 <= py)
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = self._a0 + (py - y0) * self._bx / self._by
        straddle &= xc > cx[:, None]
        inside = np.bitwise_xor.reduce(straddle, axis=1)  # an odd number of crossings
        return inside | (dist < self.radius - 1e-9)


class _LineModel:
    """Shared part of the disc-pusher models: the env's stroke logic and ``predict``.

    Subclasses implement ``_after_touch(ux, uy, dx, dy, stroke)``: the body displacement when
    the disc, touching the outline at centre u, moves ``stroke`` further along unit d.
    """

    polygon: Polygon
    pusher_radius: float
    approach_gap: float
    _outline: _Outline

    def predict(
        self,
        pose: ArrayLike,
        contact: ArrayLike,
        direction: ArrayLike,
        length: ArrayLike,
        normal: ArrayLike | None = None,
    ) -> np.ndarray:
        """Poses after the pushes: (N, 3), or (3,) when no input is batched.

        ``normal`` is accepted for the interface of :mod:`push_env.mechanics.models` and
        ignored: the contact normal comes from the geometry.
        """
        b = _prepare(pose, contact, direction, length, normalize=False)
        rel = self.displacement(b.rx, b.ry, b.dx, b.dy, b.length)
        out = compose(pose_rows(b), rel, wrap=wrap_angle_atan2)  # the calibration's bits
        return out if b.batched else out[0]

    def displacement(
        self, cx: ArrayLike, cy: ArrayLike, dx: ArrayLike, dy: ArrayLike, length: ArrayLike
    ) -> np.ndarray:
        """Pose of the object after the push in its frame before it, (N, 3).

        The disc starts ``pusher_radius + approach_gap`` behind c along d and strokes
        ``length`` past first touch; a start overlapping the object backs off and strokes to
        the planned end; a line that touches nothing within the stroke leaves the object.
        """
        cx, cy, dx, dy, length = line_inputs(cx, cy, dx, dy, length)
        t0, stroke = self._stroke(cx, cy, dx, dy, length)
        t0 = np.where(stroke > 0, t0, 0.0)
        rel = self._after_touch(cx + t0 * dx, cy + t0 * dy, dx, dy, stroke)
        rel[stroke <= 0] = 0.0
        return rel

    def _stroke(
        self, cx: np.ndarray, cy: np.ndarray, dx: np.ndarray, dy: np.ndarray, length: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """First touch t0 along each line and the stroke past it (0: no push), as the world
        does it: the disc sweeps from its start; if the start overlaps the object it backs
        off along the line until clear and strokes to the planned end."""
        t0, stroke, _ = self._stroke_overlap(cx, cy, dx, dy, length)
        return t0, stroke

    def _stroke_overlap(
        self, cx: np.ndarray, cy: np.ndarray, dx: np.ndarray, dy: np.ndarray, length: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`_stroke`, and whether each line's start overlaps the object."""
        o = self._outline
        t_start = -(self.pusher_radius + self.approach_gap)
        t0 = o.first_touch(cx, cy, dx, dy, t_start)
        overlap = o.overlaps(cx + t_start * dx, cy + t_start * dy)
        if overlap.any():
            back = 2.0 * (self.pusher_radius + self._bound_radius)
            rows = np.flatnonzero(overlap)
            t0[rows] = o.first_touch(cx[rows], cy[rows], dx[rows], dy[rows], t_start - back)
        reach = self.approach_gap + 2.0 * length
        touched = np.isfinite(t0) & (overlap | (t0 <= t_start + reach)) & (length > 0)
        stroke = np.where(overlap, t_start + self.approach_gap + length - t0, length)
        return t0, np.where(touched, np.maximum(stroke, 0.0), 0.0), overlap

    @property
    def _bound_radius(self) -> float:
        return self._outline.bound_radius

    def _after_touch(
        self, ux: np.ndarray, uy: np.ndarray, dx: np.ndarray, dy: np.ndarray, stroke: np.ndarray
    ) -> np.ndarray:
        raise NotImplementedError


@dataclass(frozen=True, eq=False)
class DiscPushModel(_LineModel):
    """Quasi-static push of a polygon by a disc: ellipsoidal limit surface, then a slide.

    Vectorized over a batch of pushes (poses, contacts, directions, lengths broadcast to N);
    integrated in ``substeps`` equal pieces of the stroke (explicit Euler on the twist, the
    disc kept on the outline by moving the body along the contact normal).
    """

    polygon: Polygon
    params: CalibrationParams
    pusher_radius: float = PUSHER_RADIUS
    approach_gap: float = APPROACH_GAP
    substeps: int = 24
    name: ClassVar[str] = "calibrated"
    _outline: _Outline = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.polygon, Polygon):
            raise ValueError(f"polygon must be a Polygon, got {self.polygon!r}")
        if not isinstance(self.params, CalibrationParams):
            raise ValueError(f"params must be CalibrationParams, got {self.params!r}")
        for name in ("pusher_radius", "approach_gap"):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and v >= 0):
                raise ValueError(f"{name} must be finite and >= 0, got {v!r}")
        check_substeps(self.substeps)
        object.__setattr__(self, "_outline", _Outline(self.polygon, self.pusher_radius))

    @classmethod
    def for_polygon(
        cls, polygon: Polygon, params: CalibrationParams | None = None, **kwargs: Any
    ) -> DiscPushModel:
        """The model of ``polygon``; default parameters: its own c, mu = 0.35, no slide."""
        if params is None:
            params = CalibrationParams(friction_radius=polygon.friction_radius)
        return cls(polygon, params, **kwargs)

    def with_params(self, params: CalibrationParams) -> DiscPushModel:
        return replace(self, params=params)

    def _after_touch(
        self, ux: np.ndarray, uy: np.ndarray, dx: np.ndarray, dy: np.ndarray, stroke: np.ndarray
    ) -> np.ndarray:
        p = self.params
        n = len(ux)
        rad = self.pusher_radius
        closest = self._outline.closest
        tx, ty, tth = np.zeros(n), np.zeros(n), np.zeros(n)
        k = int(self.substeps)
        h = stroke / k
        c2 = p.friction_radius**2
        mu = p.contact_friction
        vx = vy = w = np.zeros(n)
        for _ in range(k):
            qx, qy, mx, my, dist = closest(ux, uy)
            gap = dist - rad  # keep the disc on the outline: move the body along the normal
            ux = ux - gap * mx
            uy = uy - gap * my
            ct, st = np.cos(tth), np.sin(tth)
            tx += gap * (ct * mx - st * my)
            ty += gap * (st * mx + ct * my)
            vx, vy, w = _twist(qx, qy, -mx, -my, dx, dy, c2, mu)
            bx, by, dth = vx * h, vy * h, w * h  # the body's motion in its frame; the disc d h
            tx += ct * bx - st * by
            ty += st * bx + ct * by
            tth += dth
            cth, sth = np.cos(dth), np.sin(dth)
            px, py = ux + dx * h - bx, uy + dy * h - by
            ux, uy = cth * px + sth * py, -sth * px + cth * py
            dx, dy = cth * dx + sth * dy, -sth * dx + cth * dy
        _, _, mx, my, dist = closest(ux, uy)
        gap = dist - rad
        ct, st = np.cos(tth), np.sin(tth)
        tx += gap * (ct * mx - st * my)
        ty += gap * (st * mx + ct * my)
        # the slide after the pusher stops: along the last twist (per metre of pusher travel)
        tx += p.slide * (ct * vx - st * vy)
        ty += p.slide * (st * vx + ct * vy)
        tth = tth + p.slide_rotation * w
        return np.stack([tx, ty, tth], axis=1)


class NoMotion:
    """A model in which no push moves the object: the fallback of a residual table."""

    name = "no_motion"

    def displacement(
        self, cx: ArrayLike, cy: ArrayLike, dx: ArrayLike, dy: ArrayLike, length: ArrayLike
    ) -> np.ndarray:
        return np.zeros((np.size(cx), 3))


def _twist(
    rx: np.ndarray,
    ry: np.ndarray,
    nx: np.ndarray,
    ny: np.ndarray,
    dx: np.ndarray,
    dy: np.ndarray,
    c2: float,
    mu: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Body twist per unit pusher travel along d, contact at r with inward normal n.

    Sticking (docs/mechanics.md section 2) when its force lies in the friction cone; otherwise the
    force on the cone edge, scaled so the contact's normal velocity is the pusher's. No motion
    when the pusher leaves the face (d . n <= 0).
    """
    xy = rx * ry
    den = c2 + rx * rx + ry * ry
    vx = ((c2 + rx * rx) * dx + xy * dy) / den
    vy = (xy * dx + (c2 + ry * ry) * dy) / den
    # force direction of the ellipsoid = (vx, vy); cone test in the contact frame
    fn = vx * nx + vy * ny
    ft = vy * nx - vx * ny  # along t = n rotated +90 deg
    slide = (fn <= 0.0) | (np.abs(ft) > mu * fn)
    sign = np.where(ft >= 0.0, 1.0, -1.0)
    fx = nx - sign * mu * ny
    fy = ny + sign * mu * nx
    sw = (rx * fy - ry * fx) / c2
    cvn = (fx - sw * ry) * nx + (fy + sw * rx) * ny  # normal contact velocity of that twist
    dn = dx * nx + dy * ny
    lam = np.where(cvn > _EPS, dn / np.where(cvn > _EPS, cvn, 1.0), 0.0)
    vx = np.where(slide, lam * fx, vx)
    vy = np.where(slide, lam * fy, vy)
    w = np.where(slide, lam * sw, (rx * vy - ry * vx) / c2)
    away = dn <= 0.0
    if away.any():
        vx, vy, w = (np.where(away, 0.0, v) for v in (vx, vy, w))
    return vx, vy, w
