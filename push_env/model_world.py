"""The model world (``physics="model"``): N envs pushed at once by the identified push model.

Instead of pymunk, the object moves by the calibrated table model that ``robust`` plans with
(the disc model fitted to the world plus its residual table, post-push slide included), for
the shipped shapes and any shape ``calibrate`` identifies (identified once and cached, as for
the planners). Everything is numpy over the N envs: one :meth:`ModelBatch.step` is one push
of every env. The models come from the floor above, through :func:`register_world_models`:
``import calibrate`` registers :func:`calibrate.world_models.world_model`.

What the robot does not know is drawn per env, as ``randomize`` draws it for the pymunk env
(:func:`push_env.randomize.draw_world`, from the env's own generator): the centre-of-mass
offset and the two friction coefficients pick the nearest of the model's layers, worlds of
the prior they span (the variant models of :mod:`calibrate.variants`); floor patches change
the floor coefficient of each push (the patch under the CoM when the push starts); the
actuation errors are those of :func:`push_env.randomize.perturb_push`. On top, every push
carries a model-error noise of the size of the model's held-out one-push error against pymunk
(``MODEL_ERROR_STD``), so that a policy cannot exploit the model being exact. The policy sees
none of it.

Env ``i`` draws only from its own generator (seeded ``seed + i`` by the vector env), at reset,
so its trajectory does not depend on how many envs run beside it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from push_env.config import PushTaskConfig
from push_env.constants import MIN_PUSH_LENGTH
from push_env.mechanics.frames import compose, wrap_angle_atan2
from push_env.mechanics.models import _kernels
from push_env.mechanics.models._inputs import clip
from push_env.mechanics.models._obs_kernel import path_points
from push_env.mechanics.models._path_kernel import path_arrays
from push_env.mechanics.models._push_kernel import polygon_arrays
from push_env.mechanics.models.table import TabulatedModel
from push_env.path_index import PathIndex
from push_env.randomize import draw_world
from push_env.step_terms import observe, reward_terms, terminated
from push_env.tasks import Task

__all__ = ["MODEL_ERROR_STD", "ModelBatch", "register_world_models", "world_model"]

# [m, m, rad] per full step (scaled by stroke / step_size), object frame: the std of the
# calibrated model's one-push error against pymunk on 400 held-out pushes of the default task,
# calibrate.world_models.model_error_std(Task.make(), 400, seed=1) (docs/model-world.md)
MODEL_ERROR_STD = np.array([1.114e-3, 1.202e-3, 2.286e-3])
_N_NOISE = 5  # per push: contact, angle, model error x, y, theta (standard normals)


WorldModels = Callable[[Task, dict[str, Any]], tuple[TabulatedModel, np.ndarray | None]]
_WORLD_MODELS: list[WorldModels] = []  # the provider registered by calibrate (one floor up)


def register_world_models(provider: WorldModels) -> None:
    """Set the function that gives the model world's push model of a task and ``randomize``
    option: the table model and, if the physics is drawn, its layers' worlds (K, 4) (CoM x,
    y [m], contact and floor coefficient). ``calibrate`` registers its own on import."""
    _WORLD_MODELS[:] = [provider]


def world_model(task: Task, randomize: dict[str, Any]) -> tuple[TabulatedModel, np.ndarray | None]:
    """The registered provider's push model of ``task`` (ValueError if none is registered)."""
    if not _WORLD_MODELS:
        raise ValueError(
            "physics='model' moves the object by the calibrated push models, which the "
            "calibrate package provides: import calibrate first"
        )
    return _WORLD_MODELS[0](task, randomize)


@dataclass
class _Draw:
    """What env i drew at reset: start-pose noise, its world and its episode's push noise."""

    start: np.ndarray
    com: np.ndarray
    contact_friction: float
    floor_friction: float
    patches: np.ndarray | None
    noise: np.ndarray


class ModelBatch:
    """N envs of one task in the model world; the state is arrays of N rows.

    ``rngs[i]`` is env i's generator (set by the caller before :meth:`reset`). :meth:`reset`
    and :meth:`step` return observations, rewards, flags and an info dict of arrays with the
    single env's keys (``final_error`` is NaN where the episode goes on).
    """

    def __init__(self, config: PushTaskConfig, task: Task, n: int) -> None:
        if config.transit != "teleport":
            raise ValueError("physics='model' has no robot to drive: use transit='teleport'")
        self.config, self.task, self.n = config, task, int(n)
        self.path, self.polygon = task.path, task.polygon
        self.index = PathIndex(task.path)
        self._path_consts = path_arrays(task.path)
        self._polygon_consts = polygon_arrays(task.polygon)
        self.codec = task.codec
        self.belief_model = task.belief()
        self.params = task.world_params
        self.model, self.coords = world_model(task, config.randomize)
        if self.coords is not None:
            width = np.ptp(self.coords, axis=0)
            self._inv_scale = np.where(width > 0, 1.0 / np.where(width > 0, width, 1.0), 0.0)
        space = task.observation_space
        self._low, self._high = space.low, space.high
        self._lookahead = np.asarray(config.lookahead, dtype=float)
        self._obs_consts = (
            self._lookahead,
            *path_points(task.path),
            np.array([task.path.length, config.max_pushes], dtype=float),
            np.asarray(self._low, dtype=float),
            np.asarray(self._high, dtype=float),
        )
        r = config.randomize
        self._contact_noise = float(r.get("contact_noise", 0.0))
        self._angle_noise = float(r.get("push_angle_noise", 0.0))
        self.rngs: list[np.random.Generator | None] = [None] * self.n
        n3 = (self.n, 3)
        self.true, self.belief = np.zeros(n3), np.zeros(n3)
        self.pushes = np.zeros(self.n, dtype=np.int64)
        self.progress = np.zeros(self.n)
        self.lateral = np.zeros(self.n)
        self.com = np.zeros((self.n, 2))
        self.contact_mu = np.full(self.n, self.params.contact_friction)
        self.floor_mu = np.full(self.n, self.params.floor_friction)
        self.noise = np.zeros((self.n, config.max_pushes, _N_NOISE))
        self.patches: np.ndarray | None = None  # (N, nx, ny) floor coefficients
        self._patch_grid: tuple[np.ndarray, float] | None = None

    # ------------------------------------------------------------------ reset
    def _draw(self, rng: np.random.Generator) -> _Draw:
        """Env draws in a fixed order: start noise (as the pymunk env), world, push noise."""
        cfg = self.config
        sxy, sth = cfg.start_noise
        start = rng.normal(size=3) * np.array([sxy, sxy, sth])
        d = draw_world(cfg.randomize, self.params, self.path.waypoints, rng)
        noise = rng.standard_normal((cfg.max_pushes, _N_NOISE))
        if d.floor is not None and self._patch_grid is None:
            self._patch_grid = (d.floor.origin, d.floor.side)
        return _Draw(
            start,
            np.zeros(2) if d.com_offset is None else d.com_offset,
            d.params.contact_friction,
            d.params.floor_friction,
            None if d.floor is None else d.floor.mu,
            noise,
        )

    def reset(
        self,
        rows: np.ndarray,
        pose: np.ndarray | None = None,
        true_pose: np.ndarray | None = None,
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start new episodes in envs ``rows`` (each from its generator); optional believed
        and true start poses (3,). Returns their observations and info (rows of ``rows``)."""
        rows = np.asarray(rows, dtype=np.intp)
        for i in rows:  # the only per-env Python: each env's draws from its own generator
            rng = self.rngs[i]
            if rng is None:
                rng = self.rngs[i] = np.random.default_rng()
            d = self._draw(rng)
            belief = np.array([*self.path.start, 0.0]) if pose is None else np.asarray(pose)
            self.belief[i] = belief
            self.true[i] = belief + d.start if true_pose is None else true_pose
            self.com[i] = d.com
            self.contact_mu[i], self.floor_mu[i] = d.contact_friction, d.floor_friction
            self.noise[i] = d.noise
            if d.patches is not None:
                if self.patches is None:
                    self.patches = np.zeros((self.n, *d.patches.shape))
                self.patches[i] = d.patches
        self.pushes[rows] = 0
        progress, lateral = self._project(self.true[rows, :2])
        self.progress[rows], self.lateral[rows] = progress, lateral
        observed = self._observed(rows)
        obs_progress = progress if self.task.closed_loop else self._project(observed[:, :2])[0]
        obs = self._observe(observed, obs_progress, self.pushes[rows])
        k = len(rows)
        info = self._info(rows, progress, lateral)
        info.update(
            overlap=np.zeros(k, bool),
            missed=np.zeros(k, bool),
            sim_time=np.zeros(k),
            substeps=np.zeros(k, np.int64),
            pusher_end=np.full((k, 2), np.nan),
            penetration=np.zeros(k),
            contact_point=np.full((k, 2), np.nan),
            reachable=np.ones(k, bool),
        )
        return obs, info

    # ------------------------------------------------------------------ helpers
    def _project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(progress, lateral) of points (N, 2) on the path: ``Path.project``'s bits."""
        if _kernels.backend() == "numba":
            return _kernels.project(self._path_consts, points)
        return self.index.project(points)

    def _observed(self, rows: Any = slice(None)) -> np.ndarray:
        return (self.true if self.task.closed_loop else self.belief)[rows]

    def _observe(self, pose: np.ndarray, progress: np.ndarray, pushes: np.ndarray) -> np.ndarray:
        if _kernels.backend() == "numba":  # step_terms.observe's bits, compiled
            return _kernels.observe(self._obs_consts, pose, progress, pushes)
        cfg = self.config
        return observe(
            self.path,
            self._lookahead,
            cfg.max_pushes,
            self._low,
            self._high,
            pose,
            progress,
            pushes,
        )

    def _info(self, rows: Any, progress: np.ndarray, lateral: np.ndarray) -> dict[str, Any]:
        return {
            "true_pose": self.true[rows].copy(),
            "belief_pose": self.belief[rows].copy(),
            "progress": progress,
            "lateral_error": np.abs(lateral),
            "pushes": self.pushes[rows].copy(),
        }

    def decode(self, actions: Any) -> tuple[np.ndarray, np.ndarray]:
        """(perimeter fractions, push lengths [m]) of N actions: the codec's, batched."""
        codec, n = self.codec, self.n
        if codec.discrete:
            k = np.asarray(actions).reshape(-1)
            size = codec.size
            if k.shape != (n,):
                raise ValueError(f"actions must be {n} integers, got shape {np.shape(actions)}")
            bad = ~((k >= 0) & (k < size) & (k == np.floor(k)))
            if bad.any():
                raise ValueError(f"actions must be in [0, {size}), got {k[bad][:5].tolist()}")
            contact, stroke = np.divmod(k.astype(np.int64), codec.n_lengths)
            length = (stroke + 1.0) / codec.n_lengths * codec.step_size
            return (contact + 0.5) / codec.n_actions, length
        a = np.asarray(actions, dtype=float)
        if a.shape != (n, *codec.shape):
            raise ValueError(f"actions must have shape {(n, *codec.shape)}, got {a.shape}")
        bad = ~np.isfinite(a)
        if bad.any():
            raise ValueError(f"actions must be finite, got {a[bad][:5].tolist()}")
        a = clip(a, -1.0, 1.0)
        s = ((a[:, 0] + 1.0) / 2.0) % 1.0
        length = np.full(n, codec.step_size)
        if codec.push_length_action:
            length = np.maximum(codec.step_size * (a[:, 1] + 1.0) / 2.0, MIN_PUSH_LENGTH)
        return s, length

    def _layers(self, rows: np.ndarray) -> np.ndarray | None:
        """Each pushed env's world among the model's layers: the nearest in the prior's
        coordinates scaled by their spread, with the floor coefficient under the CoM now."""
        if self.coords is None:
            return None
        if _kernels.backend() == "numba":  # the same arithmetic, compiled
            return _kernels.layers(self, rows)
        floor = self.floor_mu[rows]
        if self.patches is not None:
            origin, side = self._patch_grid
            idx = np.floor((self.true[rows, :2] - origin) / side).astype(np.intp)
            idx = np.clip(idx, 0, np.array(self.patches.shape[1:]) - 1)
            floor = self.patches[rows, idx[:, 0], idx[:, 1]]
        x = np.column_stack([self.com[rows], self.contact_mu[rows], floor])
        d2 = (((x[:, None, :] - self.coords) * self._inv_scale) ** 2).sum(axis=2)
        return np.argmin(d2, axis=1)

    # ------------------------------------------------------------------ step
    def _push_lines(self, s: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, ...]:
        """Contact point and inward normal (object frame), the planned contact in the world,
        the executed contact and direction, and the line (cx, cy, dx, dy) in the true
        object's frame of each env's push at perimeter fractions ``s``."""
        point, normal, _ = self.polygon.point_at(s)
        b = self.belief
        cb, sb = np.cos(b[:, 2]), np.sin(b[:, 2])
        contact = b[:, :2] + np.stack(
            [cb * point[:, 0] - sb * point[:, 1], sb * point[:, 0] + cb * point[:, 1]], 1
        )
        nw = np.stack(
            [cb * normal[:, 0] - sb * normal[:, 1], sb * normal[:, 0] + cb * normal[:, 1]], 1
        )
        ce, ne = contact, nw
        if self._contact_noise:  # the executed contact and direction (perturb_push's errors)
            ce = contact + (self._contact_noise * z[:, :1]) * np.stack([nw[:, 1], -nw[:, 0]], 1)
        if self._angle_noise:
            ca, sa = np.cos(self._angle_noise * z[:, 1]), np.sin(self._angle_noise * z[:, 1])
            ne = np.stack([ca * nw[:, 0] - sa * nw[:, 1], sa * nw[:, 0] + ca * nw[:, 1]], 1)
        # the pusher line in the true object's frame
        t = self.true
        ct, st = np.cos(t[:, 2]), np.sin(t[:, 2])
        rx, ry = ce[:, 0] - t[:, 0], ce[:, 1] - t[:, 1]
        cx, cy = ct * rx + st * ry, -st * rx + ct * ry
        dx, dy = ct * ne[:, 0] + st * ne[:, 1], -st * ne[:, 0] + ct * ne[:, 1]
        return point, normal, contact, ce, ne, cx, cy, dx, dy

    def step(
        self, actions: Any
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """One push in every env: observations, rewards, terminated, truncated, info."""
        cfg, p = self.config, self.params
        s, length = self.decode(actions)
        if self.task.closed_loop:  # the robot senses the pose before each push
            self.belief = self.true.copy()
        b, t = self.belief, self.true
        if self.polygon.is_convex:
            reachable = np.ones(self.n, bool)
        else:
            reachable = np.asarray(self.polygon.reachable(s, p.pusher_radius), bool)
        z = self.noise[np.arange(self.n), np.minimum(self.pushes, cfg.max_pushes - 1)]
        lines = None
        if _kernels.backend() == "numba":  # the same arithmetic, compiled
            noise = (self._contact_noise, self._angle_noise)
            lines = _kernels.push_lines(self._polygon_consts, s, b, t, z, noise)
        if lines is not None:
            point, normal = lines[0:2].T, lines[2:4].T
            contact = np.ascontiguousarray(lines[4:6].T)  # returned in the info
            ce, ne, (cx, cy, dx, dy) = lines[6:8].T, lines[8:10].T, lines[10:]
        else:
            point, normal, contact, ce, ne, cx, cy, dx, dy = self._push_lines(s, z)
        predicted = _kernels.paper_predict(self.belief_model, b, point, normal, length)
        t_start = -(p.pusher_radius + p.approach_gap)
        t0, stroke, overlap = self.model._stroke_overlap(cx, cy, dx, dy, length)
        if t_start != -(self.model.pusher_radius + self.model.approach_gap):
            overlap = self.model._outline.overlaps(cx + t_start * dx, cy + t_start * dy)
        overlap &= reachable
        touched = (stroke > 0) & reachable
        moved = np.flatnonzero(touched)
        if moved.size:
            layer = self._layers(moved)
            m = moved
            rel = self.model.displacement(cx[m], cy[m], dx[m], dy[m], length[m], layer)
            if _kernels.backend() == "numba":  # the same arithmetic, compiled
                _kernels.move(self, m, rel, z, length, MODEL_ERROR_STD)
            else:
                rel += MODEL_ERROR_STD * z[m, 2:] * (length[m] / cfg.step_size)[:, None]
                self.true[m] = compose(t[m], rel, wrap=wrap_angle_atan2)
        self.belief = np.where(reachable[:, None], predicted, b)
        self.pushes += 1
        observed = self._observed()
        if self.task.closed_loop:
            progress, lateral = self._project(self.true[:, :2])
            obs_progress = progress
        else:  # one projection of the true and the believed poses
            both, side = self._project(np.concatenate([self.true[:, :2], observed[:, :2]]))
            progress, lateral, obs_progress = both[: self.n], side[: self.n], both[self.n :]
        term = terminated(self.path, cfg.tolerance, observed[:, :2], obs_progress)
        trunc = ~term & (self.pushes >= cfg.max_pushes)
        done = term | trunc
        end = self.path.waypoints[-1]
        final = np.where(done, np.hypot(self.true[:, 0] - end[0], self.true[:, 1] - end[1]), np.nan)
        terms = reward_terms(
            progress - self.progress, lateral, self.lateral, reachable, final,
            mode=cfg.reward_mode, lateral_weight=cfg.lateral_weight,
            unreachable_penalty=cfg.unreachable_penalty, final_weight=cfg.final_weight,
        )  # fmt: skip
        self.progress, self.lateral = progress, lateral
        reward = sum(terms.values())
        obs = self._observe(observed, obs_progress, self.pushes)
        t_end = np.where(touched, t0 + stroke, t_start + p.approach_gap + 2.0 * length)
        travel = np.where(reachable, t_end - t_start, 0.0)
        end_xy = ce + ne * t_end[:, None]
        info = self._info(slice(None), progress, lateral)
        info.update(
            overlap=overlap,
            missed=reachable & ~touched,
            sim_time=travel / p.push_speed,
            substeps=np.zeros(self.n, np.int64),
            pusher_end=np.where(reachable[:, None], end_xy, np.nan),
            penetration=np.zeros(self.n),
            contact_point=contact,
            reachable=reachable,
            reward_terms=terms,
        )
        info["final_error"] = final
        return obs, reward, term, trunc, info
