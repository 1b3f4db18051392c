"""The quasi-static push world (``physics="quasistatic"``): the second world, in numpy.

The same interface as :class:`push_env.world.PushWorld` as the env uses it (``push``, ``pose``,
``set_pose``, ``at_rest``, ``settle``, ``cell_positions`` / ``set_cell_friction`` for floor
patches, ``com_offset``), built on the exact quasi-static reference
:func:`push_env.mechanics.quasistatic.quasistatic_push`: Coulomb friction at every cell of a
pressure grid, no inertia, so the object stops with the pusher (no slide after the push).

It has no robot to drive: the unicycle transit (``drive``, ``place_robot``) needs dynamics
the quasi-static model does not have, and an env with ``transit="unicycle"`` refuses it.
"""

from __future__ import annotations

import math

import numpy as np

from push_env import constants as C
from push_env.mechanics.frames import to_local, wrap_angle_mod
from push_env.mechanics.geometry import Polygon
from push_env.mechanics.quasistatic import (
    FrictionGrid,
    pressure_grid,
    quasistatic_push,
    sweep_to_contact,
)
from push_env.world_params import PushResult, WorldParams

__all__ = ["QuasiStaticWorld"]

_CLEARANCE = 1e-3  # [m] an overlapping start backs off to this short of the object (PushWorld)


class QuasiStaticWorld:
    """One object on a Coulomb floor, pushed quasi-statically by a disc (SI units).

    Args:
        polygon: the object's footprint, centroid at the origin of its frame.
        params: physical parameters (``mass`` and ``dt`` do not change the motion;
            ``floor_friction`` scales the forces only, its pattern under the cells does not).
        cell_friction: optional per-cell floor coefficients (``cell_positions`` order).
        com_offset: optional centre-of-mass offset from the centroid [m] (object frame): the
            floor pressure is linear with its centre there (``pressure_grid``).
        grid: floor cells across the object's longer side.
        substep: pusher travel per integration substep [m].
    """

    def __init__(
        self,
        polygon: Polygon,
        params: WorldParams | None = None,
        *,
        cell_friction: np.ndarray | None = None,
        com_offset: tuple[float, float] | np.ndarray | None = None,
        grid: int = C.QUASISTATIC_GRID,
        substep: float = C.QUASISTATIC_SUBSTEP,
    ) -> None:
        self.polygon = polygon
        self.params = params or WorldParams()
        self.substep = float(substep)
        self._pressure = pressure_grid(polygon.vertices, grid, com_offset)
        self.cell_anchors = self._pressure.points
        self.cell_weights = self._pressure.weights
        self._pose = np.zeros(3)
        self.set_cell_friction(
            np.full(len(self.cell_weights), self.params.floor_friction)
            if cell_friction is None
            else cell_friction
        )

    # ------------------------------------------------------------------ floor
    def set_cell_friction(self, mu: np.ndarray) -> None:
        """Floor coefficient under each cell (floor patches): the friction load of a cell is
        its pressure share times its coefficient."""
        mu = np.asarray(mu, dtype=float)
        if mu.shape != self.cell_weights.shape or not np.all(np.isfinite(mu)) or np.any(mu < 0):
            raise ValueError(
                f"cell_friction must be {self.cell_weights.shape[0]} finite non-negative "
                f"coefficients (one per cell), got {mu!r}"
            )
        load = self.cell_weights * mu
        if not load.sum() > 0:
            raise ValueError("cell_friction: the floor must hold the object somewhere")
        self._cells = FrictionGrid(self.cell_anchors, load)
        self._mean_mu = float(load.sum())  # [-] the floor's friction load per m g
        self.cell_friction = mu

    def cell_positions(self) -> np.ndarray:
        """World positions of the floor cells (N, 2)."""
        x, y, th = self._pose
        c, s = math.cos(th), math.sin(th)
        a = self.cell_anchors
        return np.stack([x + c * a[:, 0] - s * a[:, 1], y + s * a[:, 0] + c * a[:, 1]], 1)

    # ------------------------------------------------------------------ state
    @property
    def pose(self) -> np.ndarray:
        """True pose [x, y, theta] of the object's frame (its polygon's centroid)."""
        return np.array([self._pose[0], self._pose[1], wrap_angle_mod(self._pose[2])])

    def set_pose(self, pose: np.ndarray) -> None:
        """Place the object (always at rest) at ``pose``."""
        self._pose = np.array([float(v) for v in pose], dtype=float)

    @property
    def at_rest(self) -> bool:
        """Always: a quasi-static object moves only while pushed."""
        return True

    def settle(self) -> int:
        """Nothing to simulate: the object is at rest after every push. Returns 0 steps."""
        return 0

    def _local(self, points: np.ndarray) -> np.ndarray:
        x, y, th = self._pose
        c, s = math.cos(th), math.sin(th)
        d = np.asarray(points, dtype=float) - (x, y)
        return np.stack([c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1]], -1)

    def sweep_distance(
        self, start: np.ndarray, direction: np.ndarray, reach: float
    ) -> float | None:
        """Distance along ``direction`` at which the pusher disc from ``start`` first touches
        the object, or None within ``reach``."""
        local_d = self._local(np.asarray(direction, dtype=float) + self._pose[:2])
        hit = sweep_to_contact(
            self.polygon.vertices, self._local(start), local_d, self.params.pusher_radius
        )
        return None if hit is None or hit > reach else float(hit)

    def _overlaps(self, centre: np.ndarray) -> bool:
        local = self._local(np.asarray(centre, dtype=float))
        return bool(self.polygon.distance(local[None])[0] < self.params.pusher_radius)

    # ------------------------------------------------------------------ actions
    def penetration(self, centre: np.ndarray) -> float:
        """[m] How deep a pusher disc centred at ``centre`` (world) sinks into the object now."""
        local = to_local(self.pose, np.asarray(centre, dtype=float)[None])
        return float(self.polygon.penetration(local, self.params.pusher_radius)[0])

    def push(self, start: np.ndarray, direction: np.ndarray, length: float) -> PushResult:
        """One push, with :meth:`push_env.world.PushWorld.push`'s semantics: the disc from
        ``start`` moves along ``direction`` until ``length`` past first contact, looking for
        the object up to ``approach_gap + 2 length``; a start overlapping the object backs off
        along ``-direction`` until clear and pushes to the planned end point. The object stops
        with the pusher."""
        p = self.params
        start = np.asarray(start, dtype=float)
        d = np.asarray(direction, dtype=float)
        d = d / math.hypot(d[0], d[1])
        pose0 = self.pose
        planned = p.approach_gap + length
        overlap = self._overlaps(start)
        if overlap:
            end_planned = start + d * planned
            back = 2.0 * (p.pusher_radius + float(np.max(np.hypot(*self.polygon.vertices.T))))
            far = start - d * back
            touch = self.sweep_distance(far, d, back)
            start = far + d * max((0.0 if touch is None else touch) - _CLEARANCE, 0.0)
            reach = float((end_planned - start) @ d)
        else:
            reach = planned + length
        hit = self.sweep_distance(start, d, reach)
        if hit is None:
            return PushResult.missed_push(
                pose0, start, start + d * reach, reach, reach / p.push_speed, overlap=overlap
            )
        stroke = max(reach - hit, 0.0) if overlap else length
        res = quasistatic_push(
            self.polygon.vertices,
            self._pose,
            start,
            d,
            stroke,
            floor_friction=self._mean_mu,
            contact_friction=p.contact_friction,
            pusher_radius=p.pusher_radius,
            substep=self.substep,
            mass=p.mass,
            cells=self._cells,
        )
        self._pose = res.pose_after.copy()
        travel = hit + stroke
        return PushResult(
            pose_before=pose0,
            pose_after=self.pose,
            pusher_start=start,
            pusher_end=res.pusher_end,
            touched=True,
            overlap=overlap,
            missed=False,
            travel=travel,
            pushed=stroke,
            substeps=len(res.travel) - 1,
            sim_time=travel / p.push_speed,
            penetration=self.penetration(res.pusher_end),
        )
