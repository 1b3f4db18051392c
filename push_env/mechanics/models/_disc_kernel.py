"""The disc model's stroke (:meth:`push_env.mechanics.models.disc.DiscPushModel._after_touch`),
row by row for numba (compiled by :mod:`._kernels`, which documents the bit-for-bit rules)."""

from __future__ import annotations

import math

import numpy as np

from push_env.mechanics.models import _line_kernel

__all__ = ["after_touch_rows", "disc_rows"]

_EPS = 1e-12  # [-] as disc._EPS: a normal contact velocity below this cannot carry the push
_SAFE_DIST = 1e-9  # [m] as Outline.closest_rows: a nearer centre takes the edge's normal
_MIN_NORM = 1e-12  # [-] as _inputs._MIN_NORM: a shorter direction is rejected


def after_touch_rows(
    ux: np.ndarray,
    uy: np.ndarray,
    dx: np.ndarray,
    dy: np.ndarray,
    stroke: np.ndarray,
    edges: np.ndarray,
    rad: float,
    k: int,
    c2: float,
    mu: float,
    slide: float,
    slide_rotation: float,
    out: np.ndarray,
) -> None:  # pragma: no cover - compiled (the numpy twin is DiscPushModel._after_touch)
    """Row by row, DiscPushModel._after_touch's arithmetic in its order (see there)."""
    for i in range(ux.size):
        out[i, 0], out[i, 1], out[i, 2] = _after_touch_one(
            ux[i], uy[i], dx[i], dy[i], stroke[i], edges, rad, k, c2, mu, slide, slide_rotation
        )


def disc_rows(
    cx: np.ndarray,
    cy: np.ndarray,
    dx: np.ndarray,
    dy: np.ndarray,
    length: np.ndarray,
    edges: np.ndarray,
    geometry: np.ndarray,
    k: int,
    params: np.ndarray,
    out: np.ndarray,
) -> bool:  # pragma: no cover - compiled (the numpy twin is _LineModel.displacement)
    """DiscPushModel.displacement row by row: the direction normalized (``line_inputs``), the
    stroke, the disc's motion after first touch, zero where it does not push. ``geometry``:
    pusher radius, approach gap, bound radius [m]; ``params``: c^2, mu, slide, slide
    rotation. False (``out`` unfinished) where ``line_inputs`` would raise."""
    rad, gap, bound = geometry[0], geometry[1], geometry[2]
    c2, mu, slide, slide_rotation = params[0], params[1], params[2], params[3]
    for i in range(cx.size):
        if math.hypot(dx[i], dy[i]) < _MIN_NORM:
            return False
    for i in range(cx.size):
        dn = math.hypot(dx[i], dy[i])
        ux = dx[i] / dn
        uy = dy[i] / dn
        t, s, _ = _line_kernel._stroke_one(cx[i], cy[i], ux, uy, length[i], edges, rad, gap, bound)
        if s > 0.0:
            x, y = cx[i] + t * ux, cy[i] + t * uy
            out[i, 0], out[i, 1], out[i, 2] = _after_touch_one(
                x, y, ux, uy, s, edges, rad, k, c2, mu, slide, slide_rotation
            )
        else:
            out[i, 0] = out[i, 1] = out[i, 2] = 0.0
    return True


def _after_touch_one(
    u0: float,
    u1: float,
    d0: float,
    d1: float,
    stroke: float,
    edges: np.ndarray,
    rad: float,
    k: int,
    c2: float,
    mu: float,
    slide: float,
    slide_rotation: float,
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """One line's DiscPushModel._after_touch, its arithmetic in that order (see there)."""
    a0, a1, e0, e1, ln = edges[0], edges[1], edges[2], edges[3], edges[4]
    o0, o1 = edges[5], edges[6]
    ne = a0.size
    h = stroke / k
    tr0 = 0.0
    tr1 = 0.0
    tth = 0.0
    vx = 0.0
    vy = 0.0
    w = 0.0
    for step in range(k + 1):
        # Outline.closest_rows: the nearest outline point q, the normal m from it, dist
        best = 0
        bd2 = np.inf
        bgx = bgy = bt = 0.0
        for j in range(ne):
            rx = u0 - a0[j]
            ry = u1 - a1[j]
            t = rx * e0[j] + ry * e1[j]
            t = t if t > 0.0 else 0.0  # numpy's clip: max(t, 0) then min(., ln)
            t = t if t < ln[j] else ln[j]
            rx = rx - t * e0[j]
            ry = ry - t * e1[j]
            d2 = rx * rx + ry * ry
            if d2 < bd2 or j == 0:
                best, bd2, bgx, bgy, bt = j, d2, rx, ry, t
        dist = math.sqrt(bd2)
        q0 = bt * e0[best] + a0[best]
        q1 = bt * e1[best] + a1[best]
        if dist > _SAFE_DIST:
            inv = 1.0 / dist
            m0 = bgx * inv
            m1 = bgy * inv
        else:
            m0 = o0[best]
            m1 = o1[best]
        gap = dist - rad
        ct = math.cos(tth)
        st = math.sin(tth)
        if step == k:  # the last contact, then the slide after the pusher stops
            tr0 = tr0 + gap * (ct * m0 + (st * m1) * -1.0)
            tr1 = tr1 + gap * (ct * m1 + (st * m0) * 1.0)
            tr0 = tr0 + slide * (ct * vx + (st * vy) * -1.0)
            tr1 = tr1 + slide * (ct * vy + (st * vx) * 1.0)
            tth = tth + slide_rotation * w
            break
        u0 = u0 - gap * m0
        u1 = u1 - gap * m1
        tr0 = tr0 + gap * (ct * m0 + (st * m1) * -1.0)
        tr1 = tr1 + gap * (ct * m1 + (st * m0) * 1.0)
        # _twist at contact q with inward normal -m, pusher direction d
        nx = -m0
        ny = -m1
        xy = q0 * q1
        cx2 = c2 + q0 * q0
        ry2 = q1 * q1
        den = cx2 + ry2
        vx = (cx2 * d0 + xy * d1) / den
        vy = (xy * d0 + (c2 + ry2) * d1) / den
        fn = vx * nx + vy * ny
        ft = vy * nx - vx * ny
        sliding = (fn <= 0.0) or (abs(ft) > mu * fn)
        sign = 1.0 if ft >= 0.0 else -1.0
        fx = nx - sign * mu * ny
        fy = ny + sign * mu * nx
        sw = (q0 * fy - q1 * fx) / c2
        cvn = (fx - sw * q1) * nx + (fy + sw * q0) * ny
        dn = d0 * nx + d1 * ny
        lam = dn / cvn if cvn > _EPS else 0.0
        if sliding:
            vx = lam * fx
            vy = lam * fy
            w = lam * sw
        else:
            w = (q0 * vy - q1 * vx) / c2
        if dn <= 0.0:
            vx = 0.0
            vy = 0.0
            w = 0.0
        b0 = vx * h
        b1 = vy * h
        dth = w * h
        tr0 = tr0 + (ct * b0 + (st * b1) * -1.0)
        tr1 = tr1 + (ct * b1 + (st * b0) * 1.0)
        tth = tth + dth
        cth = math.cos(dth)
        sth = math.sin(dth)
        u0 = u0 + d0 * h
        u1 = u1 + d1 * h
        u0 = u0 - b0
        u1 = u1 - b1
        u0, u1 = cth * u0 + (sth * u1) * 1.0, cth * u1 + (sth * u0) * -1.0
        d0, d1 = cth * d0 + (sth * d1) * 1.0, cth * d1 + (sth * d0) * -1.0
    return tr0, tr1, tth
