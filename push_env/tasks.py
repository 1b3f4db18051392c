"""What the robot knows of its task: the public, frozen :class:`Task` that policies are built from.

The env builds its ``task`` from its config (``env.unwrapped.task``), and so can anyone else
(:meth:`Task.from_config`), without an env. A task holds the object's shape, the path, the
step, the pusher, the start noise the robot expects, the action and observation layout, the
transit, and the NOMINAL world settings the robot may assume. It never holds what
``randomize`` draws at reset (the true friction, the centre-of-mass offset, floor patches):
the robot does not know those.

Planners take a task (``SamplingPlanner.from_task(task)``) instead of reading env attributes one
by one; nothing in it changes during an episode.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import TYPE_CHECKING, Any

import numpy as np
from gymnasium import spaces

from push_env import constants as C
from push_env.config import PushTaskConfig
from push_env.mechanics.actions import ActionCodec
from push_env.mechanics.geometry import Polygon, make_shape
from push_env.mechanics.models import PushModel, make_model
from push_env.mechanics.paths import Path, make_path

if TYPE_CHECKING:  # pymunk is imported only when the world's parameters are asked for
    from push_env.world_params import WorldParams

__all__ = ["OBS_POSITION_BOUND", "Task"]

OBS_POSITION_BOUND = 50.0  # [m] observation clip for positions (far beyond any task)


@dataclass(frozen=True)
class Task:
    """A SensorlessPush task as the robot knows it (SI units). Frozen; equal for equal configs.

    ``polygon`` and ``path`` are the geometry built from ``shape`` and ``path_spec`` (they take
    no part in equality: the specs do). ``belief_model`` is the model of the env's belief, a
    name or a model object; :meth:`belief` gives it as a model.
    """

    shape: str | tuple[tuple[float, float], ...]  # a shape name or the object's vertices [m]
    path_spec: str | tuple[tuple[float, float], ...]  # a path name or its waypoints [m]
    step_size: float  # [m] push length
    pusher_radius: float  # [m]
    floor_friction: float  # [-] nominal object-floor coefficient (never a randomize draw)
    contact_friction: float  # [-] pusher-object coefficient the robot assumes
    mass: float  # [kg] nominal object mass
    start_noise: tuple[float, float]  # [m, rad] std of the true start pose's error
    tolerance: float  # [m] the observed pose within this of the path's end ends the episode
    max_pushes: int  # truncation
    action_type: str  # "continuous" or "discrete"
    n_actions: int  # contacts of the discrete action space
    push_length_action: bool  # a second action component sets the push length
    observation: str  # "belief" (sensorless) or "true" (the pose is sensed before each push)
    belief_model: str | PushModel  # the model of the env's belief
    transit: str  # "teleport" or "unicycle"
    safety_margin: float  # [m] clearance beyond the pusher radius during transit
    lookahead: tuple[float, ...]  # [m] observed path points ahead of the projection
    solver_iterations: int = C.SOLVER_ITERATIONS  # [-] of the pymunk world (numerical)
    n_push_lengths: int = 1  # strokes per contact of the discrete action space
    polygon: Polygon = field(compare=False, repr=False, default=None)  # type: ignore[assignment]
    path: Path = field(compare=False, repr=False, default=None)  # type: ignore[assignment]

    def __post_init__(self) -> None:
        if self.polygon is None:
            object.__setattr__(self, "polygon", make_shape(self.shape))
        if self.path is None:
            object.__setattr__(self, "path", make_path(self.path_spec))

    @classmethod
    def from_config(
        cls, config: PushTaskConfig, pusher_radius: float = C.PUSHER_RADIUS, **geometry: Any
    ) -> Task:
        """The task of ``config`` (``geometry``: an already built ``polygon``/``path``).

        Every field named like a config field is copied from it (``path`` excepted: the
        config's is the spec, the task's the built path).
        """
        same = {f.name for f in fields(cls)} & {f.name for f in fields(config)} - {"path"}
        return cls(
            **{name: getattr(config, name) for name in same},
            path_spec=config.path,
            tolerance=config.tolerance,
            pusher_radius=float(pusher_radius),
            **geometry,
        )

    @classmethod
    def make(cls, **kwargs: Any) -> Task:
        """The task of ``gym.make("SensorlessPush-v0", **kwargs)``, without making the env."""
        return cls.from_config(PushTaskConfig(**kwargs))

    # ------------------------------------------------------------------ derived
    @property
    def shape_name(self) -> str | None:
        """The shape's name, or None for a custom polygon."""
        return self.shape if isinstance(self.shape, str) else None

    @property
    def closed_loop(self) -> bool:
        """Whether the robot senses the pose before every push (``observation="true"``)."""
        return self.observation == "true"

    @property
    def discrete_actions(self) -> int | None:
        """Number of discrete contacts, or None for the continuous action space (the space has
        ``n_push_lengths`` actions per contact: :attr:`codec`)."""
        return self.n_actions if self.action_type == "discrete" else None

    @property
    def codec(self) -> ActionCodec:
        """The action codec of the task: action <-> (perimeter fraction, push length)."""
        return ActionCodec(
            self.step_size, self.push_length_action, self.discrete_actions, self.n_push_lengths
        )

    @property
    def action_space(self) -> spaces.Space:
        """A new action space of the task (the env's ``action_space``)."""
        shape = self.codec.shape
        if not shape:
            return spaces.Discrete(self.codec.size)
        return spaces.Box(-1.0, 1.0, shape, np.float32)

    @property
    def observation_space(self) -> spaces.Box:
        """A new observation space of the task (the env's ``observation_space``)."""
        b = OBS_POSITION_BOUND
        k = len(self.lookahead)
        high = np.array([b, b, 1, 1] + [b] * (2 * k) + [1, 1, 1, 1], dtype=np.float32)
        low = -high
        low[-2:] = 0.0
        return spaces.Box(low, high, dtype=np.float32)

    @property
    def world_params(self) -> WorldParams:
        """The nominal world parameters (what the robot may assume of the physics)."""
        from push_env.world_params import WorldParams

        return WorldParams(
            floor_friction=self.floor_friction,
            contact_friction=self.contact_friction,
            mass=self.mass,
            pusher_radius=self.pusher_radius,
            iterations=self.solver_iterations,
        )

    def belief(self) -> PushModel:
        """The env's belief model as a model object (built from its name if it is one)."""
        if not isinstance(self.belief_model, str):
            return self.belief_model
        return make_model(
            self.belief_model,
            friction_radius=self.polygon.friction_radius,
            contact_friction=self.contact_friction,
        )
