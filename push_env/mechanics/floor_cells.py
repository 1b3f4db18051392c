"""The floor's support cells of the pymunk world's friction: their load and their layout.

Pure numpy. Anchors are points of the object frame (the polygon's centroid at the origin) and
weights their shares of the object's weight (sum 1), as ``Polygon.friction_cells`` gives them.
"""

from __future__ import annotations

import numpy as np

__all__ = ["pressure_weights", "spread_anchors"]


def pressure_weights(anchors: np.ndarray, weights: np.ndarray, cog: np.ndarray) -> np.ndarray:
    """Floor pressure shares with the centre of pressure under the centre of gravity.

    A uniform body presses uniformly (``weights`` are the cells' area shares, centred on the
    centroid). With the CoM moved by ``cog`` the rigid body's pressure is taken linear over the
    footprint, ``w_i (1 + g . a_i)``, with ``g`` solving ``sum w_i (1 + g . a_i) a_i = cog``.
    """
    if not np.any(cog):
        return weights
    m = (weights[:, None, None] * anchors[:, :, None] * anchors[:, None, :]).sum(0)
    g = np.linalg.solve(m, cog)
    w = weights * (1.0 + anchors @ g)
    if np.any(w < 0):
        raise ValueError(f"com_offset {cog!r} lies too far out: the floor pressure turns negative")
    return w / w.sum()


def spread_anchors(anchors: np.ndarray, weights: np.ndarray, mean_distance: float) -> np.ndarray:
    """``anchors`` scaled about the centroid so that their weighted mean distance from it is
    ``mean_distance`` (the footprint's, ``Polygon.friction_radius``).

    A point cell at its piece's centroid under-counts the piece's mean distance from any
    instantaneous centre of rotation (the distance is convex), so point cells resist rotation
    too little; this makes rotation about the centroid exact and, on the fidelity table, halves
    the worst error of 36 cells (benchmarks/fidelity.py). The centre of the weights stays put.
    """
    return anchors * (mean_distance / float(weights @ np.hypot(anchors[:, 0], anchors[:, 1])))


def max_com_offset(anchors: np.ndarray, weights: np.ndarray) -> float:
    """[m] The largest CoM offset, in every direction, that :func:`pressure_weights` can carry
    with a non-negative pressure at every cell: ``1 / max_i |M^-1 a_i|`` with
    ``M = sum w_i a_i a_i^T`` (the pressure ``w_i (1 + g . a_i)`` first reaches zero at the cell
    whose ``M^-1 a_i`` is longest, for ``g`` pointing away from it)."""
    m = (weights[:, None, None] * anchors[:, :, None] * anchors[:, None, :]).sum(0)
    reach = np.linalg.solve(m, anchors.T).T  # M^-1 a_i (M is symmetric)
    return float(1.0 / np.max(np.hypot(reach[:, 0], reach[:, 1])))
