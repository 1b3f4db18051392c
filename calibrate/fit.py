"""Fitting the calibrated disc model to recorded pushes (pure numpy)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from push_env.mechanics.models.disc import DiscPushModel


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


def pose_errors(model: Any, data: PushData) -> tuple[np.ndarray, np.ndarray]:
    """Per-push prediction errors of any model with ``displacement``: position [m] and
    |angle| [rad], (N,) each."""
    rel = model.displacement(
        data.contact[:, 0],
        data.contact[:, 1],
        data.direction[:, 0],
        data.direction[:, 1],
        data.length,
    )
    pos = np.hypot(rel[:, 0] - data.outcome[:, 0], rel[:, 1] - data.outcome[:, 1])
    ang = np.abs(np.angle(np.exp(1j * (rel[:, 2] - data.outcome[:, 2]))))
    return pos, ang


def _residuals(model: DiscPushModel, data: PushData, angle_scale: float) -> np.ndarray:
    rel = model.displacement(
        data.contact[:, 0],
        data.contact[:, 1],
        data.direction[:, 0],
        data.direction[:, 1],
        data.length,
    )
    e = rel - data.outcome
    e[:, 2] = np.angle(np.exp(1j * e[:, 2])) * angle_scale
    return e.ravel()


def fit(
    model: DiscPushModel,
    data: PushData,
    *,
    angle_scale: float = 0.35,
    iterations: int = 30,
) -> DiscPushModel:
    """Identify the model's four physical parameters from ``data`` by least squares.

    Levenberg-Marquardt with forward-difference Jacobians; angle errors are weighted by
    ``angle_scale`` metres per radian (about the box's half side), so a degree counts like
    6 mm at the object's edge.
    """
    if len(data) < 8:
        raise ValueError(f"need at least 8 pushes to fit, got {len(data)}")
    if not (math.isfinite(angle_scale) and angle_scale > 0):
        raise ValueError(f"angle_scale must be positive, got {angle_scale!r}")
    base = model.params
    x = base.physical.copy()
    lo = np.array([1e-3, 0.0, -0.05, -0.05])
    hi = np.array([2.0, 5.0, 0.05, 0.05])

    def res(xv: np.ndarray) -> np.ndarray:
        return _residuals(model.with_params(base.with_physical(xv)), data, angle_scale)

    r = res(x)
    cost = float(r @ r)
    damping = 1e-3
    steps = np.array([1e-4, 1e-4, 1e-5, 1e-5])
    for _ in range(iterations):
        jac = np.stack(
            [(res(x + steps[i] * e) - r) / steps[i] for i, e in enumerate(np.eye(4))], axis=1
        )
        g = jac.T @ r
        a = jac.T @ jac
        dx = np.zeros(4)
        improved = False
        for _ in range(10):
            dx = np.linalg.solve(a + damping * np.diag(np.diag(a) + 1e-12), -g)
            xn = np.clip(x + dx, lo, hi)
            rn = res(xn)
            cn = float(rn @ rn)
            if cn < cost:
                x, r, cost = xn, rn, cn
                damping = max(damping / 3, 1e-9)
                improved = True
                break
            damping *= 4
        if not improved or np.max(np.abs(dx) / (np.abs(x) + 1e-6)) < 1e-7:
            break
    return model.with_params(base.with_physical(x))
