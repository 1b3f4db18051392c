"""A push model that is the world itself: pushes predicted by making them in a PushWorld.

The ``world-model`` policy's model (:mod:`baselines.registry`): the planner's own PushWorld of
the task's nominal parameters (never the env's world), so it needs pymunk, which this floor
may use.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from push_env.mechanics.frames import compose
from push_env.mechanics.geometry import Polygon
from push_env.world import PushWorld
from push_env.world_params import WorldParams

__all__ = ["WorldCloneModel"]


class WorldCloneModel:
    """Predict pushes by making them in a PushWorld of the task (the world as the model).

    The world is the planner's own, built from the task's parameters; each push is made from
    rest with the object at the origin (a uniform floor makes that exact). Same interface as
    :class:`push_env.mechanics.models.disc.DiscPushModel`.
    """

    name = "world"

    def __init__(self, polygon: Polygon, params: WorldParams) -> None:
        self.polygon = polygon
        self.params = params
        self.world = PushWorld(polygon, params)
        self.pushes = 0

    def __eq__(self, other: object) -> bool:
        """Equal when built from the same polygon and world parameters (the world is derived)."""
        if not isinstance(other, WorldCloneModel):
            return NotImplemented
        return (
            self.params == other.params
            and np.array_equal(self.polygon.vertices, other.polygon.vertices)
            and np.array_equal(self.polygon.offset, other.polygon.offset)
        )

    def __hash__(self) -> int:
        return hash((self.params, self.polygon.vertices.tobytes()))

    def displacement(self, cx: Any, cy: Any, dx: Any, dy: Any, length: Any) -> np.ndarray:
        """Pose after each push in the object's frame before it, (N, 3)."""
        cx, cy, dx, dy = (np.asarray(v, dtype=float).reshape(-1) for v in (cx, cy, dx, dy))
        length = np.broadcast_to(np.asarray(length, dtype=float), cx.shape)
        back = self.params.pusher_radius + self.params.approach_gap
        out = np.zeros((len(cx), 3))
        zero = np.zeros(3)
        for i in range(len(cx)):
            if length[i] <= 0:
                continue
            d = np.array([dx[i], dy[i]]) / math.hypot(dx[i], dy[i])
            self.world.set_pose(zero)
            res = self.world.push(np.array([cx[i], cy[i]]) - back * d, d, float(length[i]))
            out[i] = res.pose_after
        self.pushes += len(cx)
        return out

    def predict(
        self, pose: Any, contact: Any, direction: Any, length: Any, normal: Any = None
    ) -> np.ndarray:
        """World poses after the pushes, like :meth:`DiscPushModel.predict`."""
        p = np.atleast_2d(np.asarray(pose, dtype=float))
        c = np.atleast_2d(np.asarray(contact, dtype=float))
        d = np.atleast_2d(np.asarray(direction, dtype=float))
        ln = np.atleast_1d(np.asarray(length, dtype=float))
        n = max(len(p), len(c), len(d), len(ln))
        p, c, d = (np.broadcast_to(a, (n, a.shape[1])) for a in (p, c, d))
        rel = self.displacement(c[:, 0], c[:, 1], d[:, 0], d[:, 1], np.broadcast_to(ln, (n,)))
        out = compose(p, rel)
        batched = any(np.ndim(a) == 2 for a in (pose, contact, direction)) or np.ndim(length)
        return out if batched else out[0]
