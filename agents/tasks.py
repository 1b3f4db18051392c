"""Task distributions for training: randomized start poses and a choice among named shapes.

No torch here: this module only wraps the Gymnasium env.

``SensorlessPushTasks-v0`` (registered by ``import agents``) draws, at every ``reset``, a shape
from ``shapes`` and a believed start pose around the path's start, then plays one episode of
``SensorlessPush-v0`` on it. With more than one shape the observation gains a one-hot of the
shape (in the order of ``shapes``), so one policy can tell the objects apart; with one shape the
observation is exactly the base env's, so a policy trained here runs on ``SensorlessPush-v0``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

import push_env
from push_env.config import SHAPE_NAMES

TASKS_ENV_ID = "SensorlessPushTasks-v0"


@dataclass(frozen=True)
class StartPoses:
    """Believed start poses drawn uniformly around the path's start (the robot knows where it
    placed the object; the env then adds its ``start_noise`` to get the true pose)."""

    xy: float = 0.0  # [m] half-width of the uniform offset of x and y
    theta: float = 0.0  # [rad] half-width of the uniform orientation

    def __post_init__(self) -> None:
        for name in ("xy", "theta"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"StartPoses.{name} must be finite and >= 0, got {v!r}")

    @property
    def active(self) -> bool:
        return self.xy > 0 or self.theta > 0

    def sample(self, rng: np.random.Generator, start: np.ndarray) -> np.ndarray:
        """One believed start pose [x, y, theta] around the path point ``start``."""
        dxy = rng.uniform(-self.xy, self.xy, size=2)
        return np.array([*(np.asarray(start, dtype=float) + dxy), rng.uniform(-1, 1) * self.theta])

    def options(self, seed: int, start: np.ndarray) -> dict[str, Any] | None:
        """Reset options for episode ``seed`` (the same pose for the same seed, any policy)."""
        if not self.active:
            return None
        return {"pose": self.sample(np.random.default_rng([seed, 7919]), start)}


#: The start-pose randomization of the "randomized start" task: 10 cm, 10 degrees.
RANDOM_START = StartPoses(xy=0.10, theta=math.radians(10.0))


class SensorlessPushTasks(gym.Env):
    """SensorlessPush-v0 on a shape and a believed start pose drawn at every reset.

    ## Arguments
    - ``shapes``: named shapes to draw from, uniformly (default ``("box",)``).
    - ``start_xy`` [m], ``start_theta`` [rad]: half-widths of the uniform believed start pose
      around the path's start (default 0: the base env's start).
    - every other keyword goes to each ``SensorlessPush-v0`` (``path``, ``observation``, ...).

    ## Observation Space
    The base env's, plus a one-hot of the shape when ``len(shapes) > 1``.

    ``info["shape"]`` names the episode's shape.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self,
        shapes: Sequence[str] = ("box",),
        start_xy: float = 0.0,
        start_theta: float = 0.0,
        render_mode: str | None = None,
        **env_kwargs: Any,
    ) -> None:
        shapes = (shapes,) if isinstance(shapes, str) else tuple(shapes)
        if not shapes:
            raise ValueError("shapes needs at least one shape name")
        for s in shapes:
            if s not in SHAPE_NAMES:
                raise ValueError(f"shapes must be names from {list(SHAPE_NAMES)}, got {s!r}")
        if "shape" in env_kwargs:
            raise ValueError("pass shapes=[...] instead of shape=")
        self.shapes = shapes
        self.start = StartPoses(float(start_xy), float(start_theta))
        self.render_mode = render_mode
        self.envs = [
            push_env.SensorlessPushEnv(shape=s, render_mode=render_mode, **env_kwargs)
            for s in shapes
        ]
        base = self.envs[0]
        self.action_space = base.action_space
        low, high = base.observation_space.low, base.observation_space.high
        if len(shapes) > 1:
            k = len(shapes)
            low = np.concatenate([low, np.zeros(k, np.float32)])
            high = np.concatenate([high, np.ones(k, np.float32)])
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        self._index = 0

    @property
    def env(self) -> push_env.SensorlessPushEnv:
        """The env of the current episode's shape."""
        return self.envs[self._index]

    def _obs(self, obs: np.ndarray) -> np.ndarray:
        return shape_features(obs, self._index, len(self.shapes))

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        options = dict(options or {})
        if "shape" in options:
            self._index = self.shapes.index(options.pop("shape"))
        else:
            self._index = int(self.np_random.integers(len(self.shapes)))
        env = self.env
        if "pose" not in options and self.start.active:
            options["pose"] = self.start.sample(self.np_random, env.path.start)
        sub_seed = int(self.np_random.integers(2**31 - 1))
        obs, info = env.reset(seed=sub_seed, options=options or None)
        info["shape"] = self.shapes[self._index]
        return self._obs(obs), info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = self.env.step(action)
        info["shape"] = self.shapes[self._index]
        return self._obs(obs), reward, terminated, truncated, info

    def render(self) -> np.ndarray | None:
        return self.env.render()

    def close(self) -> None:
        for env in self.envs:
            env.close()

    def describe(self) -> dict[str, Any]:
        """Plain-data description of the distribution (for a model's config.yml)."""
        return {"shapes": list(self.shapes), **asdict(self.start)}


def shape_features(obs: np.ndarray, index: int, n_shapes: int) -> np.ndarray:
    """``obs`` with a one-hot of shape ``index`` appended (unchanged when ``n_shapes == 1``)."""
    if n_shapes <= 1:
        return obs
    one_hot = np.zeros((*np.shape(obs)[:-1], n_shapes), dtype=np.float32)
    one_hot[..., index] = 1.0
    return np.concatenate([np.asarray(obs, dtype=np.float32), one_hot], axis=-1)


def register() -> None:
    """Register ``SensorlessPushTasks-v0`` with Gymnasium (idempotent)."""
    if TASKS_ENV_ID not in gym.registry:
        gym.register(id=TASKS_ENV_ID, entry_point="agents.tasks:SensorlessPushTasks")
