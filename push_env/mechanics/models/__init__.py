"""Motion models of a point-contact push: pose of the object after pushing it.

Two models, both pure numpy and vectorized over candidate pushes:

- :class:`PaperModel`: the paper's kinematic Eq. 1/2 (shared/reference/mechanics.md section 1).
  The contact sticks to the body and keeps its distance to the CoM; floor friction is ignored.
- :class:`LimitSurfaceModel`: the quasi-static ellipsoidal limit surface (mechanics.md section 2)
  with a motion cone, so the contact either sticks or slides along the face.

Conventions: a pose is ``[x, y, theta]`` of the centre of mass G in the world (m, rad); the
contact point, the push direction and the face normal are given in the OBJECT frame (origin G,
axes rotated by theta). The pusher moves in a straight line fixed in the WORLD (the body-frame
direction rotated by the pose's theta at the start of the push) for ``length`` metres.

Both models expose ``predict`` (vectorized, one call per planning decision) and ``predict_one``
(a pure-Python scalar reference of the same arithmetic, used by :func:`predict_loop`). An
unbatched ``predict`` call (one push, e.g. a belief update) takes the scalar path: numpy's
per-call overhead makes it slower on length-1 arrays. Both paths agree to ~1e-16.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

from push_env.constants import CONTACT_FRICTION
from push_env.mechanics.frames import wrap_angle

__all__ = [
    "PushModel",
    "PaperModel",
    "LimitSurfaceModel",
    "MODEL_NAMES",
    "make_model",
    "predict_loop",
    "square_friction_radius",
    "wrap_angle",
]

MODEL_NAMES = ("paper", "limit_surface")

_PI = math.pi
_TWO_PI = 2.0 * math.pi
_MIN_NORM = 1e-12  # [-] direction / normal vectors shorter than this are rejected as zero
_DEGENERATE_ARM = 1e-9  # [m] |G - C| below this: contact at the CoM, the paper model translates
_TINY = 1e-300  # keeps a ratio's sign when its denominator is <= 0 (never reached in the cone)


def square_friction_radius(side: float) -> float:
    """Mean distance from the centre over a uniform square of ``side`` (c = m_max / f_max).

    Source: mechanics.md section 2, c = a/6 (sqrt(2) + ln(1 + sqrt(2))) = 0.38260 a.
    """
    return side / 6.0 * (math.sqrt(2.0) + math.log1p(math.sqrt(2.0)))


@runtime_checkable
class PushModel(Protocol):
    """What a planner needs from a motion model."""

    name: str

    def predict(
        self, pose: ArrayLike, contact: ArrayLike, direction: ArrayLike, length: ArrayLike
    ) -> np.ndarray:
        """Pose(s) after the push(es): (N, 3), or (3,) when no input is batched."""
        ...


# ------------------------------------------------------------------------------ validation
class _Batch:
    """Validated inputs: (n,) contiguous rows (or floats for an unbatched pose / length)."""

    __slots__ = ("px", "py", "th", "rx", "ry", "dx", "dy", "nx", "ny", "length", "n", "batched")

    def __init__(
        self,
        px: Any,
        py: Any,
        th: Any,
        rx: np.ndarray,
        ry: np.ndarray,
        dx: np.ndarray,
        dy: np.ndarray,
        nx: np.ndarray,
        ny: np.ndarray,
        length: Any,
        n: int,
        batched: bool,
    ) -> None:
        self.px, self.py, self.th = px, py, th
        self.rx, self.ry, self.dx, self.dy, self.nx, self.ny = rx, ry, dx, dy, nx, ny
        self.length, self.n, self.batched = length, n, batched


def _vector_input(label: str, value: ArrayLike, width: int) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if (arr.ndim == 1 or arr.ndim == 2) and arr.shape[-1] == width:
        return arr
    raise ValueError(f"{label} must have shape ({width},) or (N, {width}), got {arr.shape}")


def _normalize_rows(label: str, rows: np.ndarray) -> None:
    """Scale the (2, n) ``rows`` to unit vectors in place; zero vectors raise ValueError."""
    n2 = np.square(rows[0])
    n2 += np.square(rows[1])
    if n2.min() < _MIN_NORM * _MIN_NORM:
        raise ValueError(f"{label} must be a non-zero vector (norm >= {_MIN_NORM:g})")
    np.sqrt(n2, out=n2)
    np.divide(rows, n2, out=rows)


def _prepare(
    pose: ArrayLike,
    contact: ArrayLike,
    direction: ArrayLike,
    length: ArrayLike,
    normal: ArrayLike | None = None,
) -> _Batch:
    """Validate, broadcast over N and normalize; one np.isfinite over all the batched inputs."""
    p = _vector_input("pose", pose, 3)
    c = _vector_input("contact", contact, 2)
    d = _vector_input("direction", direction, 2)
    ln = np.asarray(length, dtype=float)
    if ln.ndim > 1:
        raise ValueError(f"length must be a scalar or have shape (N,), got {ln.shape}")
    named = [("contact", c), ("direction", d)]
    if normal is not None:
        named.append(("normal", _vector_input("normal", normal, 2)))
    named.append(("pose", p))
    named.append(("length", ln))

    sizes = [a.shape[0] for lab, a in named if a.ndim == (1 if lab == "length" else 2)]
    batched = bool(sizes)
    n = max(sizes) if batched else 1
    if any(m != n and m != 1 for m in sizes):
        shapes = ", ".join(f"{lab} {a.shape}" for lab, a in named)
        raise ValueError(f"inputs have mismatched batch sizes: {shapes}")

    # one (rows, n) buffer: contact, direction, [normal], [pose], [length]; then one isfinite
    pose_rows = p.ndim == 2
    len_rows = ln.ndim == 1
    width = 2 * len(named) - 4 + (3 if pose_rows else 0) + (1 if len_rows else 0)
    buf = np.empty((width, n))
    row = 0
    for lab, a in named:
        if lab == "length":
            if len_rows:
                buf[row] = a
                row += 1
        elif lab != "pose" or pose_rows:
            w = a.shape[-1]
            np.copyto(buf[row : row + w], a.T if a.ndim == 2 else a[:, None])
            row += w
    scalars = ([] if pose_rows else p.tolist()) + ([] if len_rows else [float(ln)])
    if not (np.isfinite(buf).all() and all(math.isfinite(v) for v in scalars)):
        bad = [lab for lab, a in named if not np.isfinite(a).all()]
        raise ValueError(f"non-finite value in {', '.join(bad)}")
    if len_rows:
        lval: Any = buf[-1]
        if lval.min() < 0.0:
            raise ValueError(f"length must be >= 0, got min {lval.min()}")
    else:
        lval = float(ln)
        if lval < 0.0:
            raise ValueError(f"length must be >= 0, got {lval}")
    _normalize_rows("direction", buf[2:4])
    if normal is not None:
        _normalize_rows("normal", buf[4:6])
        nx, ny = buf[4], buf[5]
    else:
        nx, ny = buf[2], buf[3]
    if pose_rows:
        k = 2 * len(named) - 4
        px, py, th = buf[k], buf[k + 1], buf[k + 2]
    else:
        px, py, th = float(p[0]), float(p[1]), float(p[2])
    return _Batch(px, py, th, buf[0], buf[1], buf[2], buf[3], nx, ny, lval, n, batched)


def _scalar_inputs(
    pose: ArrayLike,
    contact: ArrayLike,
    direction: ArrayLike,
    length: float,
    normal: ArrayLike | None,
) -> tuple[float, ...]:
    """Unpack and normalize one candidate as Python floats (scalar twin of _prepare)."""
    x, y, th = (float(v) for v in pose)
    rx, ry = (float(v) for v in contact)
    dx, dy = (float(v) for v in direction)
    ln = float(length)
    vals = (x, y, th, rx, ry, dx, dy, ln)
    if not all(math.isfinite(v) for v in vals):
        raise ValueError(f"non-finite input in {vals}")
    if ln < 0.0:
        raise ValueError(f"length must be >= 0, got {ln}")
    dn = math.sqrt(dx * dx + dy * dy)
    if not dn >= _MIN_NORM:
        raise ValueError("direction must be a non-zero vector")
    dx, dy = dx / dn, dy / dn
    if normal is None:
        nx, ny = dx, dy
    else:
        nx, ny = (float(v) for v in normal)
        nn = math.sqrt(nx * nx + ny * ny)
        if not nn >= _MIN_NORM:
            raise ValueError("normal must be a finite non-zero vector")
        nx, ny = nx / nn, ny / nn
    return x, y, th, rx, ry, dx, dy, nx, ny, ln


def _to_world(
    b: _Batch, bx: np.ndarray, by: np.ndarray, rot: np.ndarray, moving: np.ndarray | None
) -> np.ndarray:
    """Poses G + R(theta) (bx, by), theta + rot wrapped; rows not ``moving`` keep the input."""
    n = b.n
    out = np.empty((n, 3))
    tmp = np.empty(n)
    tmp2 = np.empty(n)
    if isinstance(b.th, float):
        c0: Any = math.cos(b.th)
        s0: Any = math.sin(b.th)
    else:
        c0, s0 = np.cos(b.th), np.sin(b.th)
    mul, add = np.multiply, np.add
    mul(bx, c0, tmp)
    mul(by, s0, tmp2)
    np.subtract(tmp, tmp2, tmp)
    add(tmp, b.px, out[:, 0])
    mul(bx, s0, tmp)
    mul(by, c0, tmp2)
    add(tmp, tmp2, tmp)
    add(tmp, b.py, out[:, 1])
    th = add(rot, b.th, tmp)
    if not (th.min() >= -_PI and th.max() < _PI):  # wrap_angle is identity on [-pi, pi)
        th = wrap_angle(th)
    out[:, 2] = th
    if moving is not None and not moving.all():
        still = np.flatnonzero(~moving)
        for col, value in enumerate((b.px, b.py, b.th)):
            v = value if isinstance(value, float) else value[still]
            out[still, col] = v if col < 2 else wrap_angle(v)
    return out if b.batched else out[0]


def _unchanged(b: _Batch) -> np.ndarray:
    """The input pose(s), theta wrapped: the result of a zero-length push."""
    out = np.empty((b.n, 3))
    out[:, 0] = b.px
    out[:, 1] = b.py
    out[:, 2] = wrap_angle(b.th)
    return out if b.batched else out[0]


# ------------------------------------------------------------------------------ paper model
@dataclass(frozen=True)
class PaperModel:
    """The paper's Eq. 1/2 (mechanics.md section 1), applied in ``substeps`` equal pieces.

    ``substeps=1`` is the paper: one shot for the whole push. The contact sticks to the body;
    ``G' = C + t u`` with ``t = |d| cos(phi) + sqrt(max(L^2 - |d|^2 sin^2(phi), 0))`` and the
    rotation is the signed angle from ``C - G'`` to ``C' - G'`` (atan2 of cross and dot). With
    more pieces, each one is Eq. 1/2 for the world-fixed push direction seen from the body's
    current frame. A contact within 1 nm of the CoM gives a pure translation. The model has no
    unilateral contact: any ``d`` is applied as given.
    """

    substeps: int = 1
    name: ClassVar[str] = "paper"

    def __post_init__(self) -> None:
        if not isinstance(self.substeps, (int, np.integer)) or self.substeps < 1:
            raise ValueError(f"substeps must be a positive integer, got {self.substeps!r}")

    def predict(
        self,
        pose: ArrayLike,
        contact: ArrayLike,
        direction: ArrayLike,
        length: ArrayLike,
        normal: ArrayLike | None = None,
    ) -> np.ndarray:
        """Poses after the pushes; ``normal`` is accepted for a uniform interface and ignored."""
        b = _prepare(pose, contact, direction, length)
        if not b.batched:  # one push: the scalar path is faster than numpy on length-1 arrays
            rx, ry, dx, dy = float(b.rx[0]), float(b.ry[0]), float(b.dx[0]), float(b.dy[0])
            return np.array(self._scalar(b.px, b.py, b.th, rx, ry, dx, dy, b.length))
        if isinstance(b.length, float) and b.length == 0.0:
            return _unchanged(b)
        rx, ry, dx, dy = b.rx, b.ry, b.dx, b.dy
        k = int(self.substeps)
        h = b.length / k if k > 1 else b.length
        mul = np.multiply
        rd = mul(rx, dx)
        rd += mul(ry, dy)  # r . d (unit d)
        rc = mul(rx, dy)
        rc -= mul(ry, dx)  # r x d
        l2 = mul(rx, rx)
        l2 += mul(ry, ry)
        arm = np.sqrt(l2)
        valid = arm > _DEGENERATE_ARM
        all_valid = bool(valid.all())
        inv_l = np.divide(1.0, arm if all_valid else np.where(valid, arm, 1.0))
        if k == 1:
            bx, by, rot = _paper_piece(rx, ry, l2, inv_l, rd, rc, h)
            if not all_valid:
                bx = np.where(valid, bx, mul(dx, h))
                by = np.where(valid, by, mul(dy, h))
                rot = np.where(valid, rot, 0.0)
        else:
            n = b.n
            bx, by, rot = np.zeros(n), np.zeros(n), np.zeros(n)
            ca, sa = np.ones(n), np.zeros(n)
            for _ in range(k):
                rdk = ca * rd + sa * rc  # the world-fixed direction in the current body frame
                rck = ca * rc - sa * rd
                gx, gy, alpha = _paper_piece(rx, ry, l2, inv_l, rdk, rck, h)
                if not all_valid:
                    gx = np.where(valid, gx, (ca * dx + sa * dy) * h)
                    gy = np.where(valid, gy, (ca * dy - sa * dx) * h)
                    alpha = np.where(valid, alpha, 0.0)
                bx += ca * gx - sa * gy
                by += sa * gx + ca * gy
                rot += alpha
                ca, sa = np.cos(rot), np.sin(rot)
        moving = None if isinstance(b.length, float) else b.length > 0.0
        return _to_world(b, bx, by, rot, moving)

    def predict_one(
        self,
        pose: ArrayLike,
        contact: ArrayLike,
        direction: ArrayLike,
        length: float,
        normal: ArrayLike | None = None,
    ) -> np.ndarray:
        """Pure-Python scalar reference of :meth:`predict` for one candidate."""
        x, y, th, rx, ry, dx, dy, _, _, ln = _scalar_inputs(pose, contact, direction, length, None)
        return np.array(self._scalar(x, y, th, rx, ry, dx, dy, ln))

    def _scalar(
        self, x: float, y: float, th: float, rx: float, ry: float, dx: float, dy: float, ln: float
    ) -> tuple[float, float, float]:
        """The scalar path (unit direction)."""
        if ln == 0.0:
            return x, y, wrap_angle(th)
        k = int(self.substeps)
        h = ln / k if k > 1 else ln
        rd = rx * dx + ry * dy
        rc = rx * dy - ry * dx
        l2 = rx * rx + ry * ry
        arm = math.sqrt(l2)
        valid = arm > _DEGENERATE_ARM
        inv_l = 1.0 / (arm if valid else 1.0)
        bx = by = rot = 0.0
        ca, sa = 1.0, 0.0
        for _ in range(k):
            rdk = ca * rd + sa * rc
            rck = ca * rc - sa * rd
            if valid:
                du = rdk * inv_l * -h  # |d| cos(phi), u = (G - C) / L = -r / L
                dcn = rck * inv_l * h  # -|d| sin(phi) = -(u x d)
                q = math.sqrt(max(l2 - dcn * dcn, 0.0))
                t = du + q
                kf = 1.0 - t * inv_l
                gx, gy = rx * kf, ry * kf
                alpha = math.atan2(t * dcn, t * q)
            else:
                gx, gy, alpha = (ca * dx + sa * dy) * h, (ca * dy - sa * dx) * h, 0.0
            if k == 1:
                bx, by, rot = gx, gy, alpha
            else:
                bx += ca * gx - sa * gy
                by += sa * gx + ca * gy
                rot += alpha
                ca, sa = math.cos(rot), math.sin(rot)
        c0, s0 = math.cos(th), math.sin(th)
        return x + (c0 * bx - s0 * by), y + (s0 * bx + c0 * by), wrap_angle(th + rot)


def _paper_piece(
    rx: np.ndarray,
    ry: np.ndarray,
    l2: np.ndarray,
    inv_l: np.ndarray,
    rd: np.ndarray,
    rc: np.ndarray,
    h: Any,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eq. 1/2 for a push ``h`` along a unit direction with r.d = rd, r x d = rc.

    Returns G' (body frame of the piece's start) and the rotation. With u = -r/L:
    |d| cos(phi) = -h rd / L, |d| sin(phi) = u x d = -h rc / L, G' = C + t u = r (1 - t/L),
    C - G' = -t u and C' - G' = -t u + d, so cross = -t (u x d) and dot = t (t - |d| cos(phi)).
    """
    mul = np.multiply
    du = mul(rd, inv_l)
    du *= -h
    dcn = mul(rc, inv_l)
    dcn *= h
    q = mul(dcn, dcn)
    np.subtract(l2, q, out=q)
    np.maximum(q, 0.0, out=q)
    np.sqrt(q, out=q)
    t = du
    t += q
    kf = mul(t, inv_l)
    np.subtract(1.0, kf, out=kf)
    rot = np.arctan2(mul(t, dcn), mul(t, q))
    return mul(rx, kf), mul(ry, kf), rot


# ------------------------------------------------------------------------------ limit surface
@dataclass(frozen=True)
class LimitSurfaceModel:
    """Quasi-static ellipsoidal limit surface with a motion cone (mechanics.md section 2).

    Integrated in ``substeps`` equal pieces of the push. In each piece, in the frame of the face
    (inward normal n, tangent t = n rotated +90 deg) with the contact at r = a n + s t:

    - the sticking force is f = A(r)^-1 vp (the closed form of mechanics.md; A maps a force to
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
        if not isinstance(self.substeps, (int, np.integer)) or self.substeps < 1:
            raise ValueError(f"substeps must be a positive integer, got {self.substeps!r}")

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


# ------------------------------------------------------------------------------ factory
def make_model(name: str, polygon_friction_radius: float | None = None, **kwargs: Any) -> PushModel:
    """Build a model by name: ``"paper"`` or ``"limit_surface"``.

    ``friction_radius`` (kwarg) or ``polygon_friction_radius`` sets the limit surface's c.
    ``friction_radius`` and ``contact_friction`` are accepted and ignored by ``"paper"`` so a
    caller can pass the same arguments to either model.
    """
    if name == "paper":
        kwargs.pop("friction_radius", None)
        kwargs.pop("contact_friction", None)
        return PaperModel(**kwargs)
    if name == "limit_surface":
        radius = kwargs.pop("friction_radius", None)
        if radius is None:
            radius = polygon_friction_radius
        if radius is None:
            raise ValueError("limit_surface needs friction_radius (or polygon_friction_radius)")
        return LimitSurfaceModel(friction_radius=float(radius), **kwargs)
    raise ValueError(f"unknown push model {name!r}; options: {', '.join(MODEL_NAMES)}")


def predict_loop(
    model: PushModel,
    pose: ArrayLike,
    contact: ArrayLike,
    direction: ArrayLike,
    length: ArrayLike,
    normal: ArrayLike | None = None,
) -> np.ndarray:
    """Reference: one Python call per candidate (the model's scalar ``predict_one`` path)."""
    b = _prepare(pose, contact, direction, length, normal)  # validation, batch size
    n = b.n

    def per_row(value: ArrayLike, width: int) -> np.ndarray:
        arr = np.asarray(value, dtype=float)
        return np.broadcast_to(arr if arr.ndim == 2 else arr[None], (n, width))

    poses, contacts, dirs = per_row(pose, 3), per_row(contact, 2), per_row(direction, 2)
    lengths = np.broadcast_to(np.asarray(length, dtype=float), (n,))
    normals = None if normal is None else per_row(normal, 2)
    one: Callable[..., np.ndarray] | None = getattr(model, "predict_one", None)
    out = np.empty((n, 3))
    for i in range(n):
        args = (poses[i], contacts[i], dirs[i], float(lengths[i]))
        if one is not None:
            out[i] = one(*args, normal=None if normals is None else normals[i])
        elif normals is None:
            out[i] = model.predict(*args)
        else:
            out[i] = model.predict(*args, normal=normals[i])  # type: ignore[call-arg]
    return out if b.batched else out[0]
