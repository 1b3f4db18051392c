"""Motion models of a push: pose of the object after pushing it (pure numpy, batched).

- :mod:`.paper`: :class:`PaperModel`, the paper's kinematic Eq. 1/2 (docs/mechanics.md section 1):
  the contact sticks to the body and keeps its distance to the CoM; no floor friction.
- :mod:`.limit_surface`: :class:`LimitSurfaceModel`, the quasi-static ellipsoidal limit surface
  (docs/mechanics.md section 2) with a motion cone: the contact sticks or slides along the face.
- :mod:`.disc`: :class:`DiscPushModel` (a disc pusher, calibrated :class:`CalibrationParams`,
  post-push slide) and :class:`NoMotion`; :mod:`.table`: :class:`TabulatedModel`, any of
  these read from a table over pusher lines.
- :mod:`._inputs`: the input checks all of them share.

Conventions: a pose is ``[x, y, theta]`` of the centre of mass G in the world (m, rad); the
contact point, the push direction and the face normal are given in the OBJECT frame (origin G,
axes rotated by theta). The pusher moves in a straight line fixed in the WORLD (the body-frame
direction rotated by the pose's theta at the start of the push) for ``length`` metres.

The point models are written twice on purpose: ``predict`` on a batch is numpy over the
candidates; an unbatched call (one push: the env's belief update) runs a pure-Python scalar
path, faster on one push and the one the pinned rollouts were recorded with (the two agree to
~1e-16, not bit for bit). That scalar path, as ``predict_one``, is the per-candidate reference
of :func:`predict_loop` (tests and benchmarks/bench_models.py). The disc models are batched only.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

from push_env.mechanics.models._inputs import _prepare
from push_env.mechanics.models.disc import CalibrationParams, DiscPushModel, NoMotion
from push_env.mechanics.models.limit_surface import LimitSurfaceModel, square_friction_radius
from push_env.mechanics.models.paper import PaperModel
from push_env.mechanics.models.table import TabulatedModel

__all__ = [
    "MODEL_NAMES",
    "CalibrationParams",
    "DiscPushModel",
    "LimitSurfaceModel",
    "NoMotion",
    "PaperModel",
    "PushModel",
    "TabulatedModel",
    "make_model",
    "predict_loop",
    "square_friction_radius",
]

MODEL_NAMES = ("paper", "limit_surface")  # the models make_model builds by name


@runtime_checkable
class PushModel(Protocol):
    """What a planner needs from a motion model."""

    name: str

    def predict(
        self, pose: ArrayLike, contact: ArrayLike, direction: ArrayLike, length: ArrayLike
    ) -> np.ndarray:
        """Pose(s) after the push(es): (N, 3), or (3,) when no input is batched."""
        ...


def make_model(name: str, polygon_friction_radius: float | None = None, **kwargs: Any) -> PushModel:
    """Build a model by name: ``"paper"`` or ``"limit_surface"``.

    ``friction_radius`` (kwarg) or ``polygon_friction_radius`` sets the limit surface's c.
    ``friction_radius`` and ``contact_friction`` are accepted and ignored by ``"paper"`` so a
    caller can pass the same arguments to either model.
    """
    if name == "paper":
        kwargs.pop("friction_radius", None)
        kwargs.pop("contact_friction", None)
        return PaperModel(**kwargs)
    if name == "limit_surface":
        radius = kwargs.pop("friction_radius", None)
        if radius is None:
            radius = polygon_friction_radius
        if radius is None:
            raise ValueError("limit_surface needs friction_radius (or polygon_friction_radius)")
        return LimitSurfaceModel(friction_radius=float(radius), **kwargs)
    raise ValueError(f"unknown push model {name!r}; options: {', '.join(MODEL_NAMES)}")


def predict_loop(
    model: PushModel,
    pose: ArrayLike,
    contact: ArrayLike,
    direction: ArrayLike,
    length: ArrayLike,
    normal: ArrayLike | None = None,
) -> np.ndarray:
    """Reference: one Python call per candidate (the model's scalar ``predict_one`` path)."""
    b = _prepare(pose, contact, direction, length, normal)  # validation, batch size
    n = b.n

    def per_row(value: ArrayLike, width: int) -> np.ndarray:
        arr = np.asarray(value, dtype=float)
        return np.broadcast_to(arr if arr.ndim == 2 else arr[None], (n, width))

    poses, contacts, dirs = per_row(pose, 3), per_row(contact, 2), per_row(direction, 2)
    lengths = np.broadcast_to(np.asarray(length, dtype=float), (n,))
    normals = None if normal is None else per_row(normal, 2)
    one: Callable[..., np.ndarray] | None = getattr(model, "predict_one", None)
    out = np.empty((n, 3))
    for i in range(n):
        args = (poses[i], contacts[i], dirs[i], float(lengths[i]))
        if one is not None:
            out[i] = one(*args, normal=None if normals is None else normals[i])
        elif normals is None:
            out[i] = model.predict(*args)
        else:
            out[i] = model.predict(*args, normal=normals[i])  # type: ignore[call-arg]
    return out if b.batched else out[0]
