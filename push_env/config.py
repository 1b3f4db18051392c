"""Configuration of a SensorlessPush task: one frozen dataclass, validated once.

Every keyword of ``gym.make("SensorlessPush-v0", ...)`` is a field here; an unknown keyword is
a ``TypeError`` from the dataclass and a bad value a ``ValueError`` naming it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from push_env import constants as C
from push_env.mechanics.models import MODEL_NAMES

SHAPE_NAMES = ("box", "triangle", "z_shape")
PATH_NAMES = ("s_curve", "straight", "arc")
OBSERVATIONS = ("belief", "true")
BELIEF_MODELS = MODEL_NAMES  # the one list of model names: push_env.mechanics.models
TRANSITS = ("teleport", "unicycle")
# the world: push_env.world, push_env.quasistatic_world or push_env.model_world
PHYSICS = ("pymunk", "quasistatic", "model")
ACTION_TYPES = ("continuous", "discrete")
# the per-push reward (push_env.step_terms.reward_terms): "shaped", potential-based progress
# and lateral error plus the final error at the episode's end; "progress", the reward
# before it (progress minus the lateral error's level every push); or "path", the shaped
# reward plus the lateral error integrated over the progress (the area off the path)
REWARD_MODES = ("shaped", "progress", "path")
LOOKAHEAD = (0.0, 0.25, 0.5, 1.0, 2.0)  # [m] path points ahead of the projection, observed
# The world parameters `randomize` can draw at each reset (the robot's model does not know them):
RANDOMIZE_KEYS = {
    "floor_friction": "world floor coefficient: a value or a (low, high) uniform range",
    "contact_friction": "world pusher-object coefficient: a value or a (low, high) range",
    "floor_patches": "(patch side [m], relative spread): square floor patches, mu*(1 +- spread)",
    "com_offset": "[m] centre of mass moved from the centroid, uniform in a disc of this radius, "
    "or a (low, high) pair: uniform over the ring between those radii (low = high: that far)",
    "push_angle_noise": "[rad] std of the executed push direction's error",
    "contact_noise": "[m] std of the executed contact's error along the perimeter",
}


def _as_points(value: Any, what: str, min_points: int) -> tuple[tuple[float, float], ...]:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(
            f"{what} must be a name or a list of (x, y) points, got {value!r}"
        ) from exc
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(
            f"{what} must be a list of (x, y) points, got shape {arr.shape}: {value!r}"
        )
    if len(arr) < min_points:
        raise ValueError(f"{what} needs at least {min_points} points, got {len(arr)}: {value!r}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what} has a non-finite coordinate: {value!r}")
    return tuple((float(x), float(y)) for x, y in arr)


def _positive(name: str, value: Any, *, allow_zero: bool = False) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a number, got {value!r}") from exc
    ok = math.isfinite(v) and (v >= 0 if allow_zero else v > 0)
    if not ok:
        bound = "non-negative" if allow_zero else "positive"
        raise ValueError(f"{name} must be {bound} and finite, got {value!r}")
    return v


def _choice(name: str, value: Any, options: Sequence[str]) -> str:
    if value not in options:
        raise ValueError(f"{name} must be one of {list(options)}, got {value!r}")
    return value


def _randomize_value(key: str, value: Any) -> float | tuple[float, float]:
    if key not in RANDOMIZE_KEYS:
        raise ValueError(f"unknown randomize key {key!r}; known: {sorted(RANDOMIZE_KEYS)}")
    name = f"randomize[{key!r}]"
    if key in ("floor_friction", "contact_friction", "com_offset") and np.ndim(value) == 1:
        if len(value) != 2:
            raise ValueError(f"{name} must be a value or a (low, high) pair, got {value!r}")
        lo, hi = (_positive(name, v, allow_zero=True) for v in value)
        if lo > hi:
            raise ValueError(f"{name} must have low <= high, got {value!r}")
        return (lo, hi)
    if key == "floor_patches":
        if np.ndim(value) != 1 or len(value) != 2:
            raise ValueError(f"{name} must be (patch side [m], relative spread), got {value!r}")
        side = _positive(name, value[0])
        spread = _positive(name, value[1], allow_zero=True)
        if spread >= 1:
            raise ValueError(f"{name} relative spread must be below 1, got {value!r}")
        return (side, spread)
    return _positive(name, value, allow_zero=True)


@dataclass(frozen=True)
class PushTaskConfig:
    """A task: object, path, physics, and what the robot senses. SI units.

    Defaults are the paper's main experiment: the 0.7 m box along the 4 m S-curve with
    0.18 m pushes on a mu = 0.35 floor, sensorless.
    """

    shape: str | tuple[tuple[float, float], ...] = "box"
    path: str | tuple[tuple[float, float], ...] = "s_curve"
    step_size: float = C.STEP_SIZE  # [m]
    floor_friction: float = C.FLOOR_FRICTION  # [-]
    contact_friction: float = C.CONTACT_FRICTION  # [-]
    mass: float = C.OBJECT_MASS  # [kg]
    max_pushes: int = C.MAX_PUSHES
    start_noise: tuple[float, float] = C.START_NOISE  # [m, rad] std of the true start pose error
    observation: str = "belief"
    belief_model: Any = "paper"  # a name of BELIEF_MODELS, or a model with predict(...)
    transit: str = "teleport"
    safety_margin: float = C.SAFETY_MARGIN  # [m]
    push_length_action: bool = False
    action_type: str = "continuous"
    n_actions: int = 64
    # discrete only: strokes per contact, action k = contact k // L with stroke (k % L + 1) / L
    # of step_size (1: every push a full step, the paper's); Discrete(n_actions * n_push_lengths)
    n_push_lengths: int = 1
    # reward penalty per metre of lateral error (its change if shaped; + per m^2 of area if path)
    lateral_weight: float = 1.0
    reward_mode: str = "shaped"  # one of REWARD_MODES
    final_weight: float = 1.0  # [1/m] shaped, path: penalty per metre of final error at the end
    unreachable_penalty: float = 0.5  # reward penalty for a contact the pusher cannot reach
    goal_tolerance: float | None = None  # [m] default: half a step
    lookahead: tuple[float, ...] = LOOKAHEAD
    randomize: dict[str, Any] = field(default_factory=dict)
    physics: str = "pymunk"  # one of PHYSICS
    # [-] pymunk solver iterations (numerical, not physical: for studies of how much a result
    # depends on the solver, docs/physics/world_ensemble.md)
    solver_iterations: int = C.SOLVER_ITERATIONS

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        if isinstance(self.shape, str):
            _choice("shape", self.shape, SHAPE_NAMES)
        else:
            set_(self, "shape", _as_points(self.shape, "shape", 3))
        if isinstance(self.path, str):
            _choice("path", self.path, PATH_NAMES)
        else:
            set_(self, "path", _as_points(self.path, "path", 2))
        set_(self, "step_size", _positive("step_size", self.step_size))
        set_(
            self,
            "floor_friction",
            _positive("floor_friction", self.floor_friction, allow_zero=True),
        )
        set_(
            self,
            "contact_friction",
            _positive("contact_friction", self.contact_friction, allow_zero=True),
        )
        set_(self, "mass", _positive("mass", self.mass))
        if isinstance(self.max_pushes, bool) or not isinstance(self.max_pushes, int | np.integer):
            raise ValueError(f"max_pushes must be a positive integer, got {self.max_pushes!r}")
        if self.max_pushes < 1:
            raise ValueError(f"max_pushes must be a positive integer, got {self.max_pushes!r}")
        set_(self, "max_pushes", int(self.max_pushes))
        noise = self.start_noise
        if np.ndim(noise) == 0:
            if isinstance(noise, int | float) and not isinstance(noise, bool) and noise == 0:
                noise = (0.0, 0.0)  # the paper's exact start
            else:
                raise ValueError(
                    "start_noise must be a pair (position std [m], angle std [rad]), or 0 for "
                    f"the exact start, got {noise!r}"
                )
        if len(noise) != 2:
            raise ValueError(f"start_noise must have 2 entries, got {noise!r}")
        set_(
            self,
            "start_noise",
            (
                _positive("start_noise[0]", noise[0], allow_zero=True),
                _positive("start_noise[1]", noise[1], allow_zero=True),
            ),
        )
        _choice("observation", self.observation, OBSERVATIONS)
        if isinstance(self.belief_model, str):
            _choice("belief_model", self.belief_model, BELIEF_MODELS)
        elif not callable(getattr(self.belief_model, "predict", None)):
            raise ValueError(
                f"belief_model must be one of {list(BELIEF_MODELS)} or a model with "
                f"predict(pose, contact, direction, length), got {self.belief_model!r}"
            )
        _choice("transit", self.transit, TRANSITS)
        _choice("physics", self.physics, PHYSICS)
        if self.physics != "pymunk" and self.transit == "unicycle":
            raise ValueError(
                f"transit='unicycle' needs physics='pymunk': the {self.physics} world has no "
                "dynamics to drive a robot with"
            )
        iterations = self.solver_iterations
        if isinstance(iterations, bool) or not isinstance(iterations, int | np.integer):
            raise ValueError(f"solver_iterations must be a positive integer, got {iterations!r}")
        if iterations < 1:
            raise ValueError(f"solver_iterations must be a positive integer, got {iterations!r}")
        if self.physics != "pymunk" and iterations != C.SOLVER_ITERATIONS:
            raise ValueError(
                f"solver_iterations applies to physics='pymunk' (the {self.physics} world has "
                f"no iterative solver), got {iterations!r}"
            )
        set_(self, "solver_iterations", int(iterations))
        _choice("action_type", self.action_type, ACTION_TYPES)
        set_(self, "safety_margin", _positive("safety_margin", self.safety_margin, allow_zero=True))
        if not isinstance(self.n_actions, int | np.integer) or self.n_actions < 2:
            raise ValueError(f"n_actions must be an integer >= 2, got {self.n_actions!r}")
        lengths = self.n_push_lengths
        if isinstance(lengths, bool) or not isinstance(lengths, int | np.integer) or lengths < 1:
            raise ValueError(f"n_push_lengths must be a positive integer, got {lengths!r}")
        if lengths != 1 and self.action_type != "discrete":
            raise ValueError(
                "n_push_lengths applies to action_type='discrete' (a continuous action sets the "
                f"length with push_length_action=True), got n_push_lengths={lengths!r}"
            )
        set_(self, "n_push_lengths", int(lengths))
        set_(
            self,
            "lateral_weight",
            _positive("lateral_weight", self.lateral_weight, allow_zero=True),
        )
        _choice("reward_mode", self.reward_mode, REWARD_MODES)
        set_(self, "final_weight", _positive("final_weight", self.final_weight, allow_zero=True))
        set_(
            self,
            "unreachable_penalty",
            _positive("unreachable_penalty", self.unreachable_penalty, allow_zero=True),
        )
        if self.goal_tolerance is not None:
            set_(self, "goal_tolerance", _positive("goal_tolerance", self.goal_tolerance))
        look = tuple(_positive("lookahead", d, allow_zero=True) for d in self.lookahead)
        if not look:
            raise ValueError(f"lookahead needs at least one distance, got {self.lookahead!r}")
        set_(self, "lookahead", look)
        if not isinstance(self.randomize, dict):
            raise ValueError(f"randomize must be a dict, got {self.randomize!r}")
        set_(self, "randomize", {k: _randomize_value(k, v) for k, v in self.randomize.items()})

    @property
    def tolerance(self) -> float:
        """[m] distance from the path's end at which the observed pose counts as arrived."""
        return self.step_size / 2 if self.goal_tolerance is None else self.goal_tolerance

    def to_dict(self) -> dict[str, Any]:
        """Plain-data form (JSON/YAML friendly); a model object as its ``name``."""
        d = {f.name: getattr(self, f.name) for f in fields(self)}
        if not isinstance(d["belief_model"], str):
            model = d["belief_model"]
            d["belief_model"] = str(getattr(model, "name", type(model).__name__))
        for key in ("shape", "path"):
            if not isinstance(d[key], str):
                d[key] = [list(p) for p in d[key]]
        d["start_noise"] = list(d["start_noise"])
        d["lookahead"] = list(d["lookahead"])
        d["randomize"] = {
            k: list(v) if isinstance(v, tuple) else v for k, v in d["randomize"].items()
        }
        return d
