"""The particle planner: pushes planned over a particle belief of the object's pose.

The particle planner (:class:`ParticlePlanner`) keeps particles of the true pose, drawn at
the start from the task's ``start_noise`` around the believed start. Each decision it
predicts, for every candidate push (contact, stroke) and every particle, where that particle
ends when the push the env will execute (placed on the env's belief) meets it, and picks the
push with the least expected squared distance to the path point a step ahead plus a price on
the spread of orientations; pushes whose outcome depends on the unknown pose error cost more.
It ends the episode (the env stops when its belief reaches the end) with the push that brings
the particles closest to the path's end, choosing the stroke too when the env has
``push_length_action``.

It is sensorless: it reads its task (:class:`push_env.tasks.Task`) and its observations, never
the simulated pose or the env's world.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import gymnasium as gym
import numpy as np

from baselines.particle_settings import ParticleSettings
from baselines.risk import cvar
from baselines.sampling import decode_pose
from push_env.mechanics.actions import ActionCodec, candidate_fractions
from push_env.mechanics.frames import wrap_angle_mod
from push_env.mechanics.geometry import Polygon
from push_env.mechanics.models.table import TabulatedModel
from push_env.mechanics.paths import Path
from push_env.tasks import Task

__all__ = ["ParticlePlanner", "ParticleSettings"]


class _Candidates(NamedTuple):
    """Candidate pushes and what the particles do under each (C candidates, P particles)."""

    index: np.ndarray  # (C,) contact index into the planner's ``s``
    length: np.ndarray  # (C,) [m] stroke past first contact
    outcome: np.ndarray  # (P, C, 3) particle poses after the push
    cost: np.ndarray  # (C,) path-following cost (``ParticlePlanner._candidates``)
    terminates: np.ndarray  # (C,) whether the env's belief may end the episode after it

    @classmethod
    def concatenate(cls, parts: list[_Candidates]) -> _Candidates:
        """All ``parts`` as one set, in order (the outcomes along the candidates' axis)."""
        fields = zip(*parts, strict=True)
        return cls(*(np.concatenate(f, axis=1 if k == 2 else 0) for k, f in enumerate(fields)))


class ParticlePlanner:
    """Plan pushes over a particle belief of the object's pose, through a push model.

    ``model`` is one model, or a sequence of models (the worlds of a physics prior,
    :mod:`calibrate.variants`): particle ``i`` then lives in world ``i % len(model)``, so every
    particle is a pose and a world, and a push is judged by its outcome across both. Each model
    needs ``displacement(cx, cy, dx, dy, length) -> (N, 3)`` (the pose after a push
    in the object frame, for pusher lines in that frame); ``belief_model`` (default ``model``)
    is the env's own, with which the planner foresees when the env's belief ends the episode.
    The planner decodes the env's belief from each observation: that is where the env will
    place the next push. Its particles are re-drawn at ``episode_start``; in between
    they follow the pushes it made (its own last action). With ``observation="true"`` the
    observation is the true pose and the particles collapse onto it at every step.
    """

    def __init__(
        self,
        polygon: Polygon,
        path: Path,
        model: Any,
        *,
        step_size: float,
        start_noise: tuple[float, float],
        tolerance: float,
        pusher_radius: float,
        settings: ParticleSettings | None = None,
        push_length_action: bool = False,
        n_actions: int | None = None,
        n_lengths: int = 1,
        closed_loop: bool = False,
        belief_model: Any = None,
    ) -> None:
        models = list(model) if isinstance(model, list | tuple) else [model]
        if not models or not all(hasattr(m, "displacement") for m in models):
            raise ValueError(f"model must have a displacement method, got {model!r}")
        if belief_model is not None and not hasattr(belief_model, "predict"):
            raise ValueError(f"belief_model must have a predict method, got {belief_model!r}")
        if not (math.isfinite(step_size) and step_size > 0):
            raise ValueError(f"step_size must be positive, got {step_size!r}")
        self.settings = st = settings or ParticleSettings()
        if len(models) > st.n_particles:
            raise ValueError(
                f"{len(models)} models need at least as many particles, got {st.n_particles}"
            )
        self.polygon = polygon
        self.path = path
        self.model = model
        self.models = models
        self._groups = [np.arange(k, st.n_particles, len(models)) for k in range(len(models))]
        self._stacked = TabulatedModel.stack_tables(models)
        self._layer = np.arange(st.n_particles) % len(models)  # each particle's world
        if st.end_worlds > len(models):
            raise ValueError(f"end_worlds {st.end_worlds} > the {len(models)} worlds")
        # the particles the last push places on the goal (None: all)
        self._core = np.flatnonzero(self._layer < st.end_worlds) if st.end_worlds else None
        self.belief_model = models[0] if belief_model is None else belief_model
        self.step_size = float(step_size)
        self.tolerance = float(tolerance)
        self.pusher_radius = float(pusher_radius)  # [m] the disc that must reach a contact
        self.codec = ActionCodec(step_size, bool(push_length_action), n_actions, n_lengths)
        self.push_length_action = self.codec.push_length_action
        self.closed_loop = bool(closed_loop)
        self.lookahead = self.step_size * st.lookahead_steps
        self.gyration2 = float(polygon.moment_per_mass)  # [m^2]
        if n_actions is not None:
            s = candidate_fractions(n_actions)
        else:
            s = polygon.sample_perimeter(st.n_contacts)
        keep = polygon.reachable(s, pusher_radius)
        self._index = np.flatnonzero(keep)
        self.discrete = n_actions is not None
        self.s = s[keep]
        self.points, self.normals, _ = polygon.point_at(self.s)
        rng = np.random.default_rng(st.seed)
        half = (st.n_particles + 1) // 2
        z = rng.standard_normal((half, 3))
        z = np.concatenate([z, -z])[: st.n_particles]  # antithetic: the mean stays at the belief
        if st.n_particles == 1:
            z[:] = 0.0
        self._unit = z
        self._noise_rng = np.random.default_rng(st.seed + 1)
        self.start_noise = (float(start_noise[0]), float(start_noise[1]))
        self.particles: np.ndarray | None = None
        self._next: np.ndarray | None = None
        self._declined = 0
        self.decisions = 0

    @classmethod
    def from_task(
        cls, task: Task, model: Any, settings: ParticleSettings | None = None
    ) -> ParticlePlanner:
        """A planner for ``task`` (shape, path, step, start noise, pusher) predicting with
        ``model``; it foresees the episode's end with the task's belief model (the env's).

        Any transit: with ``"unicycle"`` the robot drives to the same pusher line and pushes the
        same stroke past first contact, so the planner's model of the push holds unchanged."""
        return cls(
            task.polygon,
            task.path,
            model,
            step_size=task.step_size,
            start_noise=task.start_noise,
            tolerance=task.tolerance,
            pusher_radius=task.pusher_radius,
            settings=settings,
            push_length_action=task.push_length_action,
            n_actions=task.discrete_actions,
            n_lengths=task.codec.n_lengths,
            closed_loop=task.closed_loop,
            belief_model=task.belief(),
        )

    @classmethod
    def from_env(
        cls, env: gym.Env, model: Any, settings: ParticleSettings | None = None
    ) -> ParticlePlanner:
        """:meth:`from_task` of ``env.unwrapped.task`` (never the env's world)."""
        return cls.from_task(env.unwrapped.task, model, settings)

    # ------------------------------------------------------------------ belief
    def reset(self, belief: np.ndarray) -> None:
        """Particles around the believed start pose, from the task's start noise."""
        sxy, sth = (0.0, 0.0) if self.closed_loop else self.start_noise
        self.particles = np.asarray(belief, dtype=float) + self._unit * np.array([sxy, sxy, sth])
        self._next = None
        self._declined = 0

    def _advance(self) -> None:
        """Particles after the last push (computed when it was chosen), plus process noise."""
        if self._next is None:
            return
        p = self._next
        sp, sa = self.settings.process_noise
        if sp > 0 or sa > 0:
            p = p + self._noise_rng.standard_normal(p.shape) * np.array([sp, sp, sa])
            p[:, 2] = wrap_angle_mod(p[:, 2])
        self.particles = p
        self._next = None

    # ------------------------------------------------------------------ planning
    def follow(self, belief: np.ndarray, s: float, length: float) -> None:
        """Move the particles along a push the env made from ``belief`` at perimeter fraction
        ``s`` with stroke ``length`` (anyone's: a plan judged in this planner's worlds)."""
        pt, nrm, _ = self.polygon.point_at(np.array([float(s)]))
        out = self._outcomes(belief, np.zeros(1, dtype=int), np.array([length]), (pt, nrm))
        self.particles = out[:, 0]
        self.particles[:, 2] = wrap_angle_mod(self.particles[:, 2])

    def _outcomes(
        self, belief: np.ndarray, idx: np.ndarray, lengths: np.ndarray, lines: Any = None
    ) -> np.ndarray:
        """Particle poses (P, C, 3) after candidate pushes ``idx`` with strokes ``lengths``,
        each executed by the env from its ``belief`` (``lines``: the pushes' contacts and
        normals instead, object frame)."""
        parts = self.particles
        assert parts is not None
        cb, sb = math.cos(belief[2]), math.sin(belief[2])
        pts, nrm = (self.points[idx], self.normals[idx]) if lines is None else lines
        cwx = belief[0] + cb * pts[:, 0] - sb * pts[:, 1]  # contact in the world
        cwy = belief[1] + sb * pts[:, 0] + cb * pts[:, 1]
        dwx = cb * nrm[:, 0] - sb * nrm[:, 1]  # push direction in the world
        dwy = sb * nrm[:, 0] + cb * nrm[:, 1]
        c, s = np.cos(parts[:, 2])[:, None], np.sin(parts[:, 2])[:, None]
        rx = cwx[None] - parts[:, 0, None]
        ry = cwy[None] - parts[:, 1, None]
        lx, ly = c * rx + s * ry, -s * rx + c * ry
        ldx, ldy = c * dwx[None] + s * dwy[None], -s * dwx[None] + c * dwy[None]
        shape = lx.shape
        ls = np.broadcast_to(lengths, shape)
        if len(self.models) == 1:
            rel = (
                self.models[0]
                .displacement(lx.ravel(), ly.ravel(), ldx.ravel(), ldy.ravel(), ls.ravel())
                .reshape(*shape, 3)
            )
        elif self._stacked is not None:  # one lookup in the stacked tables of the worlds
            layer = np.broadcast_to(self._layer[:, None], shape).ravel()
            rel = self._stacked.displacement(
                lx.ravel(), ly.ravel(), ldx.ravel(), ldy.ravel(), ls.ravel(), layer=layer
            ).reshape(*shape, 3)
        else:  # each world's particles through that world's model
            rel = np.empty((*shape, 3))
            for m, g in zip(self.models, self._groups, strict=True):
                rel[g] = m.displacement(
                    lx[g].ravel(), ly[g].ravel(), ldx[g].ravel(), ldy[g].ravel(), ls[g].ravel()
                ).reshape(len(g), shape[1], 3)
        out = np.empty_like(rel)
        out[..., 0] = parts[:, 0, None] + c * rel[..., 0] - s * rel[..., 1]
        out[..., 1] = parts[:, 1, None] + s * rel[..., 0] + c * rel[..., 1]
        out[..., 2] = parts[:, 2, None] + rel[..., 2]
        return out

    def _terminates(self, belief: np.ndarray, idx: np.ndarray, lengths: np.ndarray) -> np.ndarray:
        """Whether the env's belief after each candidate may end the episode: the env's test,
        with ``end_margin`` to spare (in closed loop the observed pose is not the prediction)."""
        pred = np.atleast_2d(
            self.belief_model.predict(belief, self.points[idx], self.normals[idx], lengths)
        )
        end = self.path.end
        margin = self.settings.end_margin
        near = np.hypot(pred[:, 0] - end[0], pred[:, 1] - end[1]) <= self.tolerance + margin
        progress = np.asarray(self.path.project(pred[:, :2])[0])
        return near | (progress >= self.path.length - margin - 1e-9)

    def _candidates(
        self,
        belief: np.ndarray,
        idx: np.ndarray,
        lengths: np.ndarray,
        target: np.ndarray,
        tangent: np.ndarray,
    ) -> _Candidates:
        """Pushes ``idx`` with strokes ``lengths`` from ``belief``: the particles' outcomes, the
        cost (mean squared error to ``target``, the part across ``tangent`` weighted, plus the
        price of the orientations' variance) and whether the env may end the episode."""
        out = self._outcomes(belief, idx, lengths)
        ex, ey = out[..., 0] - target[0], out[..., 1] - target[1]
        along = ex * tangent[0] + ey * tangent[1]
        across = ey * tangent[0] - ex * tangent[1]
        d2 = along * along + self.settings.lateral_weight * across * across
        var = wrap_angle_mod(out[..., 2] - out[:1, :, 2]).var(axis=0)
        cost = d2.mean(axis=0) + self.settings.orientation_weight * self.gyration2 * var
        if self.settings.risk_weight > 0:  # the worst particles' error, priced too
            cost = cost + self.settings.risk_weight * cvar(d2, self.settings.risk_level)
        return _Candidates(idx, lengths, out, cost, self._terminates(belief, idx, lengths))

    def aim(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The particles' mean position, the path point ``lookahead`` past its projection
        (the target of the next push) and the path's tangent there."""
        parts = self.particles
        assert parts is not None
        mean = parts[:, :2].mean(axis=0)
        progress = float(self.path.project(mean)[0])
        ahead = min(progress + self.lookahead, self.path.length)
        target = self.path.point_at(ahead)
        tangent = self.path.tangent_at(min(ahead, self.path.length - 1e-6))
        return mean, target, tangent

    def plan(self, belief: np.ndarray) -> tuple[int, float]:
        """Candidate index (into ``self.s``) and stroke of the next push."""
        mean, target, tangent = self.aim()
        n = len(self.s)
        first = self._candidates(belief, np.arange(n), np.full(n, self.step_size), target, tangent)
        return self.choose(belief, first, mean, target, tangent)

    def choose(
        self,
        belief: np.ndarray,
        first: _Candidates,
        mean: np.ndarray,
        target: np.ndarray,
        tangent: np.ndarray,
    ) -> tuple[int, float]:
        """The push of :meth:`plan` from its full-stroke candidates ``first`` (every contact)
        and its :meth:`aim`: the cheapest that does not end the episode, or, near the end,
        the best that does (strokes of every length tried on the final approach)."""
        st = self.settings
        out = first.outcome
        end = self.path.end
        to_end = float(np.hypot(*(mean - end)))
        cand = [first]
        if self.push_length_action and to_end < 2.0 * self.step_size:
            # the final approach: the contacts best for the end, with every stroke
            near = out if self._core is None else out[self._core]
            e2 = ((near[..., 0] - end[0]) ** 2 + (near[..., 1] - end[1]) ** 2).mean(axis=0)
            best = np.argsort(e2)[: st.n_end_contacts]
            if self.discrete:  # the strokes the action space has
                ls = self.codec.lengths()
            else:
                ls = self.step_size * np.arange(1, st.n_end_lengths + 1) / st.n_end_lengths
            idx, lens = np.repeat(best, len(ls)), np.tile(ls, len(best))
            cand.append(self._candidates(belief, idx, lens, target, tangent))
        idx, lens, outs, costs, terms = _Candidates.concatenate(cand)
        choice = int(np.argmin(costs + np.where(terms, np.inf, 0.0))) if (~terms).any() else -1
        if terms.any():  # pushes after which the env stops: end with the best, if close
            core = outs if self._core is None else outs[self._core]
            ex, ey = core[..., 0] - end[0], core[..., 1] - end[1]
            if st.end_statistic == "median":
                dist = np.hypot(ex, ey)
                score = dist.mean(axis=0)
                if st.end_risk_weight > 0:  # every world's worst, the core's or not
                    far = np.hypot(outs[..., 0] - end[0], outs[..., 1] - end[1])
                    score = score + st.end_risk_weight * cvar(far, st.risk_level)
                score = np.where(terms, score, np.inf)
                k = int(np.argmin(score))
                bias = math.hypot(float(np.median(ex[:, k])), float(np.median(ey[:, k])))
            else:
                rms = np.where(terms, np.sqrt((ex * ex + ey * ey).mean(axis=0)), np.inf)
                k = int(np.argmin(rms))
                bias = math.hypot(float(ex[:, k].mean()), float(ey[:, k].mean()))
            # the bar rises with every push declined, so the episode surely ends
            if choice < 0 or bias <= st.accept_error * (1 + self._declined):
                choice = k
            else:
                self._declined += 1
        self._next = outs[:, choice].copy()
        self._next[:, 2] = wrap_angle_mod(self._next[:, 2])
        return int(idx[choice]), float(lens[choice])

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = False,
    ) -> tuple[np.ndarray, Any]:
        """SB3's ``predict`` for one env (a stateful belief cannot serve a batch)."""
        obs = np.asarray(observation, dtype=float)
        single = obs.ndim != 2
        if not single:
            if obs.shape[0] != 1:
                raise ValueError(
                    f"ParticlePlanner serves one env at a time, got a batch of {obs.shape[0]}"
                )
            obs = obs[0]
        belief = decode_pose(obs)
        start = self.particles is None or (
            episode_start is not None and bool(np.asarray(episode_start).reshape(-1)[0])
        )
        if start or self.closed_loop:
            self.reset(belief)
        else:
            self._advance()
        i, length = self.plan(belief)
        self.decisions += 1
        if self.discrete:  # contact i's action with the stroke of the plan
            action: Any = np.int64(
                self._index[i] * self.codec.n_lengths + self.codec.stroke(length)
            )
        else:
            action = self.codec.encode(self.s[i], length).astype(np.float32)
        return (action if single else np.asarray([action])), state

    @property
    def foreseen(self) -> np.ndarray:
        """The particles (N, 3) as the planner foresees them after its last chosen push."""
        p = self.particles if self._next is None else self._next
        if p is None:
            raise RuntimeError("no particles yet: call predict() first")
        return p

    @property
    def mean(self) -> np.ndarray:
        """Mean pose of the particles [x, y, theta] (the orientation as a circular mean)."""
        p = self.foreseen
        th = math.atan2(float(np.sin(p[:, 2]).mean()), float(np.cos(p[:, 2]).mean()))
        return np.array([p[:, 0].mean(), p[:, 1].mean(), th])
