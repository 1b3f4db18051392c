"""What both worlds share, without pymunk: the world's physical parameters and what one push did.

The pymunk world (:mod:`push_env.world`) and the quasi-static one
(:mod:`push_env.quasistatic_world`) take a :class:`WorldParams` and return a
:class:`PushResult`; keeping them here lets the quasi-static world, the calibration and the
tasks use them without importing pymunk.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from push_env import constants as C

FLOOR_MODELS = ("joints", "coulomb")  # WorldParams.floor_model: see the module docstring
# the cells, substep and solver iterations of each floor model (floor_params), with their
# sources in constants
FLOOR_SETTINGS = {
    "joints": {
        "min_friction_cells": C.MIN_FRICTION_CELLS,
        "dt": C.DT,
        "iterations": C.JOINTS_SOLVER_ITERATIONS,
    },
    "coulomb": {
        "min_friction_cells": C.COULOMB_FRICTION_CELLS,
        "dt": C.COULOMB_DT,
        "iterations": C.SOLVER_ITERATIONS,
    },
}


@dataclass(frozen=True)
class WorldParams:
    """Physical parameters of the world (SI units). Validated by the env's config."""

    floor_friction: float = C.FLOOR_FRICTION
    contact_friction: float = C.CONTACT_FRICTION
    mass: float = C.OBJECT_MASS
    pusher_radius: float = C.PUSHER_RADIUS
    push_speed: float = C.PUSH_SPEED
    dt: float = C.COULOMB_DT
    iterations: int = C.SOLVER_ITERATIONS
    min_friction_cells: int = C.COULOMB_FRICTION_CELLS
    approach_gap: float = C.APPROACH_GAP  # [m] pusher start outside the planned contact
    backoff: float = 0.05  # [m] the pusher backs off this far after a push (unicycle mode)
    floor_model: str = "coulomb"  # one of FLOOR_MODELS; "joints" is the older floor model

    def __post_init__(self) -> None:
        if self.floor_model not in FLOOR_MODELS:
            raise ValueError(f"floor_model must be one of {FLOOR_MODELS}, got {self.floor_model!r}")


def floor_params(params: WorldParams, floor_model: str) -> WorldParams:
    """``params`` with ``floor_model`` and that model's cells, substep and iterations
    (FLOOR_SETTINGS)."""
    if floor_model not in FLOOR_SETTINGS:
        raise ValueError(f"floor_model must be one of {FLOOR_MODELS}, got {floor_model!r}")
    return replace(params, floor_model=floor_model, **FLOOR_SETTINGS[floor_model])


@dataclass(frozen=True, kw_only=True)
class PushResult:
    """What one push really did (world frame, SI units), built by keyword."""

    pose_before: np.ndarray
    pose_after: np.ndarray
    pusher_start: np.ndarray  # where the pusher centre actually started
    pusher_end: np.ndarray  # where the pusher centre stopped
    touched: bool  # the pusher made contact with the object
    overlap: bool  # the planned start overlapped the true object; it was backed off until clear
    missed: bool  # the pusher swept its whole stroke without touching the object
    travel: float  # [m] distance the pusher travelled
    pushed: float  # [m] distance travelled while past first contact
    substeps: int  # pymunk steps simulated
    sim_time: float  # [s] simulated time
    robot_path: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    transit_contact: bool = False  # the robot touched the object outside the push (unicycle)
    transit_escape: bool = False  # transit began or ended inside the believed safety margin
    penetration: float = 0.0  # [m] how deep the pusher sat in the object when it stopped

    @classmethod
    def missed_push(
        cls,
        pose: np.ndarray,
        start: np.ndarray,
        end: np.ndarray,
        travel: float,
        sim_time: float,
        *,
        overlap: bool = False,
    ) -> PushResult:
        """A push whose pusher swept from ``start`` to ``end`` without touching the object
        (at rest at ``pose``, which it keeps), in ``sim_time`` and no substeps."""
        return cls(
            pose_before=pose,
            pose_after=pose.copy(),
            pusher_start=start,
            pusher_end=end,
            touched=False,
            overlap=overlap,
            missed=True,
            travel=travel,
            pushed=0.0,
            substeps=0,
            sim_time=sim_time,
        )
