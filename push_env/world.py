"""The pymunk push world: with :mod:`push_env.floor`, the only modules that import pymunk.

A top-down world with no gravity in the plane. The object is one rigid body built from the
convex parts of its polygon, held by the floor's Coulomb friction (:mod:`push_env.floor`: its
two models, ``WorldParams.floor_model``); the pusher is a kinematic disc that stands still for
``PUSHER_STOP_STEPS`` substeps at the end of a stroke before it backs off.

The world knows nothing of rewards, observations or beliefs: it executes pushes (and, for
``transit="unicycle"``, drives a unicycle robot) and reports what really happened.
"""

from __future__ import annotations

import math

import numpy as np
import pymunk
from pymunk._chipmunk import lib as _cp_lib

from push_env import constants as C
from push_env.floor import build_floor
from push_env.mechanics.frames import to_local, wrap_angle_mod
from push_env.mechanics.geometry import Polygon
from push_env.mechanics.transit import UnicycleParams, outer_loop_control
from push_env.world_params import PushResult, WorldParams

_cp_step = _cp_lib.cpSpaceStep
_OBJECT_TYPE, _PUSHER_TYPE = 1, 2  # pymunk collision types
_OBJECT_CATEGORY = 0b01
_PUSHER_CATEGORY = 0b10
_PARK = (1e4, 1e4)  # [m] where the pusher waits between pushes, far from everything


class PushWorld:
    """A pymunk space holding one pushed object, its floor friction and a disc pusher.

    Args:
        polygon: the object's footprint, centroid at the origin of its frame.
        params: physical parameters.
        cell_friction: optional per-friction-cell floor coefficients (same order as
            ``polygon.friction_cells``) for non-uniform floors; default uniform ``floor_friction``.
        com_offset: optional centre-of-mass offset from the polygon's centroid, in the object
            frame [m], for non-uniform density. The pose stays that of the polygon's frame.
    """

    def __init__(
        self,
        polygon: Polygon,
        params: WorldParams | None = None,
        *,
        cell_friction: np.ndarray | None = None,
        com_offset: tuple[float, float] | np.ndarray | None = None,
    ) -> None:
        self.polygon = polygon
        self.params = p = params or WorldParams()
        space = pymunk.Space()
        space.gravity = (0.0, 0.0)
        space.iterations = p.iterations
        space.collision_slop = C.COLLISION_SLOP
        space.damping = 1.0
        space.sleep_time_threshold = math.inf  # never sleep: keeps stepping deterministic

        cog = np.zeros(2) if com_offset is None else np.asarray(com_offset, dtype=float)
        # Moment about the centre of gravity: polygon moment about its centroid + parallel axis.
        moment = p.mass * (polygon.moment_per_mass + float(cog @ cog))
        body = pymunk.Body(p.mass, moment)
        body.center_of_gravity = (float(cog[0]), float(cog[1]))
        obj_filter = pymunk.ShapeFilter(categories=_OBJECT_CATEGORY)
        shapes = []
        for part in polygon.convex_parts():
            shape = pymunk.Poly(body, [tuple(map(float, v)) for v in part])
            shape.friction = 1.0  # pymunk multiplies frictions: the pusher carries mu_contact
            shape.elasticity = 0.0
            shape.filter = obj_filter
            shape.collision_type = _OBJECT_TYPE
            shapes.append(shape)
        space.add(body, *shapes)

        floor = build_floor(space, body, polygon, p, cog)
        self.cells: list[pymunk.Body] = floor.cells  # the Coulomb floor's cell bodies
        self.joints = floor.joints
        self.cell_anchors = floor.anchors
        self.cell_weights = weights = floor.weights  # share of the weight each cell carries
        self.set_cell_friction(
            np.full(len(weights), p.floor_friction) if cell_friction is None else cell_friction
        )

        pusher = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        pusher.position = _PARK
        disc = pymunk.Circle(pusher, p.pusher_radius)
        disc.friction = p.contact_friction
        disc.elasticity = 0.0
        disc.filter = pymunk.ShapeFilter(categories=_PUSHER_CATEGORY)
        disc.collision_type = _PUSHER_TYPE
        space.add(pusher, disc)
        self._touches = 0  # contacts begun between pusher and object (counted by pymunk)
        space.on_collision(_PUSHER_TYPE, _OBJECT_TYPE, begin=_count_touch, data=self)

        self._bound_radius = float(np.max(np.hypot(*polygon.vertices.T)))
        self.space = space
        self.body = body
        self.shapes = shapes
        self.pusher = pusher
        self.disc = disc
        self._query_filter = pymunk.ShapeFilter(mask=_OBJECT_CATEGORY)
        if self.cells:
            self.set_pose(np.zeros(3))  # the cell bodies onto their anchors

    def set_cell_friction(self, mu: np.ndarray) -> None:
        """Floor coefficient under each friction cell (for floors with patches)."""
        mu = np.asarray(mu, dtype=float)
        if mu.shape != self.cell_weights.shape or not np.all(np.isfinite(mu)) or np.any(mu < 0):
            raise ValueError(
                f"cell_friction must be {self.cell_weights.shape[0]} finite non-negative "
                f"coefficients (one per cell), got {mu!r}"
            )
        force = mu * self.params.mass * C.GRAVITY * self.cell_weights
        for joint, f in zip(self.joints, force, strict=True):
            joint.max_force = float(f)
        self.cell_friction = mu

    def cell_positions(self) -> np.ndarray:
        """World positions of the friction cells (N, 2)."""
        pose = self.pose
        c, s = math.cos(pose[2]), math.sin(pose[2])
        a = self.cell_anchors
        return np.stack(
            [pose[0] + c * a[:, 0] - s * a[:, 1], pose[1] + s * a[:, 0] + c * a[:, 1]], 1
        )

    # ------------------------------------------------------------------ state
    @property
    def pose(self) -> np.ndarray:
        """True pose [x, y, theta] of the object's frame (its polygon's centroid)."""
        b = self.body
        pos = b.local_to_world((0.0, 0.0))
        return np.array([pos[0], pos[1], wrap_angle_mod(b.angle)], dtype=float)

    def set_pose(self, pose: np.ndarray) -> None:
        """Place the object at rest at ``pose``."""
        x, y, th = (float(v) for v in pose)
        b = self.body
        b.angle = th
        # body.position is the origin of the body frame (the polygon's frame) in pymunk 7.
        b.position = (x, y)
        b.velocity = (0.0, 0.0)
        b.angular_velocity = 0.0
        self.space.reindex_shapes_for_body(b)
        if self.cells:
            for cell, (cx, cy) in zip(self.cells, self.cell_positions().tolist(), strict=True):
                cell.position = (cx, cy)
                cell.velocity = (0.0, 0.0)

    @property
    def at_rest(self) -> bool:
        b = self.body
        return b.velocity.length < C.REST_SPEED and abs(b.angular_velocity) < C.REST_SPEED / 0.1

    def _overlaps(self, centre: np.ndarray) -> bool:
        self.pusher.position = (float(centre[0]), float(centre[1]))
        self.space.reindex_shapes_for_body(self.pusher)
        hits = self.space.shape_query(self.disc)
        self.pusher.position = _PARK
        self.space.reindex_shapes_for_body(self.pusher)
        return any(h.shape is not None and h.shape.body is self.body for h in hits)

    def _sweep(self, start: np.ndarray, end: np.ndarray) -> float | None:
        """Fraction of start->end at which the disc first touches the object, or None."""
        hit = self.space.segment_query_first(
            (float(start[0]), float(start[1])),
            (float(end[0]), float(end[1])),
            self.params.pusher_radius,
            self._query_filter,
        )
        return None if hit is None else float(hit.alpha)

    # ------------------------------------------------------------------ actions
    def push(self, start: np.ndarray, direction: np.ndarray, length: float) -> PushResult:
        """Execute one push and simulate until the object is at rest.

        The pusher disc starts with its centre at ``start`` and moves along the unit vector
        ``direction`` at ``push_speed`` until it has travelled ``length`` past first contact
        with the object. The planned stroke is ``approach_gap + length``; the pusher looks for
        the object up to one more ``length`` beyond it (a sensorless robot with a bumper).
        If ``start`` overlaps the true object, the pusher is backed off along ``-direction``
        until clear and pushes to the planned end point. If it sweeps without touching, the
        push is ``missed`` and the object does not move (it is at rest and nothing touches it).
        """
        p = self.params
        start = np.asarray(start, dtype=float)
        d = np.asarray(direction, dtype=float)
        d = d / math.hypot(d[0], d[1])
        pose0 = self.pose
        planned = p.approach_gap + length
        overlap = self._overlaps(start)
        if overlap:
            end_planned = start + d * planned
            back = 2.0 * (p.pusher_radius + self._bound_radius)  # surely clear from here
            far = start - d * back
            alpha = self._sweep(far, start)
            # first touch along far->start; stop 1 mm short of it
            alpha = 0.0 if alpha is None else alpha
            start = far + d * max(alpha * back - 1e-3, 0.0)
            travel = float(np.dot(end_planned - start, d))
            contact_at = self._sweep(start, end_planned)
            contact_travel = travel if contact_at is None else contact_at * travel
        else:
            reach = planned + length
            alpha = self._sweep(start, start + d * reach)
            if alpha is None:
                sim_time = planned / p.push_speed
                return PushResult.missed_push(pose0, start, start + d * planned, planned, sim_time)
            contact_travel = alpha * reach
            travel = contact_travel + length
        n = max(1, math.ceil(travel / (p.push_speed * p.dt)))
        speed = travel / (n * p.dt)
        pusher = self.pusher
        pusher.position = (float(start[0]), float(start[1]))
        pusher.velocity = (float(d[0] * speed), float(d[1] * speed))
        self.space.reindex_shapes_for_body(pusher)
        _run_steps(self.space, p.dt, n)
        end = np.array(pusher.position, dtype=float)
        hold = C.PUSHER_STOP_STEPS
        if hold:
            pusher.velocity = (0.0, 0.0)
            _run_steps(self.space, p.dt, hold)
        sunk = self.penetration(end)
        if hold:
            held, sunk = self.relax(end, sunk)
            hold += held
        # Back off: the object decelerates at mu g away from the pusher, so parking the pusher
        # now is the same as reversing it (it can no longer catch up with the object).
        pusher.velocity = (0.0, 0.0)
        pusher.position = _PARK
        self.space.reindex_shapes_for_body(pusher)
        settle = self._settle()
        substeps = n + hold + settle
        return PushResult(
            pose_before=pose0,
            pose_after=self.pose,
            pusher_start=start,
            pusher_end=end,
            touched=True,
            overlap=overlap,
            missed=False,
            travel=travel,
            pushed=max(travel - contact_travel, 0.0),
            substeps=substeps,
            sim_time=substeps * p.dt,
            penetration=sunk,
        )

    def relax(self, centre: np.ndarray, sunk: float | None = None) -> tuple[int, float]:
        """Hold the pusher still at ``centre`` while it sits deeper than PUSHER_RELAX_DEPTH in
        the object (a contact begun in a stroke's last substeps: the solver removes ~6 % of an
        overlap a substep), at most PUSHER_MAX_HOLD_STEPS substeps. Returns the substeps held
        and the depth [m] then; ``sunk``: the depth now, if known."""
        sunk = self.penetration(centre) if sunk is None else sunk
        held = 0
        while held < C.PUSHER_MAX_HOLD_STEPS and sunk > C.PUSHER_RELAX_DEPTH:
            _run_steps(self.space, self.params.dt, 1)
            held += 1
            sunk = self.penetration(centre)
        return held, sunk

    def penetration(self, centre: np.ndarray) -> float:
        """[m] How deep a pusher disc centred at ``centre`` (world) sinks into the object now."""
        local = to_local(self.pose, np.asarray(centre, dtype=float)[None])
        return float(self.polygon.penetration(local, self.params.pusher_radius)[0])

    def _settle(self, chunk: int = 6) -> int:
        """Step until the object is at rest (or MAX_SETTLE_TIME); returns the steps taken."""
        dt = self.params.dt
        limit = math.ceil(C.MAX_SETTLE_TIME / dt)
        steps = 0
        while steps < limit and not self.at_rest:
            _run_steps(self.space, dt, chunk)
            steps += chunk
        return steps

    # ------------------------------------------------------------------ unicycle robot
    @property
    def robot_state(self) -> np.ndarray:
        """Pusher (robot) state [x, y, heading]."""
        b = self.pusher
        return np.array([b.position[0], b.position[1], b.angle], dtype=float)

    def place_robot(self, state: np.ndarray) -> None:
        b = self.pusher
        b.position = (float(state[0]), float(state[1]))
        b.angle = float(state[2])
        b.velocity = (0.0, 0.0)
        b.angular_velocity = 0.0
        self.space.reindex_shapes_for_body(b)

    def drive(self, ref: np.ndarray, params: UnicycleParams) -> tuple[np.ndarray, bool]:
        """Drive the robot (the pusher disc, a unicycle) along reference rows ``ref`` (T, 5).

        Each row is held for one physics step: the paper's outer-loop controller turns the
        tracking error into ``(v, w)``, the robot moves ``x' = v cos th, y' = v sin th,
        th' = w``, and pymunk resolves any contact with the object, so an unplanned collision
        really moves it. Returns the robot states (T, 3) and whether a contact with the object
        began during the drive.
        """
        body = self.pusher
        step = self.space.step
        dt = self.params.dt
        touches = self._touches
        states = np.empty((len(ref), 3))
        state = self.robot_state
        for k, row in enumerate(ref):
            v, w = outer_loop_control(state, row, params)
            th = state[2]
            body.velocity = (v * math.cos(th), v * math.sin(th))
            body.angular_velocity = w
            step(dt)
            pos = body.position
            state = np.array([pos[0], pos[1], body.angle])
            states[k] = state
        body.velocity = (0.0, 0.0)
        body.angular_velocity = 0.0
        return states, self._touches > touches

    def sweep_distance(
        self, start: np.ndarray, direction: np.ndarray, reach: float
    ) -> float | None:
        """Distance along ``direction`` at which the pusher disc from ``start`` first touches
        the object (a bumper's reading), or None within ``reach``."""
        end = np.asarray(start, dtype=float) + reach * np.asarray(direction, dtype=float)
        alpha = self._sweep(np.asarray(start, dtype=float), end)
        return None if alpha is None else alpha * reach

    def settle(self) -> int:
        """Simulate until the object is at rest; returns the steps taken."""
        return self._settle()

    def step_idle(self, seconds: float) -> None:
        """Simulate ``seconds`` with nothing touching the object (for tests of drift)."""
        _run_steps(self.space, self.params.dt, math.ceil(seconds / self.params.dt))


def _run_steps(space: pymunk.Space, dt: float, n: int) -> None:
    """``n`` calls of ``space.step(dt)``, with pymunk's per-step Python bookkeeping paid once.

    ``Space.step`` wraps ``cpSpaceStep`` with checks of newly added bodies and queues of
    objects added or removed from callbacks; none occur inside a push (our only callback
    counts contacts), so after one ordinary step the rest go straight to Chipmunk. This is
    pymunk 7's private API (hence the <8 bound); it is the same computation, bit for bit
    (tests/test_world.py compares it with plain ``space.step``).
    """
    if n <= 0:
        return
    space.step(dt)
    if n == 1:
        return
    step = _cp_step
    handle = space._space
    space._locked = True
    try:
        for _ in range(n - 1):
            step(handle, dt)
    finally:
        space._locked = False


def _count_touch(arbiter: pymunk.Arbiter, space: pymunk.Space, world: PushWorld) -> None:
    world._touches += 1
