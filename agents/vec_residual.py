"""The hybrid ``robust+residual`` in the batched model world: the planner's proposals for every
env, its particles' decisions batched (:class:`baselines.planner_batch.PlannerBatch`).

:class:`ResidualVectorAction` wraps a :class:`push_env.vector_env.ModelVectorEnv` as
:class:`agents.wrappers.ResidualAction` wraps one env: the agent's action is a bounded residual
added to the push the planner proposes (:func:`agents.wrappers.combine_batch`), the observation
is the env's (calibrated) belief with the planner particles' spread and its proposal appended.
Each env has its own planner state, moved by the pushes executed there (a push that is not the
proposal is followed through the planner's models); only the observations and the actions
reach it, never the env's world (sensorless). ``info["executed_action"]`` holds the pushes made.

Every env sees what the one-env wrapper would show it in the same world on the same pushes, bit
for bit (``tests/test_planner_batch.py``), so a residual trained here runs unchanged on the
planner in pymunk (:class:`agents.policy.PlannerInfoPolicy`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv, VectorWrapper
from gymnasium.vector.utils import batch_space

from agents.base_planner import BasePlanner
from agents.wrappers import (
    PlannerInformation,
    ResidualBounds,
    combine_batch,
    particle_spread,
)
from baselines.planner_batch import PlannerBatch
from baselines.sampling import decode_pose

__all__ = ["ResidualVectorAction"]


class ResidualVectorAction(VectorWrapper):
    """The model world's envs as the hybrid sees them (see the module docstring): actions are
    residuals in ``[-1, 1]^2``; ``final_obs`` carries the features of each episode's last
    observation (its proposal included)."""

    def __init__(
        self, env: VectorEnv, bounds: ResidualBounds | None = None, base: BasePlanner | None = None
    ) -> None:
        super().__init__(env)
        self.task = env.unwrapped.task
        self.bounds = bounds or ResidualBounds()
        self.information = PlannerInformation(self.task, propose=True, base=base)
        self.planner = self.information.planner
        self.planners = PlannerBatch(self.planner, self.num_envs)
        self.codec = self.task.codec
        self.single_observation_space = self.information.observation_space(
            env.single_observation_space
        )
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.single_action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        n = self.num_envs
        self.proposal = np.zeros((n, 2), np.float32)
        self._belief = np.zeros((n, 3))
        self._restart = np.zeros(n, bool)  # NEXT_STEP: envs whose next step is a reset

    # ------------------------------------------------------------------ the planner
    def _propose(self, rows: np.ndarray, obs: np.ndarray, start: bool) -> None:
        """The planner's next push for envs ``rows`` from their observations ``obs``: at an
        episode's start (or in closed loop) particles drawn around the belief, else the last
        push's outcome taken (``ParticlePlanner.predict``, per env)."""
        if rows.size == 0:
            return
        beliefs = np.stack([decode_pose(o) for o in np.asarray(obs, dtype=float)])
        if start or self.planner.closed_loop:
            self.planners.reset(rows, beliefs)
        else:
            self.planners.advance(rows)
        idx, lengths = self.planners.plan(rows, beliefs)
        for k, i in enumerate(rows):
            s = self.planner.s[idx[k]]
            self.proposal[i] = self.codec.encode(s, lengths[k]).astype(np.float32)
        self._belief[rows] = beliefs

    def _follow(self, rows: np.ndarray, executed: np.ndarray) -> None:
        """The particles of ``rows`` after pushes ``executed`` that were not their proposals."""
        if rows.size == 0:
            return
        decoded = [self.codec.decode(executed[i]) for i in rows]
        s = np.array([d[0] for d in decoded])
        length = np.array([d[1] for d in decoded])
        self.planners.follow(rows, self._belief[rows], s, length)

    def _features(self, i: int, obs: np.ndarray) -> np.ndarray:
        particles = self.planners.planners[i].particles
        spread = particle_spread(self.task, self.information.scale, particles)
        parts = [np.asarray(obs, np.float32).reshape(-1), spread.astype(np.float32)]
        return np.concatenate([*parts, self.proposal[i]])

    def _all_features(self, obs: np.ndarray) -> np.ndarray:
        return np.stack([self._features(i, obs[i]) for i in range(self.num_envs)])

    # ------------------------------------------------------------------ the vector env API
    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        obs, info = self.env.reset(seed=seed, options=options)
        mask = (options or {}).get("reset_mask")
        rows = np.arange(self.num_envs) if mask is None else np.flatnonzero(mask)
        self._propose(rows, obs[rows], start=True)
        self._restart[rows] = False
        return self._all_features(obs), info

    def step(
        self, actions: Any
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        executed = combine_batch(self.proposal, actions, self.bounds)
        obs, reward, term, trunc, info = self.env.step(executed)
        info["executed_action"] = executed
        pushed = np.flatnonzero(~self._restart)
        own = (executed[pushed] == self.proposal[pushed]).all(axis=1)
        self._follow(pushed[~own], executed)
        done = term | trunc
        if self.env.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP:
            going, ended = pushed[~done[pushed]], pushed[done[pushed]]
            self._propose(going, obs[going], start=False)
            if ended.size:  # the last observation's features, then the next episode's start
                final = info["final_obs"]
                last = np.stack([final[i] for i in ended])
                self._propose(ended, last, start=False)
                for k, i in enumerate(ended):
                    final[i] = self._features(i, last[k])
                self._propose(ended, obs[ended], start=True)
            self._restart[:] = False
        else:  # NEXT_STEP: envs that ended now are reset by the next step (its action ignored)
            self._propose(pushed, obs[pushed], start=False)
            restarted = np.flatnonzero(self._restart)
            self._propose(restarted, obs[restarted], start=True)
            self._restart = done.copy()
        return self._all_features(obs), reward, term, trunc, info
