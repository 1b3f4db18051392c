"""Rendering of the push env: frames of the object, its belief, the pusher and the path."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from push_env.mechanics.frames import to_world

RENDER_PAD = 0.8  # [m] margin around the path in rendered frames
RENDER_MARGIN = 0.1  # [m] the object and pusher keep at least this far from the frame's edge


class RenderMixin:
    """``render`` and ``close`` of :class:`push_env.env.SensorlessPushEnv` (it supplies
    ``render_mode``, ``path``, ``polygon``, the poses, ``world_params`` and ``_history``)."""

    def render(self) -> np.ndarray | None:
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode to make()")
            return None
        from push_env import render as R

        if self._render_bounds is None:
            self._render_size = self._frame_size()
            self._render_bounds = R.frame_bounds(self.path.waypoints, RENDER_PAD, self._render_size)
        outline = to_world(self.true_pose, self.polygon.vertices)
        believed = to_world(self.belief_pose, self.polygon.vertices)
        keep = [outline, believed]  # in view: the object, the belief and the whole pusher disc
        if self._pusher_xy is not None:
            r = self.world_params.pusher_radius
            keep.append(self._pusher_xy + np.array([[r, r], [-r, -r]]))
        self._render_bounds = R.grow_bounds(
            self._render_bounds, np.concatenate(keep), RENDER_MARGIN, self._render_size
        )
        frame = R.render_frame(
            object_outline=outline,
            belief_outline=believed,
            pusher=self._pusher_xy,
            pusher_radius=self.world_params.pusher_radius,
            path=self.path.waypoints,
            contacts=np.array(self._history["contacts"]).reshape(-1, 2),
            com_trail=np.array(self._history["true"])[:, :2],
            belief_trail=np.array(self._history["belief"])[:, :2],
            size=self._render_size,
            bounds=self._render_bounds,
        )
        if self.render_mode == "rgb_array":
            return frame
        if self._viewer is None:
            self._viewer = R.HumanViewer()
        self._viewer.show(frame)
        return None

    def _frame_size(self) -> tuple[int, int]:
        """(W, H) pixels: 800 wide, the height following the path's aspect (200 to 800)."""
        span = np.ptp(self.path.waypoints, axis=0) + 2 * RENDER_PAD
        h = int(np.clip(800 * span[1] / span[0], 200, 800)) if span[0] > 0 else 800
        return (800, h - h % 2)

    def close(self) -> None:
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None
