"""A whole quasi-static push, integrated over the pusher's travel."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from push_env.constants import GRAVITY, OBJECT_MASS
from push_env.mechanics.quasistatic._settings import _CONTACT_TOL, DEFAULT_GRID, DEFAULT_SUBSTEP
from push_env.mechanics.quasistatic.contact import (
    Outline,
    contact_on_outline,
    solve_contact,
    sweep_to_contact,
)
from push_env.mechanics.quasistatic.grid import FrictionGrid, _ccw, _inside, pressure_grid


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
    vx, vy, w = (float(k) * dist for k in twist)
    if abs(w) < 1e-12:
        lx, ly = vx, vy
    else:
        sw, cw = math.sin(w), math.cos(w)
        lx, ly = (sw * vx - (1 - cw) * vy) / w, ((1 - cw) * vx + sw * vy) / w
    x, y = _rot(pose[2]) @ (lx, ly)  # numpy's product (its rounding), not written out
    return np.array([pose[0] + x, pose[1] + y, pose[2] + w])


class _Pusher:
    """The contact geometry of one push: polygon, disc, cells and the current state."""

    def __init__(self, vertices, cells, radius, direction, contact_friction):
        self.v = vertices
        self.outline = Outline(vertices)
        self.cells = cells
        self.radius = radius
        self.d = direction
        self.mu_c = contact_friction
        self._last = None  # (pose, centre, result) of the latest contact query

    def contact(self, pose: np.ndarray, centre: np.ndarray):
        last = self._last
        if (
            last is not None
            and last[0][0] == pose[0]
            and last[0][1] == pose[1]
            and last[0][2] == pose[2]
            and last[1][0] == centre[0]
            and last[1][1] == centre[1]
        ):  # the same state as the query before (the loop asks twice per substep)
            return last[2]
        rot = _rot(pose[2])
        c, s = rot[0, 0], rot[1, 0]
        dx, dy = centre[0] - pose[0], centre[1] - pose[1]
        lx, ly = c * dx + s * dy, -s * dx + c * dy  # rot.T @ (centre - pose[:2])
        qx, qy, dist = self.outline.nearest(lx, ly)
        result = np.array([qx, qy]), np.array([(qx - lx) / dist, (qy - ly) / dist]), dist, rot
        self._last = (pose.copy(), centre.copy(), result)
        return result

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
        if dist > self.radius + _CONTACT_TOL:
            return None, point
        if u @ normal <= 0:  # the nearest edge is not pushed: is another touching one?
            pushed = self._pushed_contact(pose, centre, rot, u)
            if pushed is None:
                return None, point
            point, normal = pushed
        return solve_contact(self.cells, point, normal, u, self.mu_c, warm), point

    def _pushed_contact(self, pose, centre, rot, u):
        """In a concave corner the disc touches two edges; the nearest one (ties go to the
        first edge) may be one it moves away from while it pushes the other. Then the contact
        is the touching point pushed hardest (largest ``u . n``): (point, normal), or None if
        none is pushed. Without this the loop crept on by the sweep's ~1e-17 m to the other edge,
        forever (a Z push)."""
        lc = rot.T @ (centre - pose[:2])
        best, best_un = None, 0.0
        for qx, qy, d in self.outline.touching(lc[0], lc[1], self.radius + _CONTACT_TOL):
            if d <= 0:
                continue
            n = np.array([(qx - lc[0]) / d, (qy - lc[1]) / d])
            un = float(u @ n)
            if un > best_un:
                best, best_un = (np.array([qx, qy]), n), un
        return best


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
