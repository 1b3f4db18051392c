"""Identification of the parametric push model of a task from pushes in its own world.

:func:`identify` collects random world pushes (:mod:`calibrate.pushes`), fits the disc
model's four physical parameters to them (:func:`calibrate.fit.fit`) and returns held-out
pushes of another seed to test it on.
"""

from __future__ import annotations

from typing import Any

from calibrate.fit import PushData, fit
from calibrate.pushes import collect
from push_env.mechanics.geometry import Polygon
from push_env.mechanics.models.disc import CalibrationParams, DiscPushModel
from push_env.world_params import WorldParams

HELD_OUT_SEED_OFFSET = 10_000  # held-out pushes use seed + this, never a fitting seed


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

    The held-out pushes come from seed ``seed + HELD_OUT_SEED_OFFSET``.
    """
    base = uncalibrated_model(polygon, params)
    train = collect(polygon, params, n_fit, seed=seed, step_size=step_size)
    test = collect(polygon, params, n_test, seed=seed + HELD_OUT_SEED_OFFSET, step_size=step_size)
    return base, fit(base, train), train, test
