"""What ``randomize`` draws: the world the robot does not know (keys: ``RANDOMIZE_KEYS``).

Every draw comes from the env's ``np_random`` in a fixed order, so a seed fixes the world:
at reset the friction coefficients, the centre-of-mass offset and the floor patches
(:func:`draw_world`); at each push the executed contact's and direction's errors
(:func:`perturb_push`). None of it reaches the robot's :class:`push_env.tasks.Task`.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from push_env.mechanics.frames import rotate_vectors
from push_env.world_params import WorldParams

__all__ = [
    "OUT_OF_PRIOR",
    "PRESETS",
    "FloorPatches",
    "WorldDraw",
    "draw_world",
    "perturb_push",
    "randomize_preset",
]

PATCH_BORDER = 3.0  # [m] floor patches cover the path's bounding box grown by this

# Named mis-known worlds (the robustness presets' magnitudes), for `--randomize NAME` and
# `gym.make(..., randomize=randomize_preset(NAME))`. Each is a value of the `randomize` option.
_PRESET_PARTS: dict[str, dict[str, Any]] = {
    "floor": {"floor_friction": (0.25, 0.45)},  # floor mu uniform in 0.35 +- 0.1
    "contact": {"contact_friction": (0.25, 0.45)},  # pusher-object mu uniform in 0.35 +- 0.1
    "com": {"com_offset": 0.03},  # [m] CoM anywhere within 3 cm of the centroid
    "actuation": {  # the robot misses its push direction by 2 deg and its contact by 1 cm (std)
        "push_angle_noise": float(np.radians(2.0)),
        "contact_noise": 0.01,
    },
    "patches": {"floor_patches": (0.5, 0.3)},  # 0.5 m floor patches, mu * (1 +- 30 %)
}
# Named worlds beyond those ranges (one material each: a fixed value, or a CoM at a fixed
# distance in a direction drawn per episode), for reporting a planner on worlds it was not told
# of. The coefficients span ordinary dry material pairs (standard engineering friction tables):
# a polished plastic such as PTFE or acetal slides at about 0.1-0.2, rubber grips at about
# 0.6-0.8; a payload's CoM can sit several centimetres off the footprint's centroid.
COM_FAR = (0.05, 0.08)  # [m] CoM offsets beyond a 3 cm prior (the box carries up to ~9.7 cm)
CONTACT_SLIPPERY, CONTACT_GRIPPY = 0.1, 0.7  # [-] pusher-object: polished plastic, rubber
FLOOR_SLIPPERY, FLOOR_GRIPPY = 0.15, 0.6  # [-] object-floor: plastic on a smooth floor, rubber
ACTUATION_FACTOR = 2.0  # the `actuation` preset's errors, this many times larger
OUT_OF_PRIOR: dict[str, dict[str, Any]] = {
    **{f"com_{round(r * 100)}cm": {"com_offset": (r, r)} for r in COM_FAR},
    f"contact_{CONTACT_SLIPPERY:g}": {"contact_friction": CONTACT_SLIPPERY},
    f"contact_{CONTACT_GRIPPY:g}": {"contact_friction": CONTACT_GRIPPY},
    f"floor_{FLOOR_SLIPPERY:g}": {"floor_friction": FLOOR_SLIPPERY},
    f"floor_{FLOOR_GRIPPY:g}": {"floor_friction": FLOOR_GRIPPY},
    f"actuation_{ACTUATION_FACTOR:g}x": {
        k: ACTUATION_FACTOR * v for k, v in _PRESET_PARTS["actuation"].items()
    },
}
PRESETS: dict[str, dict[str, Any]] = {
    **_PRESET_PARTS,
    "all": {k: v for part in _PRESET_PARTS.values() for k, v in part.items()},
    **OUT_OF_PRIOR,  # `all` stays the union of the broken assumptions above
}


def randomize_preset(name: str) -> dict[str, Any]:
    """The ``randomize`` option of preset ``name`` (one of :data:`PRESETS`), a fresh dict."""
    if name not in PRESETS:
        raise ValueError(f"unknown randomize preset {name!r}; known: {sorted(PRESETS)}")
    return dict(PRESETS[name])


def parse_randomize(value: str | None) -> dict[str, Any]:
    """``--randomize`` of every command: a preset name of :data:`PRESETS` or a JSON object
    (None: nominal, ``{}``). ValueError naming the bad value; gym.make validates the keys."""
    if value is None:
        return {}
    if value in PRESETS:
        return randomize_preset(value)
    try:
        out = json.loads(value)
    except json.JSONDecodeError as exc:
        raise ValueError(
            f"--randomize: not a preset ({', '.join(PRESETS)}) nor a JSON object: {value!r} ({exc})"
        ) from exc
    if not isinstance(out, dict):
        raise ValueError(f"--randomize JSON must be an object, got {value!r}")
    return out


@dataclass(frozen=True)
class FloorPatches:
    """Square floor patches of side ``side`` [m] from ``origin`` [m], coefficients ``mu``."""

    origin: np.ndarray
    side: float
    mu: np.ndarray  # (nx, ny) floor coefficients [-]

    def friction_at(self, positions: np.ndarray) -> np.ndarray:
        """Floor coefficient of the patch under each world point (N, 2) (edge patches beyond)."""
        idx = np.floor((positions - self.origin) / self.side).astype(int)
        idx = np.clip(idx, 0, np.array(self.mu.shape) - 1)
        return self.mu[idx[:, 0], idx[:, 1]]


@dataclass(frozen=True)
class WorldDraw:
    """One episode's world: its parameters, CoM offset [m] and floor; ``truth`` for ``info``."""

    params: WorldParams
    com_offset: np.ndarray | None
    floor: FloorPatches | None
    truth: dict[str, Any]


def draw_world(
    randomize: dict[str, Any],
    nominal: WorldParams,
    waypoints: np.ndarray,
    rng: np.random.Generator,
) -> WorldDraw:
    """The world of an episode: ``nominal`` changed by what ``randomize`` draws from ``rng``."""
    params = nominal
    changes: dict[str, float] = {}
    for key in ("floor_friction", "contact_friction"):
        if key in randomize:
            v = randomize[key]
            changes[key] = float(rng.uniform(*v)) if isinstance(v, tuple) else float(v)
    if changes:
        params = replace(params, **changes)
    com = None
    reach = randomize.get("com_offset")
    if reach:  # a disc of radius `reach`, or the ring between radii (low, high): equal areas
        if isinstance(reach, tuple):
            lo, hi = reach
            r = np.sqrt(lo * lo + (hi * hi - lo * lo) * rng.uniform())
        else:
            r = reach * np.sqrt(rng.uniform())
        phi = rng.uniform(0, 2 * np.pi)
        com = np.array([r * np.cos(phi), r * np.sin(phi)])
    floor = None
    if "floor_patches" in randomize:
        side, spread = randomize["floor_patches"]
        lo = waypoints.min(axis=0) - PATCH_BORDER
        n = np.ceil((waypoints.max(axis=0) + PATCH_BORDER - lo) / side).astype(int)
        mu = params.floor_friction * (1 + spread * rng.uniform(-1, 1, size=(n[0], n[1])))
        floor = FloorPatches(lo, side, mu)
    return WorldDraw(params, com, floor, {**changes, "com_offset": com})


def perturb_push(
    randomize: dict[str, Any],
    contact: np.ndarray,
    normal: np.ndarray,
    rng: np.random.Generator,
) -> tuple[np.ndarray, np.ndarray]:
    """The executed contact and push direction (world frame): the planned ones with the
    errors ``contact_noise`` (along the edge) and ``push_angle_noise`` draw, in that order."""
    if randomize.get("contact_noise"):  # the robot misses its contact along the edge
        shift = randomize["contact_noise"] * rng.normal()
        contact = contact + shift * np.array([normal[1], -normal[0]])
    if randomize.get("push_angle_noise"):  # and its push direction
        normal = rotate_vectors(randomize["push_angle_noise"] * rng.normal(), normal)
    return contact, normal
