"""Exact quasi-static push of a polygon by a disc pusher, with Coulomb friction at every cell of
a fine floor-pressure grid: the reference the pymunk world is measured against (issue 11).

The model (Mason 1986, "Mechanics and planning of manipulator pushing operations"; Goyal, Ruina
& Papadopoulos 1991; Lynch & Mason 1996):

- the floor presses on the footprint with a pressure that is uniform, or linear with its centre
  under a moved centre of mass (the definition of ``push_env.world._pressure_weights``),
  sampled on a square grid of cells;
- a cell moving with velocity ``v_i`` feels the Coulomb force ``-mu p_i v_i / |v_i|``;
- there is no inertia: at every instant the pusher's contact force balances the floor's
  friction wrench. The friction wrench of a twist ``V`` is ``-grad D(V)`` with the dissipation
  ``D(V) = sum_i mu p_i |v_i(V)|`` (convex, homogeneous of degree 1), so the motion is the
  minimizer of ``D`` over the twists the contact allows (Mason's minimum-power principle):
  *sticking*: the body's contact point moves with the pusher; one free parameter, the rotation
  rate, found by a safeguarded Newton root of ``dD/dw`` (a monotone function).
  *sliding* (the sticking force leaves the friction cone): the force lies on the cone edge ``e``,
  ``V`` minimizes ``D`` on the plane ``W_e . V = 1`` (``W_e`` the edge's unit wrench), then is
  scaled so the contact's normal velocity matches the pusher's;
- the pusher disc translates along a straight line; the contact is the outline point nearest the
  disc centre, with the normal from it towards the centre, so the contact rolls along the
  outline as the body turns (corners included);
- the push is integrated over the pusher's travel in substeps with the explicit midpoint rule,
  each state projected back onto the contact constraint (distance = pusher radius).

Quasi-static means there is **no slide after the pusher stops**: compare it with the pymunk
world at a low push speed, where the slide is a fraction of a millimetre.

Pure numpy. Units SI; the object frame is that of the vertex array (its centroid should be at
the origin, as for ``Polygon.vertices``); poses are ``[x, y, theta]`` of that frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from push_env.constants import GRAVITY, OBJECT_MASS

__all__ = [
    "ContactSolution",
    "FrictionGrid",
    "QuasiStaticPush",
    "contact_on_outline",
    "pressure_grid",
    "quasistatic_push",
    "solve_contact",
    "sweep_to_contact",
]

DEFAULT_GRID = 200  # [-] cells across the bounding box's longer side: issue 11's grid; a
# 0.18 m box push moves < 2e-4 deg from 200 to 400 cells (tests/test_quasistatic.py)
DEFAULT_SUBSTEP = 2e-3  # [m] pusher travel per substep: within 1e-4 deg of 0.5 mm (midpoint rule)
SUPERSAMPLE = 4  # [-] point-in-polygon samples per cell side for the boundary cells' share
_EPS_SPEED = 1e-12  # [-] regularization of |v_i| (per unit pusher speed) in the Newton solves
_TOL = 1e-12  # [-] relative residual of the moment balance, sticking solve (1-D, cheap)
_TOL_SLIDE = 1e-8  # [-] residual of the wrench balance (per mu m g), sliding solve (2-D):
# near a cell's kink the rounding floor of the Newton iteration is ~1e-9
_TOL_KINK = 1e-6  # [-] accepted after _MAX_NEWTON sliding iterations; beyond it (the minimum on
# a cell's kink, coarse grids) the slower slip-rate root `_slide_by_slip` takes over
_MAX_NEWTON = 100  # [-] Newton iterations before a solve is declared failed
_CONTACT_TOL = 1e-9  # [m] a disc this close to the outline is touching it


# --- Pressure grid ------------------------------------------------------------------------
@dataclass(frozen=True)
class FrictionGrid:
    """Floor support cells: positions (K, 2) in the object frame and load shares (K,), sum 1."""

    points: np.ndarray
    weights: np.ndarray

    def __post_init__(self) -> None:
        pts = np.asarray(self.points, dtype=float)
        w = np.ascontiguousarray(self.weights, dtype=float)
        if pts.ndim != 2 or pts.shape[1] != 2 or w.shape != (len(pts),) or np.any(w < 0):
            raise ValueError("points must be (K, 2) and weights (K,) non-negative")
        object.__setattr__(self, "points", pts)
        object.__setattr__(self, "weights", w / w.sum())
        object.__setattr__(self, "x", np.ascontiguousarray(pts[:, 0]))
        object.__setattr__(self, "y", np.ascontiguousarray(pts[:, 1]))

    @property
    def centre_of_pressure(self) -> np.ndarray:
        return self.weights @ self.points


def _ccw(vertices: ArrayLike) -> np.ndarray:
    v = np.asarray(vertices, dtype=float)
    if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3:
        raise ValueError(f"vertices must have shape (N>=3, 2), got {v.shape}")
    w = np.roll(v, -1, axis=0)
    area2 = float((v[:, 0] * w[:, 1] - v[:, 1] * w[:, 0]).sum())
    if area2 == 0:
        raise ValueError("polygon has zero area")
    return v if area2 > 0 else v[::-1].copy()


def _inside(vertices: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Even-odd point-in-polygon test for pts (M, 2)."""
    px, py = pts[:, 0], pts[:, 1]
    inside = np.zeros(len(pts), dtype=bool)
    for a, b in zip(vertices, np.roll(vertices, -1, axis=0), strict=True):
        if a[1] == b[1]:
            continue
        crosses = (a[1] > py) != (b[1] > py)
        x_at = a[0] + (py - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
        inside ^= crosses & (px < x_at)
    return inside


def pressure_grid(
    vertices: ArrayLike,
    grid: int = DEFAULT_GRID,
    com_offset: ArrayLike | None = None,
    supersample: int = SUPERSAMPLE,
) -> FrictionGrid:
    """Square cells of side ``max(width, height) / grid`` over the polygon's bounding box.

    Each cell's share is the area of its part inside the polygon and its point that part's
    centroid (both from ``supersample``^2 samples per cell, so boundary cells count their
    inside fraction). With ``com_offset`` the pressure is linear, ``w_i (1 + g . a_i)`` with
    ``a_i`` from the area centroid and ``g`` putting the centre of pressure at ``com_offset``,
    the continuous form of ``push_env.world._pressure_weights``.
    """
    if int(grid) != grid or grid < 1 or int(supersample) != supersample or supersample < 1:
        raise ValueError(
            f"grid and supersample must be positive integers, got {grid}, {supersample}"
        )
    v = _ccw(vertices)
    lo, hi = v.min(axis=0), v.max(axis=0)
    h = float((hi - lo).max()) / int(grid)
    nx, ny = (int(k) for k in np.maximum(np.ceil((hi - lo) / h - 1e-9), 1))
    ss = int(supersample)
    sx = lo[0] + (np.arange(nx * ss) + 0.5) * h / ss
    sy = lo[1] + (np.arange(ny * ss) + 0.5) * h / ss
    gx, gy = np.meshgrid(sx, sy)
    pts = np.stack([gx.ravel(), gy.ravel()], axis=1)
    inside = _inside(v, pts).reshape(ny, ss, nx, ss).astype(float)
    count = inside.sum(axis=(1, 3))
    cx = (inside * gx.reshape(ny, ss, nx, ss)).sum(axis=(1, 3))
    cy = (inside * gy.reshape(ny, ss, nx, ss)).sum(axis=(1, 3))
    keep = count > 0
    points = np.stack([cx[keep] / count[keep], cy[keep] / count[keep]], axis=1)
    weights = count[keep] / count[keep].sum()
    if com_offset is not None and np.any(np.asarray(com_offset, dtype=float)):
        cog = np.asarray(com_offset, dtype=float)
        centroid = weights @ points
        a = points - centroid
        m = (weights[:, None, None] * a[:, :, None] * a[:, None, :]).sum(0)
        g = np.linalg.solve(m, cog - centroid)
        weights = weights * (1.0 + a @ g)
        if np.any(weights < 0):
            raise ValueError(
                f"com_offset {cog.tolist()} lies too far out: the floor pressure turns negative"
            )
        weights = weights / weights.sum()
    return FrictionGrid(points, weights)


# --- Geometry of the disc contact ----------------------------------------------------------
def contact_on_outline(vertices: np.ndarray, centre: np.ndarray) -> tuple[np.ndarray, float]:
    """The outline point nearest ``centre`` (object frame) and its distance."""
    a = vertices
    e = np.roll(vertices, -1, axis=0) - a
    t = np.clip(((centre - a) * e).sum(1) / (e * e).sum(1), 0.0, 1.0)
    q = a + t[:, None] * e
    d = np.hypot(*(centre - q).T)
    k = int(np.argmin(d))
    return q[k], float(d[k])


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

    def g_and_dg(w: float) -> tuple[float, float]:
        dot = a + w * b
        s2 = (dot * dot + c2) / b + _EPS_SPEED**2  # |v_i|^2 as a sum of squares: no cancellation
        pw = weights / np.sqrt(s2)
        return float(pw @ dot), float(pw @ ((c2 + _EPS_SPEED**2 * b) / s2))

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


# --- A whole push --------------------------------------------------------------------------
@dataclass(frozen=True)
class QuasiStaticPush:
    """A quasi-static push (world frame, SI units).

    ``travel`` (T,) is the pusher's travel past first contact at each recorded state, with the
    object's ``poses`` (T, 3), the ``contacts`` (T, 2) in the object frame, the contact
    ``forces`` (T, 2) on the object [N] in the world frame, and ``modes`` (T,): 0 no contact,
    1 sticking, 2 sliding (of the substep that led there; the first row is the first contact).
    """

    pose_before: np.ndarray
    pose_after: np.ndarray
    pusher_start: np.ndarray
    pusher_end: np.ndarray
    touched: bool
    missed: bool
    slid: bool  # the contact slid during some substep
    slide_travel: float  # [m] pusher travel during which the contact slid
    travel: np.ndarray
    poses: np.ndarray
    contacts: np.ndarray
    forces: np.ndarray
    modes: np.ndarray

    def pose_at(self, travel: float) -> np.ndarray:
        """Object pose after ``travel`` of pusher travel past first contact (linear between
        substeps; quasi-static, so a shorter push from the same start ends there)."""
        if not 0 <= travel <= self.travel[-1] + 1e-12:
            raise ValueError(f"travel {travel} outside [0, {self.travel[-1]}]")
        return np.array([np.interp(travel, self.travel, self.poses[:, k]) for k in range(3)])


def _rot(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def _advance(pose: np.ndarray, twist: np.ndarray, dist: float) -> np.ndarray:
    """Pose after moving with the body twist (per unit travel) over ``dist`` (SE(2) exp)."""
    vx, vy, w = twist * dist
    if abs(w) < 1e-12:
        local = np.array([vx, vy])
    else:
        sw, cw = math.sin(w), math.cos(w)
        local = np.array([sw * vx - (1 - cw) * vy, (1 - cw) * vx + sw * vy]) / w
    xy = pose[:2] + _rot(pose[2]) @ local
    return np.array([xy[0], xy[1], pose[2] + w])


class _Pusher:
    """The contact geometry of one push: polygon, disc, cells and the current state."""

    def __init__(self, vertices, cells, radius, direction, contact_friction):
        self.v = vertices
        self.cells = cells
        self.radius = radius
        self.d = direction
        self.mu_c = contact_friction

    def contact(self, pose: np.ndarray, centre: np.ndarray):
        rot = _rot(pose[2])
        local_c = rot.T @ (centre - pose[:2])
        point, dist = contact_on_outline(self.v, local_c)
        normal = (point - local_c) / dist
        return point, normal, dist, rot

    def project(self, pose: np.ndarray, centre: np.ndarray) -> np.ndarray:
        """Translate the object along the contact normal so the disc just touches it."""
        for _ in range(3):
            _, normal, dist, rot = self.contact(pose, centre)
            gap = self.radius - dist
            if abs(gap) < 1e-13:
                break
            shift = rot @ normal * gap
            pose = np.array([pose[0] + shift[0], pose[1] + shift[1], pose[2]])
        return pose

    def twist(self, pose: np.ndarray, centre: np.ndarray, warm):
        point, normal, dist, rot = self.contact(pose, centre)
        u = rot.T @ self.d
        if dist > self.radius + _CONTACT_TOL or u @ normal <= 0:
            return None, point
        return solve_contact(self.cells, point, normal, u, self.mu_c, warm), point


def quasistatic_push(
    vertices: ArrayLike,
    pose: ArrayLike,
    pusher_start: ArrayLike,
    direction: ArrayLike,
    stroke: float,
    *,
    floor_friction: float,
    contact_friction: float,
    pusher_radius: float,
    com_offset: ArrayLike | None = None,
    grid: int = DEFAULT_GRID,
    substep: float = DEFAULT_SUBSTEP,
    mass: float = OBJECT_MASS,
    reach: float | None = None,
    cells: FrictionGrid | None = None,
) -> QuasiStaticPush:
    """Push the polygon ``vertices`` (object frame) at ``pose`` with a disc, quasi-statically.

    The disc (``pusher_radius``) starts with its centre at ``pusher_start`` (world frame,
    clear of the object) and moves along ``direction`` until it touches the object, then
    ``stroke`` further: the semantics of ``PushWorld.push``. If it finds nothing within
    ``reach`` of travel (unlimited by default) the push is ``missed``. Coulomb floor friction
    ``floor_friction`` under the pressure of ``com_offset`` (see `pressure_grid`, or pass
    ``cells``), Coulomb contact friction ``contact_friction``; ``substep`` is the pusher travel
    per integration step [m]. Quasi-static: the object stops with the pusher, no slide.
    Only the contact forces depend on ``floor_friction`` and ``mass``; the motion does not.
    """
    if not (math.isfinite(stroke) and stroke >= 0):
        raise ValueError(f"stroke must be finite and >= 0, got {stroke!r}")
    if not (substep > 0 and pusher_radius > 0 and floor_friction >= 0 and contact_friction >= 0):
        raise ValueError("substep and pusher_radius must be positive, frictions >= 0")
    verts = _ccw(vertices)
    pose0 = np.asarray(pose, dtype=float).copy()
    start = np.asarray(pusher_start, dtype=float).copy()
    d = np.asarray(direction, dtype=float)
    d = d / math.hypot(d[0], d[1])
    if cells is None:
        cells = pressure_grid(verts, grid, com_offset)
    rot0 = _rot(pose0[2])
    local_start = rot0.T @ (start - pose0[:2])
    if _inside(verts, local_start[None])[0] or contact_on_outline(verts, local_start)[1] < (
        pusher_radius - _CONTACT_TOL
    ):
        raise ValueError("the pusher must start clear of the object")
    hit = sweep_to_contact(verts, local_start, rot0.T @ d, pusher_radius)
    if hit is None or (reach is not None and hit > reach):
        empty = np.zeros((0, 2))
        return QuasiStaticPush(
            pose0, pose0.copy(), start, start, False, True, False, 0.0,
            np.zeros(0), np.zeros((0, 3)), empty, empty, np.zeros(0, dtype=int),
        )  # fmt: skip
    pusher = _Pusher(verts, cells, pusher_radius, d, contact_friction)
    centre = start + hit * d
    q = pusher.project(pose0, centre)
    weight = floor_friction * mass * GRAVITY
    travel, poses, contacts, forces, modes = [0.0], [q], [], [], [0]
    contacts.append(pusher.contact(q, centre)[0])
    forces.append(np.zeros(2))
    done, slide, warm = 0.0, 0.0, None
    while done < stroke - 1e-12:
        h = min(substep, stroke - done)
        sol1, _ = pusher.twist(q, centre, warm)
        if sol1 is None:  # not pushing: the pusher moves on until it touches again
            rest = sweep_to_contact(verts, _rot(q[2]).T @ (centre - q[:2]), _rot(q[2]).T @ d,
                                    pusher_radius)  # fmt: skip
            h = stroke - done if rest is None or rest <= 0 else min(rest, stroke - done)
            centre = centre + h * d
            done += h
            travel.append(done)
            poses.append(q)
            contacts.append(pusher.contact(q, centre)[0])
            forces.append(np.zeros(2))
            modes.append(0)
            warm = None
            continue
        mid_centre = centre + 0.5 * h * d
        q_mid = pusher.project(_advance(q, sol1.twist, 0.5 * h), mid_centre)
        sol, point = pusher.twist(q_mid, mid_centre, sol1.twist)
        if sol is None:
            sol = sol1
        centre = centre + h * d
        q_new = _advance(q, sol.twist, h)
        _, normal, dist, rot = pusher.contact(q_new, centre)
        if dist < pusher_radius or (rot.T @ d) @ normal > 0:
            q_new = pusher.project(q_new, centre)
        q = q_new
        warm = sol.twist
        done += h
        slide += h if sol.sliding else 0.0
        travel.append(done)
        poses.append(q)
        contacts.append(pusher.contact(q, centre)[0])
        forces.append(_rot(q_mid[2]) @ sol.force * weight)
        modes.append(2 if sol.sliding else 1)
    return QuasiStaticPush(
        pose_before=pose0,
        pose_after=q,
        pusher_start=start,
        pusher_end=centre,
        touched=True,
        missed=False,
        slid=slide > 0,
        slide_travel=slide,
        travel=np.array(travel),
        poses=np.array(poses),
        contacts=np.array(contacts),
        forces=np.array(forces),
        modes=np.array(modes),
    )
