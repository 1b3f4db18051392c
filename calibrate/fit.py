"""Fitting the calibrated disc model to recorded pushes (numpy and scipy.optimize)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import least_squares

from push_env.mechanics.frames import wrap_angle_atan2
from push_env.mechanics.models.disc import DiscPushModel

ANGLE_SCALE = 0.35  # [m/rad] weight of angle errors: about the box's half side (1 deg ~ 6 mm)
# bounds of (friction radius c [m], contact mu [-], slide [m], slide rotation [m]): c and mu
# must stay positive for the model; the slides are a few mm in every world measured
LOWER = np.array([1e-3, 0.0, -0.05, -0.05])
UPPER = np.array([2.0, 5.0, 0.05, 0.05])
# forward-difference steps [m, -, m, m]: the disc model integrates in substeps, so steps much
# below these see its round-off rather than its slope
JACOBIAN_STEPS = np.array([1e-4, 1e-4, 1e-5, 1e-5])
MIN_PUSHES = 8  # fewer pushes than this cannot pin four parameters robustly


@dataclass(frozen=True)
class PushData:
    """Recorded pushes from rest, in the object's frame before each push.

    ``contact`` and ``direction`` (N, 2) describe the pusher line as the model takes it,
    ``length`` (N,) the stroke past contact, ``outcome`` (N, 3) the pose after the push in the
    frame of the pose before it.
    """

    contact: np.ndarray
    direction: np.ndarray
    length: np.ndarray
    outcome: np.ndarray

    def __post_init__(self) -> None:
        n = len(self.length)
        shapes = {"contact": (n, 2), "direction": (n, 2), "length": (n,), "outcome": (n, 3)}
        for name, shape in shapes.items():
            arr = np.asarray(getattr(self, name), dtype=float)
            if arr.shape != shape or not np.all(np.isfinite(arr)):
                raise ValueError(f"{name} must be finite with shape {shape}, got {arr.shape}")
            object.__setattr__(self, name, arr)

    def __len__(self) -> int:
        return len(self.length)

    def split(self, fraction: float) -> tuple[PushData, PushData]:
        """The first ``fraction`` of the pushes and the rest (fit / held out)."""
        if not 0 < fraction < 1:
            raise ValueError(f"fraction must be in (0, 1), got {fraction!r}")
        k = int(round(fraction * len(self)))
        return self.subset(slice(0, k)), self.subset(slice(k, None))

    def subset(self, index: Any) -> PushData:
        return PushData(
            self.contact[index], self.direction[index], self.length[index], self.outcome[index]
        )


def predict(model: Any, data: PushData) -> np.ndarray:
    """(N, 3) pose changes that ``model`` (anything with ``displacement``) predicts for the
    pushes of ``data``, in the frame of the pose before each push."""
    return model.displacement(
        data.contact[:, 0],
        data.contact[:, 1],
        data.direction[:, 0],
        data.direction[:, 1],
        data.length,
    )


def pose_errors(model: Any, data: PushData) -> tuple[np.ndarray, np.ndarray]:
    """Per-push prediction errors of any model with ``displacement``: position [m] and
    |angle| [rad], (N,) each."""
    rel = predict(model, data)
    pos = np.hypot(rel[:, 0] - data.outcome[:, 0], rel[:, 1] - data.outcome[:, 1])
    ang = np.abs(wrap_angle_atan2(rel[:, 2] - data.outcome[:, 2]))
    return pos, ang


def error_summary(model: Any, data: PushData) -> dict[str, float]:
    """Mean and 90th percentile of a model's one-push errors on ``data`` (mm and deg)."""
    pos, ang = pose_errors(model, data)
    return {
        "pos_mean_mm": 1e3 * float(pos.mean()),
        "pos_p90_mm": 1e3 * float(np.percentile(pos, 90)),
        "ang_mean_deg": math.degrees(float(ang.mean())),
        "ang_p90_deg": math.degrees(float(np.percentile(ang, 90))),
    }


def residuals(model: DiscPushModel, data: PushData, angle_scale: float = ANGLE_SCALE) -> np.ndarray:
    """(3N,) prediction errors of ``model`` on ``data``: dx, dy [m] and the wrapped angle
    error times ``angle_scale`` [m/rad], push by push."""
    e = predict(model, data) - data.outcome
    e[:, 2] = wrap_angle_atan2(e[:, 2]) * angle_scale
    return e.ravel()


def fit(
    model: DiscPushModel,
    data: PushData,
    *,
    angle_scale: float = ANGLE_SCALE,
    max_evaluations: int = 200,
) -> DiscPushModel:
    """Identify the model's four physical parameters from ``data`` by least squares.

    :func:`scipy.optimize.least_squares` (trust-region reflective, within ``LOWER``..``UPPER``)
    on :func:`residuals`, starting from ``model``'s parameters, with forward-difference
    Jacobians of steps ``JACOBIAN_STEPS``; at most ``max_evaluations`` residual evaluations.
    """
    if len(data) < MIN_PUSHES:
        raise ValueError(f"need at least {MIN_PUSHES} pushes to fit, got {len(data)}")
    if not (math.isfinite(angle_scale) and angle_scale > 0):
        raise ValueError(f"angle_scale must be positive, got {angle_scale!r}")
    base = model.params

    last: dict[bytes, np.ndarray] = {}  # the latest residual, reused by the Jacobian

    def res(x: np.ndarray) -> np.ndarray:
        r = residuals(model.with_params(base.with_physical(x)), data, angle_scale)
        last.clear()
        last[x.tobytes()] = r
        return r

    def jac(x: np.ndarray) -> np.ndarray:
        r = last.get(x.tobytes())
        r = res(x) if r is None else r
        steps = zip(JACOBIAN_STEPS, np.eye(4), strict=True)
        return np.stack([(res(x + h * e) - r) / h for h, e in steps], axis=1)

    x0 = np.clip(base.physical, LOWER, UPPER)
    sol = least_squares(
        res, x0, jac=jac, bounds=(LOWER, UPPER), method="trf", max_nfev=max_evaluations
    )
    return model.with_params(base.with_physical(sol.x))
