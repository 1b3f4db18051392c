"""``belief+spread`` for the batched model world: the planner's particles of every env, in one
numpy call a push.

:class:`SpreadVectorObservation` wraps a :class:`push_env.vector_env.ModelVectorEnv` as
:class:`agents.wrappers.SpreadObservation` wraps one env: the observation is the env's
(calibrated) belief observation with the spread of the planner's particles appended
(:meth:`agents.wrappers.PlannerInformation.spread`), the particles drawn around the believed
start and moved by every push executed through the planner's own models (each particle in its
world). All N envs' particles move together: one stacked-table call on N x P lines. Only the
observations and the actions reach it, never the env's world (sensorless).

The planner is the one :class:`agents.wrappers.PlannerInformation` builds (``robust`` by
default); its particle set, its worlds and its start draws are read from it, so the features are
those the one-env wrapper computes in pymunk at evaluation (``tests/test_vec_information.py``
holds them equal on the same pushes). A planner with process noise (random draws of its own
per push) is refused: the batch could not draw what each env's planner would.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv, VectorWrapper
from gymnasium.vector.utils import batch_space

from agents.base_planner import BasePlanner
from agents.wrappers import SPREAD_MAX, PlannerInformation
from baselines.sampling import decode_pose
from push_env.mechanics.frames import wrap_angle_mod

__all__ = ["SpreadVectorObservation"]


class SpreadVectorObservation(VectorWrapper):
    """The model world's observations with the planner's particle spread appended (see the
    module docstring). Actions, rewards and flags pass through; ``final_obs`` carries the
    spread of the episode's last push."""

    def __init__(self, env: VectorEnv, base: BasePlanner | None = None) -> None:
        super().__init__(env)
        inner = env.unwrapped
        self.task = inner.task
        self.batch = inner.batch
        self.information = PlannerInformation(self.task, base=base)
        pl = self.information.planner
        if any(v > 0 for v in pl.settings.process_noise):
            raise ValueError(
                f"the planner's process noise {pl.settings.process_noise} is drawn per env: "
                "the batched spread needs a planner without it"
            )
        self.planner = pl
        self.single_observation_space = self.information.observation_space(
            env.single_observation_space
        )
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        n, p = self.num_envs, pl._unit.shape[0]
        sxy, sth = (0.0, 0.0) if pl.closed_loop else pl.start_noise
        self._offsets = pl._unit * np.array([sxy, sxy, sth])  # (P, 3) around the believed start
        self.particles = np.zeros((n, p, 3))
        self._belief = np.zeros((n, 3))
        self._restart = np.zeros(n, bool)  # NEXT_STEP: envs whose next step is a reset

    # ------------------------------------------------------------------ the particles
    def _start(self, rows: np.ndarray, obs: np.ndarray) -> None:
        """Particles of envs ``rows`` around their believed start poses (their observations)."""
        belief = decode_pose(obs)
        self._belief[rows] = belief
        self.particles[rows] = belief[:, None, :] + self._offsets[None]

    def _move(self, actions: np.ndarray, rows: np.ndarray) -> None:
        """Particles of envs ``rows`` after their pushes ``actions``, executed from the last
        belief (each particle in its world; unchanged where the disc cannot reach the contact)."""
        if rows.size == 0:
            return
        pl = self.planner
        s, length = self.batch.decode(actions)
        s, length = s[rows], length[rows]
        reach = np.asarray(pl.polygon.reachable(s, self.task.pusher_radius), bool)
        rows, s, length = rows[reach], s[reach], length[reach]
        if rows.size == 0:
            return
        b = self._belief[rows]
        pts, nrm, _ = pl.polygon.point_at(s)
        cb, sb = np.cos(b[:, 2]), np.sin(b[:, 2])
        cwx = b[:, 0] + cb * pts[:, 0] - sb * pts[:, 1]  # contact in the world
        cwy = b[:, 1] + sb * pts[:, 0] + cb * pts[:, 1]
        dwx = cb * nrm[:, 0] - sb * nrm[:, 1]  # push direction in the world
        dwy = sb * nrm[:, 0] + cb * nrm[:, 1]
        parts = self.particles[rows]  # (K, P, 3)
        c, sn = np.cos(parts[..., 2]), np.sin(parts[..., 2])
        rx, ry = cwx[:, None] - parts[..., 0], cwy[:, None] - parts[..., 1]
        lx, ly = c * rx + sn * ry, -sn * rx + c * ry
        ldx = c * dwx[:, None] + sn * dwy[:, None]
        ldy = -sn * dwx[:, None] + c * dwy[:, None]
        shape = lx.shape
        ls = np.broadcast_to(length[:, None], shape).ravel()
        flat = (lx.ravel(), ly.ravel(), ldx.ravel(), ldy.ravel(), ls)
        if len(pl.models) == 1:
            rel = pl.models[0].displacement(*flat)
        elif pl._stacked is not None:  # one lookup in the stacked tables of the worlds
            layer = np.broadcast_to(pl._layer[None, :], shape).ravel()
            rel = pl._stacked.displacement(*flat, layer=layer)
        else:  # each world's particles through that world's model
            rel = np.empty((lx.size, 3))
            layer = np.broadcast_to(pl._layer[None, :], shape).ravel()
            for k, m in enumerate(pl.models):
                g = layer == k
                rel[g] = m.displacement(*(f[g] for f in flat))
        rel = rel.reshape(*shape, 3)
        out = np.empty_like(rel)
        out[..., 0] = parts[..., 0] + c * rel[..., 0] - sn * rel[..., 1]
        out[..., 1] = parts[..., 1] + sn * rel[..., 0] + c * rel[..., 1]
        out[..., 2] = wrap_angle_mod(parts[..., 2] + rel[..., 2])
        self.particles[rows] = out

    def spread(self) -> np.ndarray:
        """(N, 3) std of each env's particles along and across the path (at their mean's
        projection) and of their orientation, over the start noise's, clipped to SPREAD_MAX
        (:meth:`agents.wrappers.PlannerInformation.spread`, batched)."""
        p = self.particles
        mean = p[..., :2].mean(axis=1)
        path = self.task.path
        progress = np.asarray(self.batch.index.project(mean)[0], dtype=float)
        tangent = path.tangent_at(np.minimum(progress, path.length - 1e-6))
        dx, dy = p[..., 0] - mean[:, None, 0], p[..., 1] - mean[:, None, 1]
        tx, ty = tangent[:, None, 0], tangent[:, None, 1]
        along, across = dx * tx + dy * ty, dy * tx - dx * ty
        th = wrap_angle_mod(p[..., 2] - p[:, :1, 2])
        std = np.stack([along.std(axis=1), across.std(axis=1), th.std(axis=1)], axis=1)
        return np.minimum(std / self.information.scale, SPREAD_MAX)

    def _features(self, obs: np.ndarray, spread: np.ndarray) -> np.ndarray:
        return np.concatenate([obs.astype(np.float32), spread.astype(np.float32)], axis=1)

    # ------------------------------------------------------------------ the vector env API
    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        obs, info = self.env.reset(seed=seed, options=options)
        mask = (options or {}).get("reset_mask")
        rows = np.arange(self.num_envs) if mask is None else np.flatnonzero(mask)
        self._start(rows, obs[rows])
        self._restart[rows] = False
        return self._features(obs, self.spread()), info

    def step(
        self, actions: Any
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        obs, reward, term, trunc, info = self.env.step(actions)
        mode = self.env.metadata["autoreset_mode"]
        pushed = np.flatnonzero(~self._restart)
        self._move(np.asarray(actions), pushed)
        self._belief[pushed] = decode_pose(obs[pushed])
        if self.planner.closed_loop:  # the pose is sensed: the particles start again from it
            self._start(pushed, obs[pushed])
        done = term | trunc
        if mode == AutoresetMode.SAME_STEP and done.any():
            rows = np.flatnonzero(done)
            last = self.spread()
            final = info["final_obs"]
            for i in rows:  # the episode's last observation, with its last push's spread
                final[i] = self._features(final[i][None], last[i][None])[0]
            self._start(rows, obs[rows])
        restarted = np.flatnonzero(self._restart)
        if restarted.size:  # NEXT_STEP: these envs were reset by this step (their action ignored)
            self._start(restarted, obs[restarted])
        self._restart = done.copy() if mode == AutoresetMode.NEXT_STEP else np.zeros_like(done)
        return self._features(obs, self.spread()), reward, term, trunc, info
