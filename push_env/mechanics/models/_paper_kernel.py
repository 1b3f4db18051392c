"""Two small parts of a model-world step, row by row for numba (compiled by :mod:`._kernels`,
which documents the bit-for-bit rules): the batched
:meth:`push_env.mechanics.models.paper.PaperModel.predict` of one-piece pushes
(``substeps=1``, the env's belief: ``_prepare``'s normalization, ``_paper_piece`` and
``_to_world``'s composition and wrap, applied to the whole batch or not, as there), and each
env's nearest layer of the model world's table (``ModelBatch._layers``)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["layer_rows", "paper_rows"]

_PI = math.pi
_TWO_PI = 2.0 * math.pi
_SAFE = 3.14  # [rad] as frames._SAFE: wrap_angle's identity shortcut below this
_MIN_NORM2 = 1e-12 * 1e-12  # [-] as _inputs._MIN_NORM, squared
_DEGENERATE_ARM = 1e-9  # [m] as paper._DEGENERATE_ARM


def _wrap(th: float) -> float:  # pragma: no cover - compiled
    """wrap_angle's arithmetic on one angle (its array formula)."""
    w = th - _TWO_PI * math.floor((th + _PI) / _TWO_PI)
    return w - _TWO_PI if w >= _PI else w


def paper_rows(
    pose: np.ndarray,
    contact: np.ndarray,
    direction: np.ndarray,
    length: np.ndarray,
    out: np.ndarray,
) -> bool:  # pragma: no cover - compiled (the numpy twin is PaperModel.predict)
    """Poses (N, 3) after the pushes into ``out``; False (``out`` unfinished) where the numpy
    path would raise (a non-finite input, a negative length, a zero direction)."""
    n = pose.shape[0]
    for i in range(n):
        for v in (pose[i, 0], pose[i, 1], pose[i, 2], contact[i, 0], contact[i, 1]):
            if not math.isfinite(v):
                return False
        if not (math.isfinite(direction[i, 0]) and math.isfinite(direction[i, 1])):
            return False
        if not (math.isfinite(length[i]) and length[i] >= 0.0):
            return False
        if direction[i, 0] * direction[i, 0] + direction[i, 1] * direction[i, 1] < _MIN_NORM2:
            return False
    lo, hi = np.inf, -np.inf
    for i in range(n):
        rx, ry = contact[i, 0], contact[i, 1]
        nrm = math.sqrt(direction[i, 0] * direction[i, 0] + direction[i, 1] * direction[i, 1])
        dx = direction[i, 0] / nrm
        dy = direction[i, 1] / nrm
        h = length[i]
        rd = rx * dx + ry * dy
        rc = rx * dy - ry * dx
        l2 = rx * rx + ry * ry
        arm = math.sqrt(l2)
        valid = arm > _DEGENERATE_ARM
        inv_l = 1.0 / (arm if valid else 1.0)
        if valid:
            du = (rd * inv_l) * -h
            dcn = (rc * inv_l) * h
            q = l2 - dcn * dcn
            q = math.sqrt(q if q >= 0.0 else 0.0)
            t = du + q
            kf = 1.0 - t * inv_l
            rot = math.atan2(t * dcn, t * q)
            bx = rx * kf
            by = ry * kf
        else:
            bx = dx * h
            by = dy * h
            rot = 0.0
        th = pose[i, 2]
        c0 = math.cos(th)
        s0 = math.sin(th)
        out[i, 0] = (bx * c0 - by * s0) + pose[i, 0]
        out[i, 1] = (bx * s0 + by * c0) + pose[i, 1]
        out[i, 2] = rot + th
        lo = min(lo, out[i, 2])
        hi = max(hi, out[i, 2])
    if not (lo >= -_PI and hi < _PI):  # _to_world wraps the whole batch, or none of it
        for i in range(n):
            out[i, 2] = _wrap(out[i, 2])
    still_in = True  # the rows that do not move keep their pose, theta wrapped as a batch
    still = False
    for i in range(n):
        if not length[i] > 0.0:
            still = True
            if not (pose[i, 2] > -_SAFE and pose[i, 2] < _SAFE):
                still_in = False
    if still:
        for i in range(n):
            if not length[i] > 0.0:
                out[i, 0] = pose[i, 0]
                out[i, 1] = pose[i, 1]
                out[i, 2] = pose[i, 2] if still_in else _wrap(pose[i, 2])
    return True


def layer_rows(
    rows: np.ndarray,
    com: np.ndarray,
    contact_mu: np.ndarray,
    floor_mu: np.ndarray,
    true: np.ndarray,
    patches: np.ndarray,
    has_patches: bool,
    grid: np.ndarray,
    coords: np.ndarray,
    inv_scale: np.ndarray,
    out: np.ndarray,
) -> None:  # pragma: no cover - compiled (the numpy twin is ModelBatch._layers)
    """The model world's nearest layer of each env of ``rows`` into ``out``: the floor patch
    under the CoM (``grid``: origin x, y and side [m]), then the scaled squared distances
    summed in order, the first of the nearest."""
    x = np.empty(4)
    for r in range(rows.size):
        i = rows[r]
        floor = floor_mu[i]
        if has_patches:
            ix = int(math.floor((true[i, 0] - grid[0]) / grid[2]))
            iy = int(math.floor((true[i, 1] - grid[1]) / grid[2]))
            ix = min(max(ix, 0), patches.shape[1] - 1)
            iy = min(max(iy, 0), patches.shape[2] - 1)
            floor = patches[i, ix, iy]
        x[0], x[1], x[2], x[3] = com[i, 0], com[i, 1], contact_mu[i], floor
        best = 0
        bd2 = np.inf
        for k in range(coords.shape[0]):
            d2 = 0.0
            for j in range(4):
                v = (x[j] - coords[k, j]) * inv_scale[j]
                d2 = v * v if j == 0 else d2 + v * v
            if d2 < bd2 or k == 0:
                best, bd2 = k, d2
        out[r] = best
