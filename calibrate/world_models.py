"""The push models of the model world (``physics="model"``), and how close they are to pymunk.

:func:`world_model` gives :mod:`push_env.model_world` (one floor down, which cannot import
this package) the push model of a task: the calibrated model of
:class:`calibrate.task_models.TaskModels` or, when
``randomize`` draws the physics, the stack of ``MODEL_VARIANTS`` variant models of the prior it
spans (:mod:`calibrate.variants`). Importing ``calibrate`` registers it
(:func:`push_env.model_world.register_world_models`). :func:`one_push_errors` and
:func:`model_error_std` measure the model against pymunk on held-out pushes: the size of the
model world's noise (``push_env.model_world.MODEL_ERROR_STD``) and its fidelity figures
(docs/model-world.md).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from push_env.constants import MIN_PUSH_LENGTH
from push_env.mechanics.frames import wrap_angle_atan2
from push_env.mechanics.models.table import TabulatedModel
from push_env.model_world import register_world_models
from push_env.tasks import Task

__all__ = ["MODEL_VARIANTS", "model_error_std", "one_push_errors", "world_model"]

# Worlds that stand for the randomize prior (calibrate.variants' default design, the count
# robust plans with: baselines.registry.PRIOR).
MODEL_VARIANTS = 16
_WORLD_KEYS = ("com_offset", "contact_friction", "floor_friction", "floor_patches")


def _range(randomize: dict[str, Any], key: str, nominal: float) -> tuple[float, float]:
    v = randomize.get(key, nominal)
    return (float(v[0]), float(v[1])) if isinstance(v, tuple) else (float(v), float(v))


def world_model(task: Task, randomize: dict[str, Any]) -> tuple[TabulatedModel, np.ndarray | None]:
    """The push model of the model world and, if ``randomize`` draws the physics, the
    coordinates (K, 4) of its layers' worlds: CoM x, y [m], contact and floor coefficient."""
    from calibrate.task_models import TaskModels  # pymunk, only when a world is made
    from calibrate.variants import PhysicsPrior, variant_models

    models = TaskModels.of_task(task)
    if not any(k in randomize for k in _WORLD_KEYS):
        return models.calibrated, None
    if isinstance(randomize.get("com_offset"), tuple):
        raise ValueError(f"physics='model' models a CoM disc, not a ring: {randomize!r}")
    lo, hi = _range(randomize, "floor_friction", task.floor_friction)
    if "floor_patches" in randomize:  # a patch multiplies the floor by 1 +- spread
        spread = randomize["floor_patches"][1]
        lo, hi = lo * (1 - spread), hi * (1 + spread)
    try:
        prior = PhysicsPrior(
            com_offset=float(randomize.get("com_offset", 0.0)),
            contact_friction=_range(randomize, "contact_friction", task.contact_friction),
            floor_friction=(lo, hi),
            n_variants=MODEL_VARIANTS,
        )
    except ValueError as exc:
        raise ValueError(f"physics='model' cannot model randomize={randomize!r}: {exc}") from exc
    worlds = prior.variants()
    coords = np.array([[*v.com_offset, v.contact_friction, v.floor_friction] for v in worlds])
    return TabulatedModel.stack(variant_models(models, prior)), coords


def one_push_errors(task: Task, n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Errors (n, 3) [m, m, rad] of the model world's push model (nominal world, no noise)
    against pymunk on ``n`` held-out pushes from rest, and their strokes (n,) [m]: contacts
    uniform on the perimeter where the pusher can reach, strokes uniform in [1 mm, step], the
    directions off the normal by 2 deg and the contacts by 1 cm (std, the ``actuation``
    preset). Object frame before the push, model minus world."""
    from push_env.world import PushWorld  # pymunk: only to measure

    rng = np.random.default_rng(seed)
    model, _ = world_model(task, {})
    params = task.world_params
    world = PushWorld(task.polygon, params)
    s = rng.uniform(0, 1, n)
    bad = ~task.polygon.reachable(s, params.pusher_radius)
    while bad.any():  # only contacts the env would push at (a concave outline has others)
        s[bad] = rng.uniform(0, 1, int(bad.sum()))
        bad = ~task.polygon.reachable(s, params.pusher_radius)
    point, normal, _ = task.polygon.point_at(s)
    angle = np.radians(2.0) * rng.normal(size=n)
    c, si = np.cos(angle), np.sin(angle)
    d = np.stack([c * normal[:, 0] - si * normal[:, 1], si * normal[:, 0] + c * normal[:, 1]], 1)
    point = point + 0.01 * rng.normal(size=(n, 1)) * np.stack([normal[:, 1], -normal[:, 0]], 1)
    length = rng.uniform(MIN_PUSH_LENGTH, task.step_size, n)
    predicted = model.predict(np.zeros(3), point, d, length)
    back = params.pusher_radius + params.approach_gap
    out = np.zeros((n, 3))
    for i in range(n):
        world.set_pose(np.zeros(3))
        out[i] = world.push(point[i] - back * d[i], d[i], float(length[i])).pose_after
    err = predicted - out
    err[:, 2] = wrap_angle_atan2(err[:, 2])
    return err, length


def model_error_std(task: Task, n: int, seed: int) -> np.ndarray:
    """[m, m, rad] The noise std per full step that matches :func:`one_push_errors`: the
    least-squares fit of ``err = std * (stroke / step) * z``, z standard normal."""
    err, length = one_push_errors(task, n, seed)
    scale = length / task.step_size
    return np.sqrt((err**2).sum(axis=0) / (scale**2).sum())


register_world_models(world_model)
