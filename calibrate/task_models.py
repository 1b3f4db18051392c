"""The push models of one task, built on first use and shared by the planners of a process.

:class:`TaskModels` holds, for a polygon, world parameters and step:

- ``parametric``: :class:`DiscPushModel` with the stored parameters (user cache, then shipped
  data, :func:`calibrate.storage.load_params`) or identified now from 400 world pushes (~1 s);
- ``residual``: a coarse table of what the world does beyond ``parametric`` on a grid of
  pusher lines (~20k world pushes, ~25 s), read from the user cache or the shipped data, else
  built and written to the cache;
- ``calibrated``: ``parametric`` plus ``residual``, tabulated finely for planning: the
  calibrated model of the robust planners;
- ``parametric_table``: ``parametric`` alone, tabulated the same way (for ablations).

A residual table is named by :attr:`TaskModels.residual_digest`, a hash of everything it
depends on (version, polygon, every world parameter, the fitted parameters, the grid), and a
table read from disk must also have the grid expected (:meth:`TaskModels.table_fits`): a table
of another world or layout is never used.
"""

from __future__ import annotations

import hashlib
import math
import os
from dataclasses import dataclass, field, replace
from importlib import resources
from typing import Any

import numpy as np

from calibrate.identify import identify, uncalibrated_model
from calibrate.pushes import world_touch_fn
from calibrate.storage import (
    CALIBRATION_VERSION,
    cache_dir,
    load_params,
    residual_file,
    residual_places,
    save_table,
    world_key,
    world_repr,
)
from push_env.mechanics.geometry import Polygon
from push_env.mechanics.models.disc import DiscPushModel, NoMotion
from push_env.mechanics.models.table import TabulatedModel
from push_env.world_params import WorldParams

RESIDUAL_SPACING = 0.025  # [m] residual-table nodes along each edge
RESIDUAL_ANGLES = 17  # residual-table angles over +-TABLE_MAX_ANGLE
PLAN_SPACING = 0.01  # [m] planning-table nodes along each edge
PLAN_ANGLES = 41  # planning-table angles over +-TABLE_MAX_ANGLE
TABLE_MAX_ANGLE = math.radians(20.0)  # [rad] tables cover lines this close to the normal
TABLE_LENGTH_NODES = 8  # table strokes 0, step/6, ..., 7 step/6
TABLE_LENGTH_DIVISIONS = 6  # stroke nodes per step
FALLBACK_SUBSTEPS = 8  # substeps of the model for the rare lines off a table


@dataclass
class TaskModels:
    """The push models of one task (polygon, world parameters, step [m]), built on first use.

    See the module docstring for ``parametric``, ``residual``, ``calibrated`` and
    ``parametric_table``; :meth:`of_task` shares one instance per task in a process.
    """

    polygon: Polygon
    params: WorldParams
    step_size: float
    shape_name: str | None = None
    _cache: dict[str, Any] = field(default_factory=dict, repr=False)

    @classmethod
    def of_task(cls, task: Any) -> TaskModels:
        """The models of a :class:`push_env.tasks.Task` (its polygon, NOMINAL world and step),
        shared by every policy of this process."""
        key = (repr(task.shape), repr(task.world_params), task.step_size)
        hit = _TASKS.get(key)
        if hit is None:
            hit = cls(task.polygon, task.world_params, task.step_size, task.shape_name)
            _TASKS[key] = hit
        return hit

    @classmethod
    def of_env(cls, env: Any) -> TaskModels:
        """The models of ``env``'s task (:meth:`of_task` of ``env.unwrapped.task``)."""
        return cls.of_task(env.unwrapped.task)

    def _get(self, name: str, make: Any) -> Any:
        if name not in self._cache:
            self._cache[name] = make()
        return self._cache[name]

    def use(self, parametric: DiscPushModel, residual: TabulatedModel | None = None) -> None:
        """Use these models (just identified) instead of the stored ones; forgets the tables
        built from the old ones."""
        self._cache.clear()
        self._cache["parametric"] = parametric
        if residual is not None:
            self._cache["residual"] = residual

    @property
    def parametric(self) -> DiscPushModel:
        """The disc model with the stored parameters, or with parameters identified now."""

        def make() -> DiscPushModel:
            stored = None
            if self.shape_name is not None:
                stored = load_params(world_key(self.shape_name, self.params), self.params)
            if stored is not None:
                return replace(uncalibrated_model(self.polygon, self.params), params=stored)
            return identify(self.polygon, self.params, step_size=self.step_size)[1]

        return self._get("parametric", make)

    @property
    def fallback(self) -> DiscPushModel:
        """``parametric`` with fewer substeps, for the rare lines off a table."""
        return self._get("fallback", lambda: replace(self.parametric, substeps=FALLBACK_SUBSTEPS))

    def table_kwargs(self, fine: bool) -> dict[str, Any]:
        """Grid of the planning tables (``fine``) or of the residual table."""
        dl = self.step_size / TABLE_LENGTH_DIVISIONS
        return {
            "spacing": PLAN_SPACING if fine else RESIDUAL_SPACING,
            "max_angle": TABLE_MAX_ANGLE,
            "n_angles": PLAN_ANGLES if fine else RESIDUAL_ANGLES,
            "lengths": tuple(dl * k for k in range(TABLE_LENGTH_NODES)),
            "pusher_radius": self.params.pusher_radius,
            "approach_gap": self.params.approach_gap,
        }

    @property
    def residual_digest(self) -> str:
        """Hash of what the residual table depends on (world, polygon, parameters, grid)."""
        parts = (
            repr(CALIBRATION_VERSION),
            repr(self.polygon.vertices.round(12).tolist()),
            world_repr(self.params),
            repr(self.parametric.params),
            repr(self.table_kwargs(fine=False)),
        )
        return hashlib.sha1(f"({', '.join(parts)})".encode()).hexdigest()[:12]

    def table_fits(self, table: TabulatedModel) -> bool:
        """Whether a table read from disk has the residual grid this task expects."""
        kw = self.table_kwargs(fine=False)
        return (
            table.touch.shape[1] == kw["n_angles"]
            and table.max_angle == kw["max_angle"]
            and np.allclose(table.lengths, kw["lengths"], rtol=0, atol=1e-12)
            and table.pusher_radius == kw["pusher_radius"]
            and table.approach_gap == kw["approach_gap"]
        )

    @property
    def residual(self) -> TabulatedModel:
        """The world beyond ``parametric`` on the residual grid (stored, or built now)."""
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

    def load_residual(self) -> TabulatedModel | None:
        """The stored residual table of this task (user cache, then shipped data), or None."""
        name = residual_file(self.shape_name, self.residual_digest)
        for place in residual_places(name):
            try:
                with resources.as_file(place) as path:
                    if os.path.exists(path):
                        table = TabulatedModel.load(str(path), self.polygon, NoMotion())
                        if self.table_fits(table):
                            return table
            except (OSError, ValueError, KeyError):
                continue  # a stale or broken file: try the next, or rebuild
        return None

    def _load_or_build_residual(self) -> TabulatedModel:
        table = self.load_residual()
        if table is not None:
            return table
        table = self.build_residual()
        folder = cache_dir()
        if folder is not None:
            name = residual_file(self.shape_name, self.residual_digest)
            key = world_key(self.shape_name or "custom", self.params)
            try:
                save_table(table, folder, name, key=key, digest=self.residual_digest)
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
        """``parametric`` alone, tabulated on the planning grid (for ablations)."""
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


def forget_task_models() -> None:
    """Forget every task's models in this process (:meth:`TaskModels.of_task` loads them again
    from the cache and shipped data): after a new calibration is saved for a world whose models
    this process, or a worker forked from it, already holds."""
    _TASKS.clear()
