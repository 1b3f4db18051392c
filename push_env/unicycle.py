"""The unicycle push sequence (``transit="unicycle"``): transit, approach, push, back off.

The robot plans it from its belief: around the believed outline grown by the pusher radius
plus the safety margin (a visibility graph, :mod:`push_env.mechanics.transit`), to where the
contact's normal line leaves that margin; the world executes it with the paper's controller.
"""

from __future__ import annotations

import numpy as np

from push_env.mechanics.geometry import Polygon, to_local, to_world
from push_env.mechanics.transit import UnicycleParams, reference_trajectory, transit_route
from push_env.world import PushWorld
from push_env.world_params import PushResult, WorldParams

__all__ = ["UnicyclePush", "reverse_reference"]


class UnicyclePush:
    """The unicycle push of one task: ``polygon`` pushed by the robot of ``params``, keeping
    ``safety_margin`` [m] beyond the pusher radius during transit."""

    def __init__(
        self,
        polygon: Polygon,
        params: WorldParams,
        safety_margin: float,
        controller: UnicycleParams | None = None,
    ) -> None:
        self.polygon = polygon
        self.params = params
        self.safety_margin = float(safety_margin)
        self.controller = controller or UnicycleParams()
        self.safety_local = polygon.outline(params.pusher_radius + self.safety_margin)

    def clear_point(self, pose: np.ndarray, point: np.ndarray, outward: np.ndarray) -> np.ndarray:
        """First point from ``point`` along ``outward`` where the robot disc keeps the safety
        margin from the object believed at ``pose``."""
        need = self.params.pusher_radius + self.safety_margin
        steps = np.arange(0.0, 2.0 + 1e-9, 0.01)[:, None]  # [m] 1 cm resolution
        candidates = point + steps * outward
        dist = self.polygon.distance(to_local(pose, candidates))
        ok = np.flatnonzero(dist >= need - 1e-6)
        return candidates[ok[0] if len(ok) else -1] + 1e-6 * outward

    def push(
        self,
        world: PushWorld,
        belief: np.ndarray,
        predicted: np.ndarray,
        contact: np.ndarray,
        normal: np.ndarray,
        length: float,
    ) -> PushResult:
        """Transit around the believed safety margin, approach along the normal, push, back off.

        The robot plans with its belief: the safety polygon is the believed outline grown by
        the pusher radius plus ``safety_margin``; the shortest path around it (a visibility
        graph) leads to where the contact's normal line leaves the margin. Then it pushes along
        the normal until ``length`` past first contact (its bumper), and backs off until clear
        of the margin around ``predicted``, the pose its model predicts after the push.
        """
        p = self.params
        pose0 = world.pose
        safety = to_world(belief, self.safety_local)
        goal = self.clear_point(belief, contact - normal * p.pusher_radius, -normal)
        robot = world.robot_state
        heading = float(np.arctan2(normal[1], normal[0]))
        waypoints, escaped = transit_route(safety, robot[:2], goal)
        ref = reference_trajectory(
            waypoints, self.controller.cruise_speed, p.dt, heading, initial_heading=robot[2]
        )
        transit_states, transit_contact = world.drive(ref, self.controller)
        start = world.robot_state
        reach = float(np.hypot(*(goal - contact))) + p.approach_gap + 2 * length
        touch = world.sweep_distance(start[:2], normal, reach)
        travel = reach - length if touch is None else touch + length
        end = start[:2] + normal * travel
        ref = reference_trajectory(
            np.array([start[:2], end]), p.push_speed, p.dt, initial_heading=heading
        )
        push_states, _ = world.drive(ref, self.controller)
        held, sunk = world.relax(push_states[-1, :2])  # stands still while deep in the object
        back_to = self.clear_point(predicted, world.robot_state[:2], -normal)
        ref = reverse_reference(world.robot_state[:2], back_to, heading, p.push_speed, p.dt)
        back_states, _ = world.drive(ref, self.controller)
        settle = world.settle()
        substeps = len(transit_states) + len(push_states) + held + len(back_states) + settle
        path = np.concatenate([transit_states, push_states, back_states])[:, :2]
        return PushResult(
            pose_before=pose0,
            pose_after=world.pose,
            pusher_start=start[:2],
            pusher_end=push_states[-1, :2],
            touched=touch is not None,
            overlap=False,
            missed=touch is None,
            travel=travel,
            pushed=length if touch is not None else 0.0,
            substeps=substeps,
            sim_time=substeps * p.dt,
            robot_path=path,
            transit_contact=transit_contact,
            transit_escape=escaped,
            penetration=sunk,
        )


def reverse_reference(
    start: np.ndarray, end: np.ndarray, heading: float, speed: float, dt: float
) -> np.ndarray:
    """Reference rows [x, y, theta, v, w] for backing straight from ``start`` to ``end`` while
    facing ``heading`` (the robot reverses away from the object it just pushed)."""
    dist = float(np.hypot(*(end - start)))
    n = max(1, int(np.ceil(dist / (speed * dt))))
    k = np.arange(n + 1)[:, None] / n
    ref = np.zeros((n + 1, 5))
    ref[:, :2] = start + k * (end - start)
    ref[:, 2] = heading
    ref[:-1, 3] = -dist / (n * dt)
    return ref
