"""The quasi-static ellipsoidal limit surface with a motion cone (docs/mechanics.md section 2).

Conventions in :mod:`push_env.mechanics.models`. As for the paper model, ``_scalar`` (pure
Python) serves unbatched calls (the belief update), the rare candidates that lose contact
mid-push in a batch, and ``predict_one``, the reference of ``predict_loop``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike

from push_env.constants import CONTACT_FRICTION
from push_env.mechanics.frames import wrap_angle
from push_env.mechanics.models._inputs import (
    _prepare,
    _scalar_inputs,
    _to_world,
    _unchanged,
    check_substeps,
)

__all__ = ["LimitSurfaceModel", "square_friction_radius"]

_TINY = 1e-300  # keeps a ratio's sign when its denominator is <= 0 (never reached in the cone)


def square_friction_radius(side: float) -> float:
    """Mean distance from the centre over a uniform square of ``side`` (c = m_max / f_max).

    Source: docs/mechanics.md section 2, c = a/6 (sqrt(2) + ln(1 + sqrt(2))) = 0.38260 a.
    """
    return side / 6.0 * (math.sqrt(2.0) + math.log1p(math.sqrt(2.0)))


@dataclass(frozen=True)
class LimitSurfaceModel:
    """Quasi-static ellipsoidal limit surface with a motion cone (docs/mechanics.md section 2).

    Integrated in ``substeps`` equal pieces of the push. In each piece, in the frame of the face
    (inward normal n, tangent t = n rotated +90 deg) with the contact at r = a n + s t:

    - the sticking force is f = A(r)^-1 vp (the closed form of docs/mechanics.md; A maps a force to
      the contact-point velocity of its twist). ``vp`` is inside the motion cone exactly when
      f is inside the friction cone, |f_t| <= mu f_n; otherwise the force sits on the nearer
      cone edge (the sign of f_t) and the twist is scaled so its contact velocity has normal
      component vp.n, the contact sliding along the face by the tangential difference.
    - the twist is held constant over the piece (explicit Euler): the body turns by w and the
      contact slides by ds. The body-frame push direction q is turned by q <- q (1 - i w), i.e.
      by atan(w) = w - w^3/3, and the piece length rescaled by 1 / (1 + w^2/2) for the growth
      of |q| (errors O(w^3) and O(w^4) per piece, far below Euler's O(h^2)).
    - the pose is recovered from the kept contact: G = (pusher point) - R(theta) r, so the
      contact point moves exactly with the pusher and never drifts off the face (integrating
      the twist by an SE(2) exponential agrees to O(h) and converges to the same answer).

    If vp.n <= 0 the pusher leaves the face and the object does not move (also mid-push: the
    object then keeps the pose reached when contact was lost). The face is treated as an
    infinite line (the contact may slide past a vertex). While vp.n > 0 the chosen force always
    has a positive normal contact velocity (c^2 + s^2 - a s g > 0: it is linear in g and positive
    at g = 0 and at the sticking ratio), so the sliding twist is well defined for any geometry.
    """

    friction_radius: float
    contact_friction: float = CONTACT_FRICTION
    substeps: int = 20
    name: ClassVar[str] = "limit_surface"

    def __post_init__(self) -> None:
        c = self.friction_radius
        if not (isinstance(c, (int, float, np.floating)) and math.isfinite(c) and c > 0):
            raise ValueError(f"friction_radius must be a positive finite number, got {c!r}")
        mu = self.contact_friction
        if not (isinstance(mu, (int, float, np.floating)) and math.isfinite(mu) and mu >= 0):
            raise ValueError(f"contact_friction must be finite and >= 0, got {mu!r}")
        check_substeps(self.substeps)

    def predict(
        self,
        pose: ArrayLike,
        contact: ArrayLike,
        direction: ArrayLike,
        length: ArrayLike,
        normal: ArrayLike | None = None,
    ) -> np.ndarray:
        """Poses after the pushes. ``normal``: inward face normal(s), default ``direction``."""
        b = _prepare(pose, contact, direction, length, normal)
        if not b.batched:  # one push: the scalar path is faster than numpy on length-1 arrays
            vals = [float(v[0]) for v in (b.rx, b.ry, b.dx, b.dy, b.nx, b.ny)]
            return np.array(self._scalar(b.px, b.py, b.th, *vals, b.length, normal is None))
        if isinstance(b.length, float) and b.length == 0.0:
            return _unchanged(b)
        c = float(self.friction_radius)
        c2 = c * c
        mu = float(self.contact_friction)
        k = int(self.substeps)
        n = b.n
        rx, ry, dx, dy, nx, ny = b.rx, b.ry, b.dx, b.dy, b.nx, b.ny
        mul, add, sub, div = np.multiply, np.add, np.subtract, np.divide
        a = mul(rx, nx)
        a += mul(ry, ny)  # contact: normal coordinate r.n (fixed) ...
        s = mul(ry, nx)
        s -= mul(rx, ny)  # ... and tangential coordinate r.t (slides)
        along = normal is None  # pushing along the normal: q = (1, 0) exactly
        if along:
            cp0, sp0 = None, None
            cp, sp = np.ones(n), np.zeros(n)
            moving = np.ones(n, dtype=bool)
        else:
            cp0 = mul(dx, nx)
            cp0 += mul(dy, ny)  # push direction in the face frame, unit at the start
            sp0 = mul(dy, nx)
            sp0 -= mul(dx, ny)
            moving = cp0 > 0.0
            cp, sp = cp0.copy(), sp0.copy()
        if not isinstance(b.length, float):
            moving &= b.length > 0.0
        # hv: this piece's push length over |q|; the formulas below are of degree 1 in q
        if isinstance(b.length, float) and along:
            hv = np.full(n, b.length / k)
        else:
            hv = np.where(moving, b.length / k, 0.0)
        kk = mul(a, a)
        kk += c2
        as_, s2c, num, den, g, den2, inv, w, tmp, t2 = (np.empty(n) for _ in range(10))
        track = k > 1
        cmin = np.full(n, np.inf)
        lo, hi, tiny = np.full(n, -mu), np.full(n, mu), np.full(n, _TINY)  # full: faster
        c2a, half, one = np.array(c2), np.array(0.5), np.array(1.0)
        maximum, minimum, square = np.maximum, np.minimum, np.square
        # In contact every quantity below is finite; a candidate that loses contact mid-push is
        # redone by the scalar path, so its (possibly non-finite) lanes must not warn.
        with np.errstate(all="ignore"):
            for step in range(k):
                mul(a, s, as_)
                square(s, s2c)
                add(s2c, c2a, s2c)  # c^2 + s^2
                mul(as_, cp, num)
                mul(s2c, sp, tmp)
                add(num, tmp, num)  # D f_t of the sticking force
                mul(kk, cp, den)
                mul(as_, sp, tmp)
                add(den, tmp, den)  # D f_n of the sticking force
                maximum(den, tiny, out=g)
                div(num, g, g)
                minimum(g, hi, out=g)
                maximum(g, lo, out=g)  # f_t / f_n, clipped to the friction cone
                mul(as_, g, den2)
                sub(s2c, den2, den2)  # c^2 * normal contact velocity of the force (1, g)
                div(hv, den2, inv)
                mul(a, g, w)
                sub(w, s, w)
                mul(w, cp, w)
                mul(w, inv, w)  # body rotation of this piece
                mul(g, den, tmp)
                sub(num, tmp, tmp)
                mul(tmp, inv, tmp)
                add(s, tmp, s)  # slide along the face (0 when sticking)
                mul(cp, w, tmp)
                mul(sp, w, num)
                add(cp, num, cp)
                sub(sp, tmp, sp)  # q <- q (1 - i w)
                square(w, t2)
                mul(t2, half, t2)
                add(t2, one, t2)
                div(hv, t2, hv)  # |q| grew by sqrt(1 + w^2) = 1 + w^2/2 + O(w^4)
                if track and step < k - 1:
                    np.fmin(cmin, cp, out=cmin)  # fmin: a lost lane may turn NaN later
        if cp0 is None or sp0 is None:  # along: angle from the final q to the initial q = (1, 0)
            dot, crs = cp, np.negative(sp)
        else:
            dot = mul(cp, cp0)
            dot += mul(sp, sp0)
            crs = mul(cp, sp0)
            crs -= mul(sp, cp0)
        rot = np.arctan2(crs, dot)  # body rotation over the push
        qn = np.square(dot)
        qn += np.square(crs)
        np.sqrt(qn, out=qn)
        cr = div(dot, qn)
        sr = div(crs, qn)
        rfx = mul(a, nx)
        rfx -= mul(s, ny)  # final contact in the body frame
        rfy = mul(a, ny)
        rfy += mul(s, nx)
        bx = mul(cr, rfx)
        bx -= mul(sr, rfy)
        bx = sub(add(rx, mul(b.length, dx)), bx, out=bx)  # pusher end - R(rot) r_final
        by = mul(sr, rfx)
        by += mul(cr, rfy)
        by = sub(add(ry, mul(b.length, dy)), by, out=by)
        out = _to_world(b, bx, by, rot, moving)
        if track:
            lost = np.flatnonzero(moving & (cmin <= 0.0))
            if lost.size:  # contact lost mid-push (rare): redo those with the scalar path
                rows = out if b.batched else out[None]
                cols = [np.broadcast_to(v, (n,)) for v in (b.px, b.py, b.th, b.length)]
                for i in lost:
                    rows[i] = self._scalar(
                        float(cols[0][i]),
                        float(cols[1][i]),
                        float(cols[2][i]),
                        float(rx[i]),
                        float(ry[i]),
                        float(dx[i]),
                        float(dy[i]),
                        float(nx[i]),
                        float(ny[i]),
                        float(cols[3][i]),
                        along,
                    )
        return out

    def predict_one(
        self,
        pose: ArrayLike,
        contact: ArrayLike,
        direction: ArrayLike,
        length: float,
        normal: ArrayLike | None = None,
    ) -> np.ndarray:
        """Pure-Python scalar reference of :meth:`predict` for one candidate."""
        args = _scalar_inputs(pose, contact, direction, length, normal)
        return np.array(self._scalar(*args, along=normal is None))

    def _scalar(
        self,
        x: float,
        y: float,
        th: float,
        rx: float,
        ry: float,
        dx: float,
        dy: float,
        nx: float,
        ny: float,
        ln: float,
        along: bool,
    ) -> tuple[float, float, float]:
        """The scalar path; ``along``: no normal given, push along it (q = (1, 0) exactly)."""
        c = float(self.friction_radius)
        c2 = c * c
        mu = float(self.contact_friction)
        k = int(self.substeps)
        a = rx * nx + ry * ny
        s = ry * nx - rx * ny
        if along:
            cp0, sp0 = 1.0, 0.0
        else:
            cp0 = dx * nx + dy * ny
            sp0 = dy * nx - dx * ny
        if not (cp0 > 0.0 and ln > 0.0):
            return x, y, wrap_angle(th)
        hv = ln / k
        cp, sp = cp0, sp0
        kk = a * a + c2
        done = 0
        for step in range(k):
            if step > 0 and cp <= 0.0:
                break  # the pusher left the face: the object stays where it is
            as_ = a * s
            s2c = s * s + c2
            num = as_ * cp + s2c * sp
            den = kk * cp + as_ * sp
            g = num / max(den, _TINY)
            g = max(min(g, mu), -mu)
            den2 = s2c - as_ * g
            inv = hv / den2
            w = (a * g - s) * cp * inv
            s = s + (num - g * den) * inv
            cp, sp = cp + sp * w, sp - cp * w
            hv = hv / (w * w * 0.5 + 1.0)
            done = step + 1
        lp = ln if done == k else ln / k * done  # pusher travel while in contact
        if along:
            dot, crs = cp, -sp
        else:
            dot = cp * cp0 + sp * sp0
            crs = cp * sp0 - sp * cp0
        rot = math.atan2(crs, dot)
        qn = math.sqrt(dot * dot + crs * crs)
        cr, sr = dot / qn, crs / qn
        rfx = a * nx - s * ny
        rfy = a * ny + s * nx
        bx = rx + lp * dx - (cr * rfx - sr * rfy)
        by = ry + lp * dy - (sr * rfx + cr * rfy)
        c0, s0 = math.cos(th), math.sin(th)
        return x + (c0 * bx - s0 * by), y + (s0 * bx + c0 * by), wrap_angle(th + rot)
