"""A calibrated push model: a disc pusher on a polygon, quasi-static, with a post-push slide.

Pure numpy (no pymunk): the model the robust planners believe, and its identification from
recorded pushes (the pushes themselves are made in the world by ``baselines/identify.py``).

What the plain models miss, and this one has (issue 6):

- **The pusher is a disc** of radius ``pusher_radius``, not a point. It sweeps along its line
  until it first touches the object (a face or a vertex, whichever comes first) and then moves
  ``length`` further. At every substep the contact is the point of the outline nearest to the
  disc centre and the contact normal points from it to the centre, so the contact rolls along
  the face as the object turns (a disc on a face acts partly like a push through its centre).
- **The ellipsoidal limit surface** (mechanics.md section 2) with an *effective* friction
  radius ``c`` and contact coefficient ``mu``, both fitted, because the world's joint-grid
  friction is not the ideal ellipsoid: sticking twists in closed form, sliding on the friction
  cone edge when the sticking force leaves the cone.
- **The slide after the pusher stops**: the object keeps its last twist for ``slide`` metres of
  translation and ``slide_rotation`` metres' worth of rotation (the object decelerates at about
  ``mu g``: ``v^2 / (2 mu g)`` = 6 mm at 0.2 m/s).
- **A table** (:class:`TabulatedModel`) of any such model, or of the world itself, over the
  pusher lines a planner uses, interpolated: the same predictions some 20 times faster.

Conventions as in :mod:`push_env.mechanics.models`: pose ``[x, y, theta]`` of the object's frame
in the
world; ``contact`` a point of the pusher-centre line and ``direction`` its unit direction, both
in the OBJECT frame; the disc centre starts ``pusher_radius + approach_gap`` behind
``contact`` (that is what the env does: ``contact`` is the planned contact on the believed
outline). ``length`` is the stroke past first contact.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field, replace
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from push_env.constants import CONTACT_FRICTION, PUSHER_RADIUS
from push_env.mechanics.geometry import Polygon

__all__ = [
    "APPROACH_GAP",
    "CalibrationParams",
    "DiscPushModel",
    "NoMotion",
    "TabulatedModel",
]

APPROACH_GAP = 0.02  # [m] the env's pusher starts this far outside the planned contact (world)
NODE_LEAD = 0.03  # [m] a table node's disc starts this far before touching a face head-on
TOUCH_TOLERANCE = 2e-3  # [m] a concave table cell serves a line if they touch this close
_EPS = 1e-12


def _line_inputs(
    cx: ArrayLike, cy: ArrayLike, dx: ArrayLike, dy: ArrayLike, length: ArrayLike
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Pusher lines as flat float arrays, the direction normalized, the length broadcast."""
    cx, cy, dx, dy = (np.asarray(v, dtype=float).reshape(-1) for v in (cx, cy, dx, dy))
    length = np.broadcast_to(np.asarray(length, dtype=float), cx.shape)
    dn = np.hypot(dx, dy)
    if np.any(dn < _EPS):
        raise ValueError("direction must be a non-zero vector")
    return cx, cy, dx / dn, dy / dn, length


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

    def closest(
        self, cx: np.ndarray, cy: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Nearest outline point (qx, qy), unit normal (mx, my) from it to c, distance."""
        a, u, ln, out = self.a, self.u, self.ln, self.out
        rx = cx[:, None] - a[:, 0]
        ry = cy[:, None] - a[:, 1]
        t = np.clip(rx * u[:, 0] + ry * u[:, 1], 0.0, ln)
        gx = rx - t * u[:, 0]
        gy = ry - t * u[:, 1]
        d2 = gx * gx + gy * gy
        k = np.argmin(d2, axis=1)
        rows = np.arange(len(cx))
        gx, gy, tk = gx[rows, k], gy[rows, k], t[rows, k]
        dist = np.sqrt(d2[rows, k])
        qx = a[k, 0] + tk * u[k, 0]
        qy = a[k, 1] + tk * u[k, 1]
        safe = dist > 1e-9
        inv = np.where(safe, 1.0 / np.where(safe, dist, 1.0), 0.0)
        mx = np.where(safe, gx * inv, out[k, 0])
        my = np.where(safe, gy * inv, out[k, 1])
        return qx, qy, mx, my, dist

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
        dist = self.closest(cx, cy)[4]
        a, b = self.a, self.a + self.u * self.ln[:, None]
        # crossing number of a ray towards +x
        y0, y1 = a[:, 1], b[:, 1]
        py = cy[:, None]
        straddle = (y0 <= py) != (y1 <= py)
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = a[:, 0] + (py - y0) * (b[:, 0] - a[:, 0]) / (y1 - y0)
        inside = (straddle & (xc > cx[:, None])).sum(axis=1) % 2 == 1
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

        ``normal`` is accepted for the interface of :mod:`push_env.mechanics.models` and ignored:
        the
        contact normal comes from the geometry.
        """
        pose_a, c, d, ln, batched = _broadcast(pose, contact, direction, length)
        rel = self.displacement(c[:, 0], c[:, 1], d[:, 0], d[:, 1], ln)
        out = _compose(pose_a, rel)
        return out if batched else out[0]

    def displacement(
        self, cx: ArrayLike, cy: ArrayLike, dx: ArrayLike, dy: ArrayLike, length: ArrayLike
    ) -> np.ndarray:
        """Pose of the object after the push in its frame before it, (N, 3).

        The disc starts ``pusher_radius + approach_gap`` behind c along d and strokes
        ``length`` past first touch; a start overlapping the object backs off and strokes to
        the planned end; a line that touches nothing within the stroke leaves the object.
        """
        cx, cy, dx, dy, length = _line_inputs(cx, cy, dx, dy, length)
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
        return t0, np.where(touched, np.maximum(stroke, 0.0), 0.0)

    @property
    def _bound_radius(self) -> float:
        return float(np.max(np.hypot(*np.asarray(self.polygon.vertices).T)))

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
        if not isinstance(self.substeps, int | np.integer) or self.substeps < 1:
            raise ValueError(f"substeps must be a positive integer, got {self.substeps!r}")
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


@dataclass(frozen=True, eq=False)
class TabulatedModel(_LineModel):
    """A disc-pusher model read from a table over pusher lines, for fast planning.

    A line is indexed by where it crosses the first edge it enters (the edge extended by
    ``extension`` beyond both vertices, so that lines grazing a corner are covered) and by its
    angle to that edge's inward normal (within ``max_angle``). For each node of that grid the
    table holds where along the line the disc first touches (relative to the crossing) and,
    for each stroke in ``lengths``, the body displacement; it is interpolated (bilinearly in
    position and angle, linearly in stroke). Nodes sit at both vertices of every edge, so no
    cell straddles a corner. Lines outside the table (steeper, or crossing no edge) and
    cells with a node that never touches are computed by ``fallback``.

    Build it with :meth:`build` from any ``fn(ux, uy, dx, dy, stroke) -> (N, 3)``: the
    displacement when the disc, touching the outline with its centre at u, strokes on along d.
    """

    polygon: Polygon
    table: np.ndarray  # (nodes, angles, lengths, 3) body displacements
    touch: np.ndarray  # (nodes, angles) first touch along the line from the crossing [m]
    edge_nodes: tuple[int, ...]  # nodes per edge, extension included
    edge_offset: tuple[int, ...]  # nodes before each edge's first vertex (the extension)
    max_angle: float  # [rad]
    lengths: tuple[float, ...]  # [m] stroke nodes, evenly spaced from 0
    fallback: _LineModel | None = None
    pusher_radius: float = PUSHER_RADIUS
    approach_gap: float = APPROACH_GAP
    name: ClassVar[str] = "tabulated"
    _outline: _Outline = field(init=False, repr=False)
    _flat: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        nodes = int(sum(self.edge_nodes))
        table = np.asarray(self.table, dtype=float)
        touch = np.asarray(self.touch, dtype=float)
        if table.ndim != 4 or table.shape[0] != nodes or table.shape[2] != len(self.lengths):
            raise ValueError(
                f"table must have shape ({nodes}, angles, {len(self.lengths)}, 3), "
                f"got {table.shape}"
            )
        if touch.shape != table.shape[:2]:
            raise ValueError(f"touch must have shape {table.shape[:2]}, got {touch.shape}")
        if len(self.edge_nodes) != len(self.polygon.vertices):
            raise ValueError(f"edge_nodes must give one count per edge, got {self.edge_nodes}")
        object.__setattr__(self, "table", table)
        object.__setattr__(self, "touch", touch)
        object.__setattr__(self, "_outline", _Outline(self.polygon, self.pusher_radius))
        object.__setattr__(self, "_flat", table.reshape(-1, 3))

    @classmethod
    def build(
        cls,
        polygon: Polygon,
        fn: Any,
        *,
        spacing: float = 0.01,
        max_angle: float = math.radians(20.0),
        n_angles: int = 41,
        lengths: ArrayLike = (0.0, 0.03, 0.06, 0.09, 0.12, 0.15, 0.18, 0.21),
        extension: float | None = None,
        fallback: _LineModel | None = None,
        pusher_radius: float = PUSHER_RADIUS,
        approach_gap: float = APPROACH_GAP,
    ) -> TabulatedModel:
        """Evaluate ``fn`` on the table's nodes (one batched call) and wrap the result.

        ``extension`` defaults to 1.1 pusher radii: beyond it a line within ``max_angle`` of
        the normal cannot touch the edge's vertex.
        """
        if not (math.isfinite(spacing) and spacing > 0):
            raise ValueError(f"spacing must be positive, got {spacing!r}")
        if not (0 < max_angle < math.pi / 2):
            raise ValueError(f"max_angle must be in (0, pi/2), got {max_angle!r}")
        if int(n_angles) != n_angles or n_angles < 2:
            raise ValueError(f"n_angles must be an integer >= 2, got {n_angles!r}")
        ls = np.asarray(lengths, dtype=float)
        if ls.ndim != 1 or len(ls) < 2 or ls[0] != 0 or not np.allclose(np.diff(ls), ls[1]):
            raise ValueError(f"lengths must be evenly spaced from 0, got {lengths!r}")
        ext = 1.1 * pusher_radius if extension is None else float(extension)
        if not (math.isfinite(ext) and ext >= 0):
            raise ValueError(f"extension must be finite and >= 0, got {extension!r}")
        outline = _Outline(polygon, pusher_radius)
        counts, offsets, pts, nin = [], [], [], []
        for k, ln in enumerate(outline.ln):
            m = max(1, int(math.ceil(ln / spacing)))
            h = ln / m
            q = int(math.ceil(ext / h - 1e-9)) if ext > 0 else 0
            f = (np.arange(m + 1 + 2 * q) - q) * h
            counts.append(len(f))
            offsets.append(q)
            pts.append(outline.a[k] + f[:, None] * outline.u[k])
            nin.append(np.repeat(-outline.out[k][None], len(f), axis=0))
        p, nn = np.concatenate(pts), np.concatenate(nin)
        psi = np.linspace(-max_angle, max_angle, int(n_angles))
        cp, sp = np.cos(psi), np.sin(psi)
        dx = (nn[:, None, 0] * cp - nn[:, None, 1] * sp).ravel()
        dy = (nn[:, None, 0] * sp + nn[:, None, 1] * cp).ravel()
        px = np.repeat(p[:, 0], len(psi))
        py = np.repeat(p[:, 1], len(psi))
        # each node's disc starts just before the crossing (as a planner's push does), so a
        # concave outline's other parts behind it do not count; overlapping there: no node
        t_node = np.repeat(-(pusher_radius / cp + NODE_LEAD)[None], len(p), axis=0).ravel()
        t0 = outline.first_touch(px, py, dx, dy, t_node)
        t0[outline.overlaps(px + t_node * dx, py + t_node * dy)] = np.nan
        touch = t0.reshape(len(p), len(psi))
        hit = np.isfinite(t0)
        nl = len(ls)
        rep = np.repeat(np.flatnonzero(hit), nl)
        st = np.tile(ls, int(hit.sum()))
        rel = np.zeros((len(px), nl, 3))
        if rep.size:
            tt = t0[rep]
            out = np.asarray(
                fn(px[rep] + tt * dx[rep], py[rep] + tt * dy[rep], dx[rep], dy[rep], st),
                dtype=float,
            )
            rel[hit] = out.reshape(-1, nl, 3)
        rel[:, 0, :] = 0.0  # no stroke, no motion
        return cls(
            polygon,
            rel.reshape(len(p), len(psi), nl, 3),
            touch,
            tuple(counts),
            tuple(offsets),
            float(max_angle),
            tuple(float(v) for v in ls),
            fallback,
            pusher_radius,
            approach_gap,
        )

    def _locate(
        self, cx: np.ndarray, cy: np.ndarray, dx: np.ndarray, dy: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """First extended edge each line enters within the table's angles: edge (-1: none),
        line parameter of the crossing, fractional node index along the edge, angle [rad]."""
        o = self._outline
        counts = np.asarray(self.edge_nodes)
        offs = np.asarray(self.edge_offset)
        seg = (counts - 1 - 2 * offs).astype(float)  # intervals between the two vertices
        rx = cx[:, None] - o.a[:, 0]
        ry = cy[:, None] - o.a[:, 1]
        md = dx[:, None] * o.out[:, 0] + dy[:, None] * o.out[:, 1]
        cos_psi = -md  # d . inward normal
        sin_psi = -(dy[:, None] * o.out[:, 0] - dx[:, None] * o.out[:, 1])
        ok = cos_psi > math.cos(self.max_angle) - 1e-12
        t = -(rx * o.out[:, 0] + ry * o.out[:, 1]) / np.where(ok, md, -1.0)
        f = (rx + t * dx[:, None]) * o.u[:, 0] + (ry + t * dy[:, None]) * o.u[:, 1]
        fi = f / o.ln * seg + offs  # fractional node index on the edge
        ok &= (fi >= 0.0) & (fi <= counts - 1)
        if not self.polygon.is_convex:  # the first crossing ahead of the disc's start
            lead = self.pusher_radius / np.maximum(cos_psi, 1e-3) + NODE_LEAD
            ok &= t - lead >= -(self.pusher_radius + self.approach_gap) - NODE_LEAD
        t = np.where(ok, t, np.inf)
        k = np.argmin(t, axis=1)
        rows = np.arange(len(cx))
        tk = t[rows, k]
        edge = np.where(np.isfinite(tk), k, -1)
        psi = np.arctan2(sin_psi[rows, k], cos_psi[rows, k])
        return edge, tk, fi[rows, k], psi

    def displacement(
        self, cx: ArrayLike, cy: ArrayLike, dx: ArrayLike, dy: ArrayLike, length: ArrayLike
    ) -> np.ndarray:
        """As :meth:`_LineModel.displacement`, with the first touch read from the table."""
        cx, cy, dx, dy, length = _line_inputs(cx, cy, dx, dy, length)
        n = len(cx)
        edge, t_cross, fi, psi = self._locate(cx, cy, dx, dy)
        ok = edge >= 0
        rows = np.flatnonzero(ok)
        e = edge[rows]
        counts = np.asarray(self.edge_nodes)
        first = np.concatenate([[0], np.cumsum(counts)[:-1]])
        f = np.minimum(fi[rows], counts[e] - 1 - 1e-9)
        i0 = np.floor(f).astype(int)
        wf = f - i0
        i0 += first[e]
        na = self.touch.shape[1]
        pa = np.clip(
            (psi[rows] + self.max_angle) / (2 * self.max_angle) * (na - 1), 0.0, na - 1 - 1e-9
        )
        j0 = np.floor(pa).astype(int)
        wp = pa - j0
        corners = [
            (0, 0, (1 - wf) * (1 - wp)),
            (0, 1, (1 - wf) * wp),
            (1, 0, wf * (1 - wp)),
            (1, 1, wf * wp),
        ]
        tau = np.zeros(len(rows))
        for a, b, wgt in corners:
            node = self.touch[i0 + a, j0 + b]
            tau += np.where(wgt > 0, wgt * np.where(np.isfinite(node), node, 0.0), 0.0)
            tau[(wgt > 0) & ~np.isfinite(node)] = np.inf
        good = np.isfinite(tau)  # a corner node that never touches: leave it to the fallback
        t0 = np.full(n, np.inf)
        t0[rows] = np.where(good, t_cross[rows] + tau, np.inf)
        ok[rows[~good]] = False
        if self.polygon.is_convex:
            t_start = -(self.pusher_radius + self.approach_gap)
            overlap = t0 < t_start
            stroke = np.where(overlap, t_start + self.approach_gap + length - t0, length)
            stroke = np.clip(stroke, 0.0, None)
        else:  # a line may touch a concave outline in several places: check the touch
            exact, stroke = self._stroke(cx, cy, dx, dy, length)
            with np.errstate(invalid="ignore"):
                ok &= np.abs(t0 - exact) < TOUCH_TOLERANCE
        ok &= stroke <= self.lengths[-1]
        rel = np.zeros((n, 3))
        sel = np.flatnonzero(ok)
        if sel.size:
            keep = ok[rows]
            nl = len(self.lengths)
            li = np.minimum(stroke[sel] / self.lengths[1], nl - 1 - 1e-9)
            k0 = np.floor(li).astype(int)
            wl = li - k0
            base = (i0[keep] * na + j0[keep]) * nl + k0
            out = np.zeros((sel.size, 3))
            flat = self._flat
            for a, b, wgt in corners:
                w2 = wgt[keep]
                idx = base + (a * na + b) * nl
                out += (w2 * (1 - wl))[:, None] * flat[idx]
                out += (w2 * wl)[:, None] * flat[idx + 1]
            rel[sel] = out
        bad = np.flatnonzero(~ok & (length > 0))
        if bad.size:
            if self.fallback is None:
                raise ValueError(
                    f"{bad.size} pushes lie outside the table (angle beyond "
                    f"{self.max_angle:.3f} rad, stroke beyond {self.lengths[-1]} m, or no edge) "
                    "and there is no fallback model"
                )
            rel[bad] = self.fallback.displacement(cx[bad], cy[bad], dx[bad], dy[bad], length[bad])
        return rel

    def _after_touch(
        self, ux: np.ndarray, uy: np.ndarray, dx: np.ndarray, dy: np.ndarray, stroke: np.ndarray
    ) -> np.ndarray:
        return self.displacement(ux, uy, dx, dy, stroke)

    def save(self, path: str, dtype: Any = np.float32, **meta: Any) -> None:
        """Write the table (displacements as ``dtype``; float16 suits a residual of a few
        millimetres) and JSON-able ``meta`` to an ``.npz`` file."""
        np.savez_compressed(
            path,
            table=self.table.astype(dtype),
            touch=self.touch,
            edge_nodes=np.asarray(self.edge_nodes),
            edge_offset=np.asarray(self.edge_offset),
            max_angle=self.max_angle,
            lengths=np.asarray(self.lengths),
            vertices=np.asarray(self.polygon.vertices),
            geometry=np.array([self.pusher_radius, self.approach_gap]),
            meta=json.dumps(meta),
        )

    @classmethod
    def load(
        cls, path: str, polygon: Polygon, fallback: _LineModel | None = None
    ) -> TabulatedModel:
        """Read a table written by :meth:`save`; ValueError if it is of another polygon."""
        with np.load(path) as z:
            if z["vertices"].shape != polygon.vertices.shape or not np.allclose(
                z["vertices"], polygon.vertices, atol=1e-12
            ):
                raise ValueError(f"table {path!r} was built for another polygon")
            radius, gap = (float(v) for v in z["geometry"])
            return cls(
                polygon,
                z["table"].astype(float),
                z["touch"],
                tuple(int(v) for v in z["edge_nodes"]),
                tuple(int(v) for v in z["edge_offset"]),
                float(z["max_angle"]),
                tuple(float(v) for v in z["lengths"]),
                fallback,
                radius,
                gap,
            )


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

    Sticking (mechanics.md section 2) when its force lies in the friction cone; otherwise the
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


def _broadcast(
    pose: ArrayLike, contact: ArrayLike, direction: ArrayLike, length: ArrayLike
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, bool]:
    """Validated (N, 3), (N, 2), (N, 2), (N,) arrays and whether any input was batched."""
    arrays = []
    for label, value, width in (
        ("pose", pose, 3),
        ("contact", contact, 2),
        ("direction", direction, 2),
    ):
        arr = np.asarray(value, dtype=float)
        if arr.ndim not in (1, 2) or arr.shape[-1] != width:
            raise ValueError(f"{label} must have shape ({width},) or (N, {width}), got {arr.shape}")
        arrays.append(arr)
    ln = np.asarray(length, dtype=float)
    if ln.ndim > 1:
        raise ValueError(f"length must be a scalar or have shape (N,), got {ln.shape}")
    sizes = [a.shape[0] for a in arrays if a.ndim == 2] + ([ln.shape[0]] if ln.ndim else [])
    n = max(sizes, default=1)
    if any(m not in (1, n) for m in sizes):
        raise ValueError(f"inputs have mismatched batch sizes {sizes}")
    out = [np.broadcast_to(a if a.ndim == 2 else a[None], (n, a.shape[-1])) for a in arrays]
    ln = np.broadcast_to(ln, (n,))
    for label, a in zip(("pose", "contact", "direction", "length"), (*out, ln), strict=True):
        if not np.all(np.isfinite(a)):
            raise ValueError(f"non-finite value in {label}")
    if np.any(ln < 0):
        raise ValueError(f"length must be >= 0, got min {ln.min()}")
    return out[0], out[1], out[2], np.ascontiguousarray(ln), bool(sizes)


def _compose(pose: np.ndarray, rel: np.ndarray) -> np.ndarray:
    """World poses of body-frame displacements ``rel`` from ``pose`` (both (N, 3))."""
    c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
    out = np.empty_like(rel)
    out[:, 0] = pose[:, 0] + c * rel[:, 0] - s * rel[:, 1]
    out[:, 1] = pose[:, 1] + s * rel[:, 0] + c * rel[:, 1]
    out[:, 2] = np.angle(np.exp(1j * (pose[:, 2] + rel[:, 2])))
    return out
