"""What one push gives a policy: observation, reward and episode end, pure numpy over a batch.

The single env (:class:`push_env.env.SensorlessPushEnv`) calls these with one row, the batched
model world (:mod:`push_env.model_world`) with one row per env: the two cannot drift apart.
Every function takes arrays of N rows and returns arrays of N rows; none reads an env.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from push_env.mechanics.models._inputs import clip
from push_env.mechanics.paths import Path

__all__ = ["info_row", "observe", "reward_terms", "terminated"]


def observe(
    path: Path,
    lookahead: np.ndarray,
    max_pushes: int,
    low: np.ndarray,
    high: np.ndarray,
    pose: np.ndarray,
    progress: np.ndarray,
    pushes: np.ndarray,
) -> np.ndarray:
    """Observations (N, 8 + 2K) float32 of observed poses (N, 3) at path progress (N,) [m]
    after ``pushes`` (N,) pushes: the layout of the env's docstring, clipped to [low, high]."""
    pose = np.asarray(pose, dtype=float).reshape(-1, 3)
    progress = np.asarray(progress, dtype=float).reshape(-1)
    pushes = np.asarray(pushes, dtype=float).reshape(-1)
    th = pose[:, 2]
    c, s = np.cos(th), np.sin(th)
    ahead = path.point_at(progress[:, None] + lookahead)  # (N, K, 2)
    dx = ahead[..., 0] - pose[:, :1]
    dy = ahead[..., 1] - pose[:, 1:2]
    cc, ss = c[:, None], s[:, None]
    local = np.stack([dx * cc + dy * ss, -dx * ss + dy * cc], axis=-1)
    t = path.tangent_at(progress)  # (N, 2), rotated by -theta into the object frame
    tangent = np.stack([c * t[:, 0] + s * t[:, 1], -s * t[:, 0] + c * t[:, 1]], axis=-1)
    obs = np.concatenate(
        [
            pose[:, :2],
            np.stack([c, s], axis=-1),
            local.reshape(len(pose), -1),
            tangent,
            (progress / path.length)[:, None],
            (pushes / max_pushes)[:, None],
        ],
        axis=1,
    )
    return clip(obs, low, high).astype(np.float32)


def reward_terms(
    progress_gain: np.ndarray,
    lateral: np.ndarray,
    lateral_before: np.ndarray,
    reachable: np.ndarray,
    final_error: np.ndarray,
    *,
    mode: str,
    lateral_weight: float,
    unreachable_penalty: float,
    final_weight: float,
) -> dict[str, np.ndarray]:
    """The reward's terms (N,) each; the reward is their sum in this order.

    ``progress``: metres of path progress the true CoM made (the change of the potential
    "progress"). ``lateral``: minus ``lateral_weight`` times the change of the true CoM's
    distance from the path (``mode="shaped"``: potential-based, so a push that keeps a lateral
    error is not charged again for it; ``lateral_before`` is the distance before the push), or
    times the distance itself (``mode="progress"``, the reward before shaping), or
    (``mode="path"``) the shaped change plus the lateral error integrated over the path length
    the push covered (the trapezoid of the distances before and after, times the progress
    made, either way; ``lateral_weight`` per metre of it): an episode's sum is the last push's
    lateral error plus the area between the path and the object's track, whatever the number
    of pushes, so cutting a corner costs, a short push costs in proportion, and a push away
    from the path (which makes no progress) is charged by the change. ``unreachable``: minus
    ``unreachable_penalty`` for a contact the pusher cannot reach. Shaped and path only,
    ``final_error``: minus ``final_weight`` [1/m] times the true CoM's distance from the path's
    end [m] where the episode ends (``final_error`` is NaN where it goes on)."""
    lateral = np.abs(np.asarray(lateral, dtype=float))
    before = np.abs(np.asarray(lateral_before, dtype=float))
    shaped = mode in ("shaped", "path")
    if mode == "path":
        area = 0.5 * (lateral + before) * np.abs(np.asarray(progress_gain, dtype=float))
        lateral = lateral - before + area
    elif shaped:
        lateral = lateral - before
    terms = {
        "progress": np.asarray(progress_gain, dtype=float),
        "lateral": -lateral_weight * lateral,
        "unreachable": np.where(np.asarray(reachable, dtype=bool), 0.0, -unreachable_penalty),
    }
    if shaped:
        err = np.asarray(final_error, dtype=float)
        terms["final_error"] = np.where(np.isnan(err), 0.0, -final_weight * err)
    return terms


def terminated(
    path: Path, tolerance: float, observed_xy: np.ndarray, observed_progress: np.ndarray
) -> np.ndarray:
    """Whether each observed CoM (N, 2) is within ``tolerance`` [m] of the path's end or past
    it (its progress (N,) at the path's length): the observed pose only, so that the true pose
    never ends a sensorless episode."""
    xy = np.asarray(observed_xy, dtype=float).reshape(-1, 2)
    to_end = np.hypot(xy[:, 0] - path.end[0], xy[:, 1] - path.end[1])
    return (to_end <= tolerance) | (np.asarray(observed_progress) >= path.length - 1e-9)


def info_row(info: dict[str, Any], i: int = 0) -> dict[str, Any]:
    """Env ``i``'s info of a batch's (arrays of N rows, nested dicts): arrays of rows as
    arrays, one value a row as a Python number (the single env's info)."""
    out: dict[str, Any] = {}
    for key, value in info.items():
        if isinstance(value, dict):
            out[key] = info_row(value, i)
        else:
            out[key] = value[i].copy() if value.ndim > 1 else value[i].item()
    return out
