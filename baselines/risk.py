"""Risk measures over a planner's particles: what a rare bad outcome of a push costs.

The particle planner (:mod:`baselines.particles`) judges a candidate push by its outcomes over
the particles, each a start pose and a world of the physics prior. The mean of the squared
error prices every particle alike, so a push that sends a few worlds far off costs little; the
conditional value at risk (CVaR, Rockafellar and Uryasev 2000) prices the worst share of them.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["cvar"]


def cvar(values: np.ndarray, level: float) -> np.ndarray:
    """The CVaR at ``level`` of ``values`` (P, C) over axis 0: for each column the mean of its
    ``ceil((1 - level) P)`` largest values (``level`` 0: the mean; towards 1: the largest)."""
    if not (0.0 <= level < 1.0):
        raise ValueError(f"level must be in [0, 1), got {level!r}")
    v = np.asarray(values, dtype=float)
    n = v.shape[0]
    k = max(1, math.ceil((1.0 - level) * n - 1e-9))
    if k >= n:
        return v.mean(axis=0)
    return np.partition(v, n - k, axis=0)[n - k :].mean(axis=0)
