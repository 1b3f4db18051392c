"""Choosing among whole plans by their foreseen end across the prior's worlds.

A sensorless planner sees the same observations in every episode of a task: its plan is fixed
before it starts, so it can be foreseen whole. :class:`PlanSelector` holds several particle
planners (:class:`baselines.particles.ParticlePlanner`, the same worlds with different
settings), pushes each through the task in imagination (the env's belief moved by the env's own
belief model, the particles by their worlds' models) and keeps the planner whose foreseen end
is best: the median end of the prior's core worlds off the goal, plus a price on the CVaR
(:func:`baselines.risk.cvar`) of every world's distance from it. A greedy planner judges each
push half a step ahead; the selector judges the plans by where they end.

The choice is made once per believed start (at build for the task's own start) and the chosen
planner then plans every push as usual, so a decision costs what its planner's does.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from baselines.particles import ParticlePlanner
from baselines.risk import cvar
from baselines.sampling import decode_pose
from push_env.tasks import Task

__all__ = ["PlanSelector"]


def _key(pose: np.ndarray) -> tuple[float, ...]:
    """A believed start as the env observes it (float32 position and heading's cos, sin)."""
    x, y, th = (float(v) for v in pose)
    return tuple(np.array([x, y, math.cos(th), math.sin(th)], dtype=np.float32).tolist())


class PlanSelector:
    """SB3's ``predict`` through the planner, of ``planners``, whose foreseen plan ends best.

    ``judge``: a particle planner whose particles and worlds judge every plan (None: each
    planner's own); ``core_worlds``: the first worlds of the judging models, the prior's core
    (0: all). A plan's score is the distance of the core particles' median end from the goal
    plus ``tail_weight`` times the CVaR at ``tail_level`` of every particle's distance."""

    def __init__(
        self,
        planners: Sequence[ParticlePlanner],
        task: Task,
        *,
        judge: ParticlePlanner | None = None,
        core_worlds: int = 0,
        tail_weight: float = 1.0,
        tail_level: float = 0.9,
    ) -> None:
        if not planners:
            raise ValueError("a selector needs at least one planner")
        if not (math.isfinite(tail_weight) and tail_weight >= 0):
            raise ValueError(f"tail_weight must be finite and >= 0, got {tail_weight!r}")
        if not (0.0 <= tail_level < 1.0):
            raise ValueError(f"tail_level must be in [0, 1), got {tail_level!r}")
        self.planners = list(planners)
        self.judge = judge
        self.task = task
        self.core_worlds = int(core_worlds)
        self.tail_weight = float(tail_weight)
        self.tail_level = float(tail_level)
        self._belief_model = task.belief()
        self._choices: dict[tuple[float, ...], int] = {}
        self.scores: dict[tuple[float, ...], list[float]] = {}
        self.chosen: ParticlePlanner = self.planners[0]
        self.choice = 0  # the chosen planner's index in ``planners``
        self.choose(np.array([*task.path.start, 0.0]))  # the env's believed start

    # ------------------------------------------------------------------ foreseeing
    def foresee(self, planner: ParticlePlanner, start: np.ndarray) -> np.ndarray:
        """The particles (N, 3) at the end of ``planner``'s plan from the believed ``start``:
        the env's belief moved by its belief model, each push as the env decodes it."""
        task, codec, judge = self.task, planner.codec, self.judge
        belief = np.asarray(start, dtype=float)
        if judge is not None:
            judge.reset(belief)
        for k in range(task.max_pushes):
            th = belief[2]
            obs = np.array([belief[0], belief[1], math.cos(th), math.sin(th)], dtype=np.float32)
            action, _ = planner.predict(obs, episode_start=np.array([k == 0]))
            s, length = codec.decode(action)
            point, normal, _ = task.polygon.point_at(np.array([s]))
            if judge is not None:
                judge.follow(belief, s, length)
            belief = np.asarray(
                self._belief_model.predict(belief, point[0], normal[0], length), dtype=float
            ).reshape(3)
            xy = belief[:2]
            near = math.hypot(*(xy - task.path.end)) <= task.tolerance
            if near or float(task.path.project(xy)[0]) >= task.path.length - 1e-9:
                break
        return (planner.foreseen if judge is None else judge.particles).copy()

    def score(self, planner: ParticlePlanner, final: np.ndarray) -> float:
        """A foreseen end's score [m] (least best): the core's median off the goal plus the
        priced tail of every particle's distance."""
        off = final[:, :2] - np.asarray(self.task.path.end)
        layer = np.arange(len(final)) % len((self.judge or planner).models)
        core = off[layer < self.core_worlds] if self.core_worlds else off
        bias = math.hypot(*np.median(core, axis=0))
        dist = np.hypot(off[:, 0], off[:, 1])[:, None]
        return bias + self.tail_weight * float(cvar(dist, self.tail_level)[0])

    def choose(self, start: np.ndarray) -> ParticlePlanner:
        """The planner whose plan from ``start`` ends best (chosen once per start)."""
        key = _key(start)
        if key not in self._choices:
            scores = [self.score(p, self.foresee(p, start)) for p in self.planners]
            self.scores[key] = scores
            self._choices[key] = int(np.argmin(scores))
        self.choice = self._choices[key]
        self.chosen = self.planners[self.choice]
        return self.chosen

    # ------------------------------------------------------------------ acting
    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = False,
    ) -> tuple[np.ndarray, Any]:
        """SB3's ``predict``: at an episode's start the plan is chosen, then pushed."""
        start = episode_start is not None and bool(np.asarray(episode_start).reshape(-1)[0])
        if start:
            obs = np.asarray(observation, dtype=float)
            self.choose(decode_pose(obs if obs.ndim == 1 else obs[0]))
        return self.chosen.predict(observation, state, episode_start, deterministic)

    @property
    def foreseen(self) -> np.ndarray:
        """The chosen planner's foreseen particles (:attr:`ParticlePlanner.foreseen`)."""
        return self.chosen.foreseen

    @property
    def mean(self) -> np.ndarray:
        """The chosen planner's mean pose (:attr:`ParticlePlanner.mean`)."""
        return self.chosen.mean

    @property
    def particles(self) -> np.ndarray | None:
        """The chosen planner's particles."""
        return self.chosen.particles

    @property
    def settings(self) -> Any:
        """The chosen planner's settings."""
        return self.chosen.settings
