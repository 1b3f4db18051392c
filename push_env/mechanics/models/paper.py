"""The paper's push model: Eq. 1/2 (docs/mechanics.md, the paper's kinematic model), vectorized.

Conventions in :mod:`push_env.mechanics.models`. ``predict`` on a batch runs numpy over the
candidates; an unbatched call (one push: the env's belief update) takes ``_scalar``, pure
Python, which is faster there and whose bits the pinned rollouts depend on. ``predict_one`` is
that scalar path with its own input checks: the per-candidate reference of
:func:`push_env.mechanics.models.predict_loop` (tests, benchmark).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from push_env.mechanics.frames import wrap_angle
from push_env.mechanics.models._inputs import (
    _Batch,
    _prepare,
    _scalar_inputs,
    _to_world,
    _unchanged,
    check_substeps,
)

__all__ = ["PaperModel"]

_DEGENERATE_ARM = 1e-9  # [m] |G - C| below this: contact at the CoM, the paper model translates


@dataclass(frozen=True)
class PaperModel:
    """The paper's Eq. 1/2 (docs/mechanics.md section 1), applied in ``substeps`` equal pieces.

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
        check_substeps(self.substeps)

    def predict(
        self,
        pose: ArrayLike,
        contact: ArrayLike,
        direction: ArrayLike,
        length: ArrayLike,
        normal: ArrayLike | None = None,
    ) -> np.ndarray:
        """Poses after the pushes; ``normal`` is accepted for a uniform interface and ignored.

        The body-frame motion does not depend on the pose, so a planner's repeated call (the
        same candidate pushes from a new pose) reuses the last one: it is kept, keyed by the
        exact bytes of contact, direction and length, and only moved to the new pose.
        """
        key = _memo_key(pose, contact, direction, length)
        memo = self.__dict__.get("_memo")
        if key is not None and memo is not None and memo[0] == key[0]:
            px, py, th = key[1]
            b = _Batch(px, py, th, *memo[1], *memo[1][2:], length, memo[5], True)
            return _to_world(b, *memo[2:5], None)
        b = _prepare(pose, contact, direction, length)
        if not b.batched:  # one push: the scalar path is faster than numpy on length-1 arrays
            rx, ry, dx, dy = float(b.rx[0]), float(b.ry[0]), float(b.dx[0]), float(b.dy[0])
            return np.array(self._scalar(b.px, b.py, b.th, rx, ry, dx, dy, b.length))
        if isinstance(b.length, float) and b.length == 0.0:
            return _unchanged(b)
        bx, by, rot = self._body(b)
        if key is not None:  # frozen dataclass: the memo is not a field (eq, hash, repr)
            rows = (b.rx, b.ry, b.dx, b.dy)
            object.__setattr__(self, "_memo", (key[0], rows, bx, by, rot, b.n))
        moving = None if isinstance(b.length, float) else b.length > 0.0
        return _to_world(b, bx, by, rot, moving)

    def __getstate__(self) -> dict[str, Any]:
        return {k: v for k, v in self.__dict__.items() if k != "_memo"}

    def _body(self, b: _Batch) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Body-frame displacement (bx, by) and rotation of each push of a batch."""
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
        return bx, by, rot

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


def _memo_key(
    pose: ArrayLike, contact: ArrayLike, direction: ArrayLike, length: ArrayLike
) -> tuple[tuple[Any, ...], tuple[float, float, float]] | None:
    """(exact key of the candidate pushes, pose floats) for a planner's call: one finite pose
    (3,), float64 (N, 2) contacts and directions, one positive finite length; else None."""
    if not (isinstance(contact, np.ndarray) and isinstance(direction, np.ndarray)):
        return None
    if contact.dtype != np.float64 or direction.dtype != np.float64 or contact.ndim != 2:
        return None
    if not isinstance(length, float | int) or isinstance(length, bool) or not length > 0:
        return None
    p = np.asarray(pose, dtype=float)
    if p.shape != (3,):
        return None
    px, py, th = p.tolist()
    if not (math.isfinite(px) and math.isfinite(py) and math.isfinite(th) and length < math.inf):
        return None
    key = (contact.shape, contact.tobytes(), direction.shape, direction.tobytes(), float(length))
    return key, (px, py, th)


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
