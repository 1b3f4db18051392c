"""SB3 on the batched model world: an SB3 ``VecEnv`` over a Gymnasium 1.x vector env.

:class:`GymnasiumVecEnv` wraps a Gymnasium vector env in ``AutoresetMode.SAME_STEP`` (the
model world's :class:`push_env.vector_env.ModelVectorEnv`) as SB3 expects a ``VecEnv``: the
observations after autoreset, ``dones``, and per env an info dict that holds, at an episode's
end, ``terminal_observation``, ``TimeLimit.truncated`` and ``final_error``; ``reset_infos``
after each reset. :func:`make_model_vec_env` builds it for ``SensorlessPush-v0`` with
``physics="model"``, Monitor statistics included (``VecMonitor``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env import VecEnv, VecMonitor

__all__ = ["GymnasiumVecEnv", "make_model_vec_env"]


class GymnasiumVecEnv(VecEnv):
    """An SB3 ``VecEnv`` over a Gymnasium vector env with ``AutoresetMode.SAME_STEP``."""

    def __init__(self, venv: gym.vector.VectorEnv) -> None:
        mode = venv.metadata.get("autoreset_mode")
        if mode != AutoresetMode.SAME_STEP:
            raise ValueError(f"the vector env must autoreset in SAME_STEP mode, got {mode!r}")
        self.venv = venv
        self._actions: np.ndarray | None = None
        super().__init__(venv.num_envs, venv.single_observation_space, venv.single_action_space)

    def reset(self) -> np.ndarray:
        seeds = self._seeds if any(s is not None for s in self._seeds) else None
        obs, info = self.venv.reset(seed=seeds)
        self._reset_seeds()
        self.reset_infos = [{} for _ in range(self.num_envs)]
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = actions

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        obs, reward, term, trunc, info = self.venv.step(self._actions)
        dones = term | trunc
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        final = info.get("final_info", {})
        for i in np.flatnonzero(dones):  # only the envs whose episode ended
            infos[i] = {
                "terminal_observation": info["final_obs"][i],
                "TimeLimit.truncated": bool(trunc[i] and not term[i]),
                "final_error": float(final["final_error"][i]),
            }
            self.reset_infos[i] = {}
        return obs, reward.astype(np.float32), dones, infos

    def close(self) -> None:
        self.venv.close()

    def _indices(self, indices: Any) -> list[int]:
        if indices is None:
            return list(range(self.num_envs))
        return [indices] if isinstance(indices, int) else list(indices)

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        """The vector env's attribute, once per index (its envs share one object)."""
        return [getattr(self.venv, attr_name)] * len(self._indices(indices))

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        setattr(self.venv, attr_name, value)

    def env_method(
        self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any
    ) -> list[Any]:
        out = getattr(self.venv, method_name)(*method_args, **method_kwargs)
        return [out] * len(self._indices(indices))

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        return [False] * len(self._indices(indices))

    def get_images(self) -> Sequence[np.ndarray | None]:
        return [None] * self.num_envs


def make_model_vec_env(
    n_envs: int,
    seed: int | None = None,
    wrap: Callable[[gym.vector.VectorEnv], gym.vector.VectorEnv] | None = None,
    **env_kwargs: Any,
) -> VecEnv:
    """The SB3 VecEnv of ``n_envs`` model-world envs (``gym.make`` keywords, ``physics`` set
    to ``"model"``; ``max_episode_steps`` truncates), seeded ``seed + i``, with ``VecMonitor``;
    ``wrap`` wraps the Gymnasium vector env first (the planner's spread, say)."""
    import calibrate  # noqa: F401  (registers the model world's push models)
    import push_env

    env_kwargs = {**env_kwargs, "physics": "model"}
    venv = gym.make_vec(
        push_env.ENV_ID,
        num_envs=n_envs,
        vectorization_mode="vector_entry_point",
        autoreset_mode=AutoresetMode.SAME_STEP,
        **env_kwargs,
    )
    vec = GymnasiumVecEnv(venv if wrap is None else wrap(venv))
    if seed is not None:
        vec.seed(seed)
    return VecMonitor(vec)
