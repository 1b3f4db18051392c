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
from push_env.mechanics.models import _kernels
from push_env.mechanics.models._inputs import (
    _prepare,
    check_substeps,
    line_inputs,
    pose_rows,
)
from push_env.mechanics.models.outline import Outline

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


class _LineModel:
    """Shared part of the disc-pusher models: the env's stroke logic and ``predict``.

    Subclasses implement ``_after_touch(ux, uy, dx, dy, stroke)``: the body displacement when
    the disc, touching the outline at centre u, moves ``stroke`` further along unit d.
    """

    polygon: Polygon
    pusher_radius: float
    approach_gap: float
    _outline: Outline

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
        if len(cx) and _kernels.backend() == "numba":  # the same arithmetic, compiled
            rows = (np.ascontiguousarray(v, dtype=float) for v in (cx, cy, dx, dy, length))
            gap, bound = self.approach_gap, self._bound_radius
            return _kernels.stroke_overlap(*rows, o.edges, self.pusher_radius, gap, bound)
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
    _outline: Outline = field(init=False, repr=False)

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
        object.__setattr__(self, "_outline", Outline(self.polygon, self.pusher_radius))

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

    def displacement(
        self, cx: ArrayLike, cy: ArrayLike, dx: ArrayLike, dy: ArrayLike, length: ArrayLike
    ) -> np.ndarray:
        """As :meth:`_LineModel.displacement`; one compiled call on the numba backend."""
        if _kernels.backend() == "numba":  # the same arithmetic, compiled (bit for bit)
            rel = _kernels.disc_displacement(self, cx, cy, dx, dy, length)
            if rel is not None:
                return rel
        return super().displacement(cx, cy, dx, dy, length)

    def _after_touch(
        self, ux: np.ndarray, uy: np.ndarray, dx: np.ndarray, dy: np.ndarray, stroke: np.ndarray
    ) -> np.ndarray:
        p = self.params
        n = len(ux)
        rad = self.pusher_radius
        closest = self._outline.closest_rows
        k = int(self.substeps)
        c2 = p.friction_radius**2
        mu = p.contact_friction
        if n and _kernels.backend() == "numba":  # the same arithmetic, compiled (bit for bit)
            rows = (np.ascontiguousarray(v, dtype=float) for v in (ux, uy, dx, dy, stroke))
            return _kernels.after_touch(
                *rows, self._outline.edges, rad, k, (c2, mu, p.slide, p.slide_rotation)
            )
        h = stroke / k
        # as rows (x, y): the disc centre u and direction d, the body's displacement tr
        ud = np.empty((2, 2, n))
        ud[0, 0], ud[0, 1], ud[1, 0], ud[1, 1] = ux, uy, dx, dy
        u, d = ud[0], ud[1]
        tr, tth, b = np.zeros((2, n)), np.zeros(n), np.empty((2, n))
        vx = vy = w = np.zeros(n)
        for _ in range(k):
            q, m, dist = closest(u[0], u[1])
            gap = dist - rad  # keep the disc on the outline: move the body along the normal
            u -= gap * m
            ct, st = np.cos(tth), np.sin(tth)
            tr += gap * _rotate(m, ct, st)
            nm = -m
            vx, vy, w = _twist(q[0], q[1], nm[0], nm[1], d[0], d[1], c2, mu)
            np.multiply(vx, h, out=b[0])  # the body's motion in its frame; the disc d h
            np.multiply(vy, h, out=b[1])
            dth = w * h
            tr += _rotate(b, ct, st)
            tth += dth
            cth, sth = np.cos(dth), np.sin(dth)
            u += d * h
            u -= b
            ud[:] = cth * ud + (sth * ud[:, ::-1]) * _BACK  # u and d turned by -dth
        _, m, dist = closest(u[0], u[1])
        gap = dist - rad
        ct, st = np.cos(tth), np.sin(tth)
        tr += gap * _rotate(m, ct, st)
        # the slide after the pusher stops: along the last twist (per metre of pusher travel)
        tr += p.slide * _rotate(np.stack([vx, vy]), ct, st)
        tth = tth + p.slide_rotation * w
        return np.stack([tr[0], tr[1], tth], axis=1)


# v (2, N) turned by +theta is c v + s (-vy, vx), by -theta c v + s (vy, -vx): the signs
_FORTH = np.array([[-1.0], [1.0]])
_BACK = -_FORTH


def _rotate(v: np.ndarray, c: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Rows v (2, N) turned by the angles of cosines c and sines s: (c vx - s vy, s vx + c vy),
    each element's arithmetic as written there."""
    return c * v + (s * v[::-1]) * _FORTH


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
    cx2 = c2 + rx * rx
    ry2 = ry * ry
    den = cx2 + ry2
    vx = (cx2 * dx + xy * dy) / den
    vy = (xy * dx + (c2 + ry2) * dy) / den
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
