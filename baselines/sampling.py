"""The paper's sampling planner (Algorithm 1) as a scripted policy with SB3's ``predict``."""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np

from push_env.mechanics.actions import ActionCodec, candidate_fractions
from push_env.mechanics.frames import wrap_angle
from push_env.mechanics.geometry import Polygon
from push_env.mechanics.models import PushModel, make_model
from push_env.mechanics.paths import Path
from push_env.tasks import Task

CRITERIA = ("lookahead", "path_distance")


def decode_pose(obs: np.ndarray) -> np.ndarray:
    """Observed poses [x, y, theta] (N,3) from SensorlessPush observations (N, D)."""
    obs = np.asarray(obs, dtype=float)
    return np.stack([obs[..., 0], obs[..., 1], np.arctan2(obs[..., 3], obs[..., 2])], axis=-1)


class SamplingPlanner:
    """Algorithm 1 of the paper: sample contacts on the perimeter, predict, pick the best.

    Each decision predicts the CoM after a push of ``step_size`` along the inward normal at
    each of ``n_candidates`` contacts evenly spaced on the perimeter (one vectorized model call)
    and picks the contact whose predicted CoM best follows the path.

    Criteria:
    - ``"lookahead"`` (default): distance from the predicted CoM to the path point
      ``lookahead`` metres (default one step) beyond the projection of the current pose. This is
      the paper's "closest to our ideal path" made progress-aware.
    - ``"path_distance"``: the paper's literal criterion, the predicted CoM's distance to the
      path. It makes no progress of its own: the best push is the one that stays on the path,
      often sideways or backwards, so an episode usually runs to ``max_pushes``.

    Candidates the pusher disc cannot reach (inside a concavity) are skipped, and so are those
    whose predicted rotation over the push exceeds the friction-cone half-angle
    ``atan(contact_friction)``: past that the push would leave the friction cone and slide,
    and the sticking model would not hold.

    The planner is sensorless: it decodes the *observed* pose from the observation and never
    reads the simulated world. It plans with its own ``model``; run it on an env whose
    ``belief_model`` is the same (``"paper"`` with ``model="paper"``, ``"limit_surface"`` with
    ``model="limit_surface"``), so that it plans from the belief its own model produces.
    """

    def __init__(
        self,
        polygon: Polygon,
        path: Path,
        *,
        step_size: float,
        model: str | PushModel = "paper",
        n_candidates: int = 1000,
        criterion: str = "lookahead",
        lookahead: float | None = None,
        pusher_radius: float,
        contact_friction: float,
        action_space: gym.Space | None = None,
        n_actions: int | None = None,
        push_length_action: bool = False,
        n_lengths: int = 1,
    ) -> None:
        if criterion not in CRITERIA:
            raise ValueError(f"criterion must be one of {list(CRITERIA)}, got {criterion!r}")
        if int(n_candidates) < 1:
            raise ValueError(f"n_candidates must be a positive integer, got {n_candidates!r}")
        self.polygon = polygon
        self.path = path
        self.step_size = float(step_size)
        self.model: PushModel = (
            make_model(
                model,
                friction_radius=polygon.friction_radius,
                contact_friction=contact_friction,
            )
            if isinstance(model, str)
            else model
        )
        self.criterion = criterion
        self.lookahead = self.step_size if lookahead is None else float(lookahead)
        self.max_rotation = math.atan(contact_friction)
        self.action_space = action_space
        self.codec = ActionCodec(self.step_size, push_length_action, n_actions, n_lengths)
        self.push_length_action = self.codec.push_length_action
        if n_actions is not None:  # discrete env: the candidates are its actions
            s = candidate_fractions(n_actions)
        else:
            s = polygon.sample_perimeter(int(n_candidates))
        reachable = polygon.reachable(s, pusher_radius)
        self._index = np.flatnonzero(reachable)  # action index of each kept candidate
        self.s = s[reachable]
        self.points, self.normals, _ = polygon.point_at(self.s)
        self.discrete = n_actions is not None
        # each candidate's action with a full step, encoded once (a per-decision encode
        # would cost more than the rest of predict outside the model call)
        self._actions = None if self.discrete else self.codec.encode(self.s).astype(np.float32)

    @classmethod
    def from_task(
        cls, task: Task, model: str | PushModel = "paper", n_candidates: int = 1000, **kwargs: Any
    ) -> SamplingPlanner:
        """A planner for ``task`` (its shape, path, step, pusher and assumed contact friction)."""
        return cls(
            task.polygon,
            task.path,
            step_size=task.step_size,
            model=model,
            n_candidates=n_candidates,
            pusher_radius=task.pusher_radius,
            contact_friction=task.contact_friction,
            action_space=task.action_space,
            n_actions=task.discrete_actions,
            push_length_action=task.push_length_action,
            n_lengths=task.codec.n_lengths,
            **kwargs,
        )

    @classmethod
    def from_env(
        cls, env: gym.Env, model: str | PushModel = "paper", n_candidates: int = 1000, **kwargs: Any
    ) -> SamplingPlanner:
        """:meth:`from_task` of ``env.unwrapped.task`` (never the env's world)."""
        return cls.from_task(env.unwrapped.task, model, n_candidates, **kwargs)

    # ------------------------------------------------------------------ planning
    def plan(self, pose: np.ndarray) -> tuple[int, float]:
        """Best candidate index (into ``self.s``) and push length for one observed pose."""
        pose = np.asarray(pose, dtype=float)
        length = self.step_size
        progress = float(self.path.project(pose[:2])[0])
        if self.push_length_action:
            remaining = float(np.hypot(*(self.path.end - pose[:2])))
            if progress + self.lookahead >= self.path.length:
                length = self.codec.nearest_length(float(np.clip(remaining, 1e-3, self.step_size)))
        pred = self.model.predict(pose, self.points, self.normals, length)
        if self.criterion == "lookahead":
            tx, ty = self.path.point_at(progress + self.lookahead)
            dx = pred[:, 0] - tx
            dy = pred[:, 1] - ty
            cost = dx * dx + dy * dy
        else:
            cost = np.abs(self.path.project(pred[:, :2])[1])
        turn = wrap_angle(pred[:, 2] - pose[2])
        cost[np.abs(turn) > self.max_rotation] += 1e3  # would leave the friction cone
        return int(np.argmin(cost)), length

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = False,
    ) -> tuple[np.ndarray, Any]:
        """SB3's ``PolicyPredictor.predict``: actions for one or a batch of observations."""
        obs = np.asarray(observation, dtype=float)
        single = obs.ndim == 1
        poses = decode_pose(obs.reshape(1, -1) if single else obs)
        actions = []
        for pose in poses:  # one planning decision per env of the batch
            i, length = self.plan(pose)
            if self.discrete:  # contact i's action with the stroke of the plan
                actions.append(self._index[i] * self.codec.n_lengths + self.codec.stroke(length))
                continue
            if length == self.step_size:
                actions.append(self._actions[i])
            else:  # a shorter stroke on the final approach (push_length_action)
                actions.append(self.codec.encode(self.s[i], length))
        dtype = np.int64 if self.discrete else np.float32
        out = np.asarray(actions, dtype=dtype)
        return (out[0] if single else out), state


class RandomPolicy:
    """Uniformly random contacts: the floor any learned or planned policy must beat."""

    def __init__(self, action_space: gym.Space, seed: int | None = None) -> None:
        self.action_space = action_space
        self._rng = np.random.default_rng(seed)

    @classmethod
    def from_task(cls, task: Task, seed: int | None = None) -> RandomPolicy:
        """Random contacts in ``task``'s action space."""
        return cls(task.action_space, seed)

    @classmethod
    def from_env(cls, env: gym.Env, seed: int | None = None) -> RandomPolicy:
        """:meth:`from_task` of ``env.unwrapped.task``."""
        return cls.from_task(env.unwrapped.task, seed)

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = False,
    ) -> tuple[np.ndarray, Any]:
        obs = np.asarray(observation)
        n = 1 if obs.ndim == 1 else obs.shape[0]
        space = self.action_space
        if isinstance(space, gym.spaces.Discrete):
            out = self._rng.integers(0, space.n, size=n)
        else:
            out = self._rng.uniform(space.low, space.high, size=(n, *space.shape))
            out = out.astype(space.dtype)
        return (out[0] if obs.ndim == 1 else out), state
