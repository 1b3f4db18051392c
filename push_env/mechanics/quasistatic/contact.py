"""The disc contact and the motion at one instant (stick or slide) of the quasi-static reference."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from push_env.mechanics.quasistatic._settings import (
    _EPS_SPEED,
    _MAX_NEWTON,
    _TOL,
    _TOL_KINK,
    _TOL_SLIDE,
)
from push_env.mechanics.quasistatic.grid import FrictionGrid, _ccw


# --- Geometry of the disc contact ----------------------------------------------------------
class Outline:
    """A polygon's edges, prepared once for nearest-point queries (the contact of every
    substep): plain floats, since a polygon has a handful of edges and numpy's per-call
    overhead on arrays that small is most of the cost."""

    __slots__ = ("_edges",)

    def __init__(self, vertices: np.ndarray) -> None:
        a = np.asarray(vertices, dtype=float)
        e = np.roll(a, -1, axis=0) - a
        ee = (e * e).sum(1)
        self._edges = tuple(
            zip(a[:, 0].tolist(), a[:, 1].tolist(), e[:, 0].tolist(), e[:, 1].tolist(),
                ee.tolist(), strict=True)
        )  # fmt: skip

    def nearest(self, cx: float, cy: float) -> tuple[float, float, float]:
        """The outline point nearest ``(cx, cy)`` (object frame) and its distance (the first
        edge's point on a tie)."""
        best = (0.0, 0.0, math.inf)
        for ax, ay, ex, ey, ee in self._edges:
            t = ((cx - ax) * ex + (cy - ay) * ey) / ee
            t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
            qx, qy = ax + t * ex, ay + t * ey
            d = float(np.hypot(cx - qx, cy - qy))
            if d < best[2]:
                best = (qx, qy, d)
        return best

    def touching(self, cx: float, cy: float, within: float) -> list[tuple[float, float, float]]:
        """Every edge's point nearest ``(cx, cy)`` that lies within ``within`` of it (a disc in
        a concave corner touches two edges at once). The projection is :meth:`nearest`'s, kept
        inline there: that is every substep's contact query, and a shared per-edge helper made
        it 15 % slower (measured); this one runs only when the nearest edge is not pushed."""
        out = []
        for ax, ay, ex, ey, ee in self._edges:
            t = ((cx - ax) * ex + (cy - ay) * ey) / ee
            t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
            qx, qy = ax + t * ex, ay + t * ey
            d = float(np.hypot(cx - qx, cy - qy))
            if d <= within:
                out.append((qx, qy, d))
        return out


def contact_on_outline(vertices: np.ndarray, centre: np.ndarray) -> tuple[np.ndarray, float]:
    """The outline point nearest ``centre`` (object frame) and its distance."""
    qx, qy, d = Outline(vertices).nearest(float(centre[0]), float(centre[1]))
    return np.array([qx, qy]), d


def sweep_to_contact(
    vertices: np.ndarray, start: np.ndarray, direction: np.ndarray, radius: float
) -> float | None:
    """Travel along the unit ``direction`` at which a disc of ``radius`` centred at ``start``
    first touches the polygon (all in one frame), or None if it never does.

    The first entry of the ray into the polygon grown by ``radius``: the nearest hit among the
    edges offset outward by ``radius`` and the circles about the vertices.
    """
    v = _ccw(vertices)
    e = np.roll(v, -1, axis=0) - v
    length = np.hypot(*e.T)
    t_hat = e / length[:, None]
    n_out = np.stack([t_hat[:, 1], -t_hat[:, 0]], axis=1)
    hits = []
    dn = n_out @ direction
    with np.errstate(divide="ignore", invalid="ignore"):
        s = ((v + radius * n_out - start) * n_out).sum(1) / dn
    s = np.where(dn < 0, s, -1.0)
    along = ((start + s[:, None] * direction - v) * t_hat).sum(1)
    ok = (dn < 0) & (s >= 0) & (along >= 0) & (along <= length)
    hits.extend(s[ok].tolist())
    rel = start - v
    b = rel @ direction
    c = (rel * rel).sum(1) - radius**2
    disc = b * b - c
    root = -b - np.sqrt(np.maximum(disc, 0.0))
    hits.extend(root[(disc >= 0) & (root >= 0)].tolist())
    return min(hits) if hits else None


# --- One instant ---------------------------------------------------------------------------
@dataclass(frozen=True)
class ContactSolution:
    """Quasi-static motion at one instant, in the object frame, per unit pusher travel.

    twist: (vx, vy, w) of the object frame's origin [m/m, m/m, rad/m]; force: the contact
    force on the object in units of the floor's friction load ``mu_floor m g``; sliding: the
    contact slides on the friction-cone edge; slip: the contact point's velocity relative to
    the pusher along the tangent ``t = (-n_y, n_x)`` [m/m] (0 when sticking).
    """

    twist: np.ndarray
    force: np.ndarray
    sliding: bool
    slip: float


def _friction_force(cells: FrictionGrid, twist: np.ndarray) -> np.ndarray:
    """Sum of p_i v_i / |v_i| over the cells for ``twist``: minus the floor's friction force,
    in units of ``mu m g``."""
    vx = twist[0] - twist[2] * cells.y
    vy = twist[1] + twist[2] * cells.x
    pw = cells.weights / np.sqrt(vx * vx + vy * vy + _EPS_SPEED**2)
    return np.array([pw @ vx, pw @ vy])


def _stick_rate(cells: FrictionGrid, contact: np.ndarray, u: np.ndarray, w0: float) -> float:
    """Root of dD/dw = sum p_i (v_i . rho_i^perp) / |v_i| with v_i = u + w rho_i^perp and
    rho_i = r_i - contact (a monotone function: D is convex in w).

    Newton from ``w0``, safeguarded by a bracket that is found by doubling outward.
    """
    weights = cells.weights
    rpx = contact[1] - cells.y  # rho^perp = (-rho_y, rho_x)
    rpy = cells.x - contact[0]
    a = rpx * u[0] + rpy * u[1]  # v_i . rho_perp_i = a_i + w b_i
    b = np.maximum(rpx * rpx + rpy * rpy, 1e-300)
    c2 = (u[0] * rpy - u[1] * rpx) ** 2  # (v_i x rho_perp_i)^2, the same for every w
    scale = float(weights @ np.sqrt(b))  # |dD/dw| as w -> +-inf
    curv = c2 + _EPS_SPEED**2 * b  # the cells' numerators of dg/dw, the same for every w

    def g_and_dg(w: float) -> tuple[float, float]:
        dot = a + w * b
        s2 = (dot * dot + c2) / b + _EPS_SPEED**2  # |v_i|^2 as a sum of squares: no cancellation
        pw = weights / np.sqrt(s2)
        return float(pw @ dot), float(pw @ (curv / s2))

    w = w0
    g, dg = g_and_dg(w)
    lo, hi = -math.inf, math.inf
    dx_old = math.inf  # the step before last: a Newton step must be at most half of it
    for _ in range(_MAX_NEWTON):
        if abs(g) <= _TOL * scale:
            return w
        if g > 0:
            hi = w
        else:
            lo = w
        w_new = w - g / dg if dg > 0 else math.nan
        if math.isfinite(lo) and math.isfinite(hi):
            if hi - lo <= 1e-14 * max(1.0, abs(w)):  # the root is a jump of dD/dw: a kink,
                return 0.5 * (lo + hi)  # the ICR on a cell (coarse grids)
            if not lo < w_new < hi or abs(w_new - w) > 0.5 * dx_old:  # slow or out: bisect
                w_new = 0.5 * (lo + hi)
        elif not lo < w_new < hi:  # expand towards the root
            span = max(abs(w), 1.0 / math.sqrt(float(weights @ b)))
            w_new = w - 2.0 * span if g > 0 else w + 2.0 * span
        dx_old, w = abs(w_new - w) if math.isfinite(lo + hi) else math.inf, w_new
        g, dg = g_and_dg(w)
    raise RuntimeError(f"sticking solve did not converge (residual {g:.3g} of {scale:.3g})")


def _slide_twist(cells: FrictionGrid, wrench: np.ndarray, v_init: np.ndarray) -> np.ndarray | None:
    """Minimize D(V) on the plane wrench . V = 1 by damped Newton (V = (vx, vy, L w)); None
    if it stalls (the minimum near a cell's kink, where the smoothed Newton step crawls)."""
    weights = cells.weights
    length = float(np.sqrt(weights @ (cells.x**2 + cells.y**2)))  # rotation scale [m]
    x = cells.x / length
    y = cells.y / length
    wr = np.array([wrench[0], wrench[1], wrench[2] / length])
    e = np.linalg.svd(wr[None, :])[2][1:].T  # (3, 2): orthonormal basis of the plane's normal
    v0 = wr / (wr @ wr)

    def parts(z: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
        vx0, vy0, w = v0 + e @ z
        vx = vx0 - w * y
        vy = vy0 + w * x
        s2 = vx * vx + vy * vy + _EPS_SPEED**2
        s = np.sqrt(s2)
        pw = weights / s
        gx, gy = pw @ vx, pw @ vy
        grad = np.array([gx, gy, pw @ (x * vy - y * vx)])
        h = pw / s2
        b0, b1, b2 = -vy, vx, x * vx + y * vy  # A_i^T of the velocity turned by 90 degrees
        hb0, hb1 = h * b0, h * b1
        m01, m02, m12 = hb0 @ b1, hb0 @ b2, hb1 @ b2
        hess = np.array([[hb0 @ b0, m01, m02], [m01, hb1 @ b1, m12], [m02, m12, (h * b2) @ b2]])
        return float(weights @ s), e.T @ grad, e.T @ hess @ e

    scaled = np.array([v_init[0], v_init[1], v_init[2] * length])
    if wr @ scaled > 1e-9 * np.linalg.norm(wr) * np.linalg.norm(scaled):
        scaled = scaled / (wr @ scaled)
    z = e.T @ (scaled - v0)
    f, grad, hess = parts(z)
    for _ in range(_MAX_NEWTON):
        if np.linalg.norm(grad) <= _TOL_SLIDE:
            vv = v0 + e @ z
            return np.array([vv[0], vv[1], vv[2] / length])
        dz = -np.linalg.solve(hess, grad)
        if -(grad @ dz) < 1e-20:  # Newton decrement at the rounding floor of D (~1)
            break
        t = 1.0
        while True:
            f_new, g_new, h_new = parts(z + t * dz)
            if f_new <= f + 1e-4 * t * (grad @ dz):
                break
            t *= 0.5
            if t < 1e-10:  # no descent left: near a cell's kink (coarse grids)
                return None
        z, f, grad, hess = z + t * dz, f_new, g_new, h_new
    if np.linalg.norm(grad) > _TOL_KINK:
        return None
    vv = v0 + e @ z
    return np.array([vv[0], vv[1], vv[2] / length])


def _slide_by_slip(
    cells: FrictionGrid,
    contact: np.ndarray,
    n: np.ndarray,
    u: np.ndarray,
    contact_friction: float,
    side: float,
    w0: float,
) -> tuple[np.ndarray, float]:
    """Sliding twist as a root in the slip rate ``sigma``: the contact point moves with
    ``u + sigma t``, the sticking solve gives its force, whose angle from ``n`` grows
    monotonically with ``sigma`` (the force is the gradient of the convex, homogeneous
    dissipation minimized over twists with that contact velocity); the root puts the force
    on the cone edge. Robust where the 2-D Newton solve crawls (coarse grids, kinks)."""
    t = np.array([-n[1], n[0]])
    half = math.atan(contact_friction)
    state = {"w": w0}

    def angle(sigma: float) -> float:
        vc = u + sigma * t
        w = _stick_rate(cells, contact, vc, state["w"])
        state["w"] = w
        f = _friction_force(cells, np.array([vc[0] + w * contact[1], vc[1] - w * contact[0], w]))
        return math.atan2(float(f @ t), float(f @ n)) - side * half

    step = -side * float(u @ n)
    lo, f_lo = 0.0, angle(0.0)  # beyond the edge on ``side`` (the sticking force)
    hi, f_hi = step, angle(step)
    while f_hi * f_lo > 0:
        lo, f_lo = hi, f_hi
        step *= 2.0
        hi = lo + step
        f_hi = angle(hi)
        if abs(step) > 1e12:
            raise RuntimeError("sliding solve: no slip rate puts the force on the cone edge")
    for _ in range(200):  # bisection with the secant (Illinois) update: robust at kinks
        mid = hi - f_hi * (hi - lo) / (f_hi - f_lo)
        if not min(lo, hi) < mid < max(lo, hi):
            mid = 0.5 * (lo + hi)
        f_mid = angle(mid)
        if abs(f_mid) < 1e-13 or abs(hi - lo) < 1e-14 * max(1.0, abs(mid)):
            lo = hi = mid
            break
        if f_mid * f_hi < 0:
            lo, f_lo = hi, f_hi
        else:
            f_lo *= 0.5
        hi, f_hi = mid, f_mid
    sigma = hi
    vc = u + sigma * t
    w = _stick_rate(cells, contact, vc, state["w"])
    return np.array([vc[0] + w * contact[1], vc[1] - w * contact[0], w]), sigma


def solve_contact(
    cells: FrictionGrid,
    contact: np.ndarray,
    normal: np.ndarray,
    push_dir: np.ndarray,
    contact_friction: float,
    warm: np.ndarray | None = None,
) -> ContactSolution:
    """Quasi-static twist of the object for a pusher moving along ``push_dir`` (unit).

    ``contact`` is the contact point and ``normal`` the unit direction the pusher presses in
    (into the object), both in the object frame; ``push_dir . normal`` must be positive.
    ``warm`` is a previous twist to start the iterations from.
    """
    contact = np.asarray(contact, dtype=float)
    n = np.asarray(normal, dtype=float)
    u = np.asarray(push_dir, dtype=float)
    if not u @ n > 0:
        raise ValueError(f"the pusher must move into the object: push_dir . normal = {u @ n}")
    t = np.array([-n[1], n[0]])
    w0 = 0.0 if warm is None else float(warm[2])
    w = _stick_rate(cells, contact, u, w0)
    twist = np.array([u[0] + w * contact[1], u[1] - w * contact[0], w])
    force = _friction_force(cells, twist)
    fn, ft = float(force @ n), float(force @ t)
    if abs(ft) <= contact_friction * fn * (1.0 + 1e-12):
        return ContactSolution(twist, force, False, 0.0)
    side = math.copysign(1.0, ft)
    half = math.atan(contact_friction)
    edge = math.cos(half) * n + side * math.sin(half) * t
    wrench = np.array([edge[0], edge[1], contact[0] * edge[1] - contact[1] * edge[0]])
    start = twist if warm is None else np.asarray(warm, dtype=float)
    tw = _slide_twist(cells, wrench, start)
    if tw is None:
        tw = _slide_by_slip(cells, contact, n, u, contact_friction, side, w)[0]
    v_contact = tw[:2] + tw[2] * np.array([-contact[1], contact[0]])
    tw = tw * (u @ n) / (v_contact @ n)
    v_contact = tw[:2] + tw[2] * np.array([-contact[1], contact[0]])
    force = _friction_force(cells, tw)
    return ContactSolution(tw, force, True, float((v_contact - u) @ t))
