"""Identification of the robust planners' push models from pushes in a PushWorld of the task.

The models and their fitting are pure numpy (:mod:`push_env.mechanics.models.disc`,
:mod:`calibrate.fit`); this module is the
part that drives pymunk. It always builds its OWN world from the task's parameters (shape,
floor and contact friction, mass, pusher), never the env's instance, and pushes it from rest:

- :func:`collect`: random pushes (contact, angle to the normal, stroke) and their outcomes,
  the data the calibrated model is fitted on and tested on (held out, another seed);
- :func:`world_touch_fn`: pushes on a grid of pusher lines, for a table of what the world
  does beyond the fitted model (the residual, a
  :class:`~push_env.mechanics.models.disc.TabulatedModel`);
- :class:`TaskModels`: the models of one task, built once per process and cached on disk.
"""

from __future__ import annotations

import hashlib
import math
import os
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path as FsPath
from typing import Any

import numpy as np

from calibrate.fit import PushData, fit, pose_errors
from calibrate.storage import data_path, load_params, task_key
from push_env.mechanics.geometry import Polygon, rotate_vectors
from push_env.mechanics.models.disc import (
    CalibrationParams,
    DiscPushModel,
    NoMotion,
    TabulatedModel,
)
from push_env.world import PushWorld, WorldParams

MAX_ANGLE = math.radians(8.0)  # [rad] identification pushes within this of the inward normal
SHORT_FRACTION = 0.3  # share of identification pushes shorter than the step
RESIDUAL_SPACING = 0.025  # [m] residual-table nodes along each edge
RESIDUAL_ANGLES = 17  # residual-table angles over +-TABLE_MAX_ANGLE
TABLE_MAX_ANGLE = math.radians(20.0)  # [rad] tables cover lines this close to the normal
TABLE_LENGTH_NODES = 8  # table strokes 0, step/6, ..., 7 step/6
CACHE_ENV = "SENSORLESS_PUSH_CACHE"  # folder for residual tables; "off" disables it
_TABLE_VERSION = "3"  # bump when world.push or the table layout changes


def world_key(shape: Any, params: WorldParams) -> str:
    """Calibration-file key of a task: shape name and the world parameters that matter."""
    name = shape if isinstance(shape, str) else "custom"
    world = {
        "floor_friction": params.floor_friction,
        "contact_friction": params.contact_friction,
        "mass": params.mass,
        "pusher_radius": params.pusher_radius,
        "push_speed": params.push_speed,
    }
    return task_key(name, world)


def collect(
    polygon: Polygon,
    params: WorldParams,
    n: int,
    *,
    seed: int = 0,
    step_size: float = 0.18,
    max_angle: float = MAX_ANGLE,
    short_fraction: float = SHORT_FRACTION,
) -> PushData:
    """``n`` pushes from rest in a fresh world, with random contacts, angles and lengths.

    Contacts are uniform on the perimeter (unreachable ones redrawn); the push direction is the
    inward normal turned by a uniform angle within ``max_angle`` (what a pose error of the
    belief does to a push); the stroke is ``step_size`` or, for a share ``short_fraction``,
    uniform in (0.1, 1) steps.
    """
    if int(n) != n or n < 1:
        raise ValueError(f"n must be a positive integer, got {n!r}")
    if not (math.isfinite(max_angle) and 0 <= max_angle < math.pi / 2):
        raise ValueError(f"max_angle must be in [0, pi/2), got {max_angle!r}")
    if not 0 <= short_fraction <= 1:
        raise ValueError(f"short_fraction must be in [0, 1], got {short_fraction!r}")
    rng = np.random.default_rng(seed)
    world = PushWorld(polygon, params)
    back = params.pusher_radius + params.approach_gap
    contacts, directions, lengths, outcomes = [], [], [], []
    while len(lengths) < n:
        s = float(rng.uniform())
        if not polygon.is_convex and not bool(polygon.reachable(s, params.pusher_radius)):
            continue
        point, normal, _ = polygon.point_at(s)
        d = rotate_vectors(float(rng.uniform(-max_angle, max_angle)), normal)
        length = step_size
        if rng.uniform() < short_fraction:
            length = step_size * float(rng.uniform(0.1, 1.0))
        world.set_pose(np.zeros(3))
        res = world.push(point - back * d, d, length)
        contacts.append(point)
        directions.append(d)
        lengths.append(length)
        outcomes.append(res.pose_after)
    return PushData(np.array(contacts), np.array(directions), np.array(lengths), np.array(outcomes))


def uncalibrated_model(polygon: Polygon, params: WorldParams, **kwargs: Any) -> DiscPushModel:
    """The disc model with the textbook parameters: the polygon's c, the task's mu, no slide."""
    return DiscPushModel(
        polygon,
        CalibrationParams(polygon.friction_radius, params.contact_friction),
        pusher_radius=params.pusher_radius,
        approach_gap=params.approach_gap,
        **kwargs,
    )


def identify(
    polygon: Polygon,
    params: WorldParams,
    *,
    n_fit: int = 400,
    n_test: int = 200,
    seed: int = 0,
    step_size: float = 0.18,
) -> tuple[DiscPushModel, DiscPushModel, PushData, PushData]:
    """Fit the calibrated model; returns (uncalibrated, calibrated, fit data, held-out data).

    The held-out pushes come from another seed than the fitting ones.
    """
    base = uncalibrated_model(polygon, params)
    train = collect(polygon, params, n_fit, seed=seed, step_size=step_size)
    test = collect(polygon, params, n_test, seed=seed + 10_000, step_size=step_size)
    return base, fit(base, train), train, test


def error_summary(model: Any, data: PushData) -> dict[str, float]:
    """Mean and 90th percentile of a model's one-push errors on ``data`` (mm and deg)."""
    pos, ang = pose_errors(model, data)
    return {
        "pos_mean_mm": 1e3 * float(pos.mean()),
        "pos_p90_mm": 1e3 * float(np.percentile(pos, 90)),
        "ang_mean_deg": math.degrees(float(ang.mean())),
        "ang_p90_deg": math.degrees(float(np.percentile(ang, 90))),
    }


def world_touch_fn(polygon: Polygon, params: WorldParams) -> Any:
    """``fn(ux, uy, dx, dy, stroke) -> (N, 3)``: pushes in a fresh world, for a table.

    Each push starts from rest at the origin with the disc ``approach_gap`` behind the centre
    u at which it touches, and strokes ``stroke`` past contact.
    """
    world = PushWorld(polygon, params)
    zero = np.zeros(3)

    def fn(
        ux: np.ndarray, uy: np.ndarray, dx: np.ndarray, dy: np.ndarray, stroke: np.ndarray
    ) -> np.ndarray:
        out = np.zeros((len(ux), 3))
        for i in range(len(ux)):
            if stroke[i] <= 0:
                continue
            d = np.array([dx[i], dy[i]])
            world.set_pose(zero)
            start = np.array([ux[i], uy[i]]) - params.approach_gap * d
            out[i] = world.push(start, d, float(stroke[i])).pose_after
        return out

    return fn


def _cache_dir() -> FsPath | None:
    value = os.environ.get(CACHE_ENV)
    if value == "off":
        return None
    if value:
        return FsPath(value)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return FsPath(base) / "sensorless-push"


def residual_file(shape_name: str | None, digest: str) -> str:
    """File name of a residual table (in ``push_env/data`` or the cache folder)."""
    return f"residual_{shape_name or 'custom'}_{digest}.npz"


@dataclass
class TaskModels:
    """The push models of one task (polygon, world parameters, step), built on first use.

    - ``parametric``: :class:`DiscPushModel` with the parameters stored in
      ``push_env/data/calibration.json`` or identified now from 400 world pushes (~1 s);
    - ``residual``: a coarse table of what the world does beyond ``parametric`` on a grid of
      pusher lines (~20k world pushes, ~15 s), stored in ``push_env/data`` or cached in
      ``$SENSORLESS_PUSH_CACHE`` (default ``~/.cache/sensorless-push``; ``off``: no cache);
    - ``calibrated``: ``parametric`` plus ``residual``, tabulated finely for planning: the
      calibrated model of the robust planners;
    - ``parametric_table``: ``parametric`` alone, tabulated the same way (for ablations).
    """

    polygon: Polygon
    params: WorldParams
    step_size: float
    shape_name: str | None = None
    _cache: dict[str, Any] = field(default_factory=dict, repr=False)

    @classmethod
    def of_env(cls, env: Any) -> TaskModels:
        """The models of ``env``'s task, shared by every policy of this process."""
        base = env.unwrapped
        cfg = base.config
        key = (repr(cfg.shape), repr(base.world_params), cfg.step_size)
        hit = _TASKS.get(key)
        if hit is None:
            shape = cfg.shape if isinstance(cfg.shape, str) else None
            hit = _TASKS[key] = cls(base.polygon, base.world_params, cfg.step_size, shape)
        return hit

    def _get(self, name: str, make: Any) -> Any:
        if name not in self._cache:
            self._cache[name] = make()
        return self._cache[name]

    @property
    def parametric(self) -> DiscPushModel:
        def make() -> DiscPushModel:
            stored = None
            if self.shape_name is not None:
                stored = load_params(world_key(self.shape_name, self.params))
            if stored is not None:
                return replace(uncalibrated_model(self.polygon, self.params), params=stored)
            return identify(self.polygon, self.params, step_size=self.step_size)[1]

        return self._get("parametric", make)

    @property
    def fallback(self) -> DiscPushModel:
        """``parametric`` with fewer substeps, for the rare lines off a table."""
        return self._get("fallback", lambda: replace(self.parametric, substeps=8))

    def table_kwargs(self, fine: bool) -> dict[str, Any]:
        """Grid of the planning tables (``fine``) or of the residual table."""
        dl = self.step_size / 6
        return {
            "spacing": 0.01 if fine else RESIDUAL_SPACING,
            "max_angle": TABLE_MAX_ANGLE,
            "n_angles": 41 if fine else RESIDUAL_ANGLES,
            "lengths": tuple(dl * k for k in range(TABLE_LENGTH_NODES)),
            "pusher_radius": self.params.pusher_radius,
            "approach_gap": self.params.approach_gap,
        }

    @property
    def residual_digest(self) -> str:
        """Hash of what the residual table depends on (world, polygon, parameters, grid)."""
        return hashlib.sha1(
            repr(
                (
                    _TABLE_VERSION,
                    self.polygon.vertices.round(12).tolist(),
                    self.params,
                    self.parametric.params,
                    self.table_kwargs(fine=False),
                )
            ).encode()
        ).hexdigest()[:12]

    @property
    def residual(self) -> TabulatedModel:
        return self._get("residual", self._load_or_build_residual)

    def build_residual(self) -> TabulatedModel:
        """Push the world on the residual grid and tabulate world minus ``parametric``."""
        world = world_touch_fn(self.polygon, self.params)
        model = self.parametric

        def fn(*a: np.ndarray) -> np.ndarray:
            return world(*a) - model._after_touch(*a)

        return TabulatedModel.build(
            self.polygon, fn, fallback=NoMotion(), **self.table_kwargs(fine=False)
        )

    def _load_or_build_residual(self) -> TabulatedModel:
        name = residual_file(self.shape_name, self.residual_digest)
        places = [data_path(name)]
        folder = _cache_dir()
        if folder is not None:
            places.append(folder / name)
        for place in places:
            try:
                with resources.as_file(place) as path:
                    if os.path.exists(path):
                        return TabulatedModel.load(str(path), self.polygon, NoMotion())
            except (OSError, ValueError, KeyError):
                continue  # a stale or broken file: try the next, or rebuild
        table = self.build_residual()
        if folder is not None:
            try:
                folder.mkdir(parents=True, exist_ok=True)
                tmp = folder / (name + ".tmp.npz")
                table.save(
                    str(tmp),
                    dtype=np.float16,
                    key=world_key(self.shape_name or "custom", self.params),
                )
                os.replace(tmp, folder / name)
            except OSError:
                pass  # no writable cache: keep the table in memory only
        return table

    @property
    def calibrated(self) -> TabulatedModel:
        """The calibrated model: parametric plus residual, tabulated for planning."""

        def make() -> TabulatedModel:
            model, residual = self.parametric, self.residual

            def fn(*a: np.ndarray) -> np.ndarray:
                return model._after_touch(*a) + residual._after_touch(*a)

            return TabulatedModel.build(
                self.polygon, fn, fallback=self.fallback, **self.table_kwargs(fine=True)
            )

        return self._get("calibrated", make)

    @property
    def parametric_table(self) -> TabulatedModel:
        return self._get(
            "parametric_table",
            lambda: TabulatedModel.build(
                self.polygon,
                self.parametric._after_touch,
                fallback=self.fallback,
                **self.table_kwargs(fine=True),
            ),
        )


_TASKS: dict[Any, TaskModels] = {}
