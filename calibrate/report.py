"""The ``calibrate`` report: identify a task's calibrated model and measure held-out errors.

:func:`calibration_report` returns the data (models, timings, error rows);
:func:`format_report` renders it; :func:`save_report` stores the parameters and the residual
table in the USER CACHE (:func:`calibrate.storage.cache_dir`), where the planners find them
before the shipped data (``sensorless-push calibrate --save``). The package's shipped data is
written by :mod:`calibrate.ship` only.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from calibrate.fit import PushData, error_summary
from calibrate.identify import HELD_OUT_SEED_OFFSET, identify
from calibrate.storage import save_calibration
from calibrate.task_models import TaskModels
from push_env.mechanics.geometry import Polygon, make_shape
from push_env.mechanics.models import make_model
from push_env.mechanics.models.disc import DiscPushModel
from push_env.mechanics.models.table import TabulatedModel
from push_env.world_params import WorldParams

__all__ = [
    "CalibrationReport",
    "PointModel",
    "calibration_report",
    "format_report",
    "save_report",
]

POINT_MODELS = ("paper", "limit_surface")  # point-contact models the report compares against


@dataclass
class CalibrationReport:
    """What :func:`calibration_report` measured. ``rows``: (model name, :func:`error_summary`
    on the held-out pushes); times [s] of the fit (pushes included) and of the residual."""

    shape: str
    polygon: Polygon
    world: WorldParams
    seed: int
    fitted: DiscPushModel
    train: PushData
    test: PushData
    models: TaskModels
    residual: TabulatedModel | None
    fit_seconds: float
    residual_seconds: float
    rows: list[tuple[str, dict[str, float]]] = field(default_factory=list)

    @property
    def best(self) -> dict[str, float]:
        """Held-out errors of the best model identified (the last row)."""
        return self.rows[-1][1]


def calibration_report(
    shape: str,
    *,
    pushes: int = 400,
    held_out: int = 200,
    step_size: float = 0.18,
    seed: int = 0,
    residual: bool = True,
    world: WorldParams | None = None,
) -> CalibrationReport:
    """Identify ``shape``'s calibrated model in a fresh world (``pushes`` random pushes, plus
    the residual table when ``residual``) and measure every model on ``held_out`` others."""
    polygon = make_shape(shape)
    params = WorldParams() if world is None else world
    t0 = time.perf_counter()
    base, fitted, train, test = identify(
        polygon, params, n_fit=pushes, n_test=held_out, seed=seed, step_size=step_size
    )
    t_fit = time.perf_counter() - t0
    tm = TaskModels(polygon, params, step_size, shape)
    tm.use(fitted)
    t0 = time.perf_counter()
    table = calibrated = None
    if residual:
        table = tm.build_residual()
        tm.use(fitted, table)
        calibrated = tm.calibrated
    t_res = time.perf_counter() - t0
    rows: list[tuple[str, dict[str, float]]] = []
    for name in POINT_MODELS:
        model = make_model(
            name, friction_radius=polygon.friction_radius, contact_friction=params.contact_friction
        )
        rows.append((f"{name} (point contact)", error_summary(PointModel(model, polygon), test)))
    rows.append(("disc, uncalibrated", error_summary(base, test)))
    rows.append(("disc, fitted (parametric)", error_summary(fitted, test)))
    if calibrated is not None:
        rows.append(("calibrated (+ residual)", error_summary(calibrated, test)))
    return CalibrationReport(
        shape, polygon, params, seed, fitted, train, test, tm, table, t_fit, t_res, rows
    )


def format_report(r: CalibrationReport) -> str:
    """The report as printed by ``sensorless-push calibrate``."""
    p = r.fitted.params
    grid = ""
    if r.residual is not None:
        n_grid = int(np.isfinite(r.residual.touch).sum()) * (len(r.residual.lengths) - 1)
        grid = f"residual from {n_grid} grid pushes ({r.residual_seconds:.1f} s); "
    lines = [
        f"calibrate {r.shape}: fitted on {len(r.train)} random world pushes "
        f"({r.fit_seconds:.1f} s), {grid or 'no residual; '}"
        f"{len(r.test)} held-out pushes (seed {r.seed + HELD_OUT_SEED_OFFSET})",
        f"  friction radius c {p.friction_radius:.4f} m (uniform footprint "
        f"{r.polygon.friction_radius:.4f}), contact mu {p.contact_friction:.3f}, "
        f"slide {1e3 * p.slide:.2f} mm, slide rotation {1e3 * p.slide_rotation:.2f} mm",
        f"  {'held-out one-push error':<28} {'pos mean':>9} {'pos p90':>8} "
        f"{'ang mean':>9} {'ang p90':>8}",
    ]
    for name, e in r.rows:
        lines.append(
            f"  {name:<28} {e['pos_mean_mm']:>6.2f} mm {e['pos_p90_mm']:>5.2f} mm "
            f"{e['ang_mean_deg']:>5.2f} deg {e['ang_p90_deg']:>4.2f} deg"
        )
    return "\n".join(lines)


def save_report(r: CalibrationReport, folder: Path) -> list[Path]:
    """Store the report's parameters and residual table (if any) in ``folder``."""
    summary = {k: round(v, 4) for k, v in r.best.items()}
    digest = r.models.residual_digest if r.residual is not None else None
    return save_calibration(
        folder, r.shape, r.world, r.fitted.params, r.residual, digest, {"held_out": summary}
    )


class PointModel:
    """A point-contact model of :mod:`push_env.mechanics.models` seen through the disc models'
    interface (for the error report): the planned contact is the contact, its edge gives the
    normal."""

    def __init__(self, model: Any, polygon: Polygon) -> None:
        self.model = model
        self.polygon = polygon

    def displacement(self, cx: Any, cy: Any, dx: Any, dy: Any, length: Any) -> np.ndarray:
        """(N, 3) pose changes of pushes along lines (c, d) stroking ``length`` [m]."""
        c = np.stack([cx, cy], axis=1)
        d = np.stack([dx, dy], axis=1)
        a, b = self.polygon.edge_starts, self.polygon.edge_ends
        e = b - a
        t = np.clip(((c[:, None] - a) * e).sum(-1) / (e * e).sum(-1), 0, 1)
        gap = np.linalg.norm(c[:, None] - (a + t[..., None] * e), axis=-1)
        normal = -self.polygon.edge_outward_normals[np.argmin(gap, axis=1)]
        return np.atleast_2d(
            self.model.predict(np.zeros(3), c, d, np.asarray(length), normal=normal)
        )
