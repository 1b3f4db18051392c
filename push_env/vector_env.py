"""``gym.make_vec("SensorlessPush-v0", num_envs=N, physics="model")``: N envs in one numpy call.

:class:`ModelVectorEnv` is a native Gymnasium 1.x vector env over
:class:`push_env.model_world.ModelBatch`: the single env's spaces, observation, reward,
termination, truncation and ``info`` keys (batched with their ``_key`` masks, as
:class:`gymnasium.vector.SyncVectorEnv` batches them), autoreset in either of Gymnasium's modes
(``AutoresetMode.NEXT_STEP``, the default, or ``SAME_STEP``, with ``final_obs`` and
``final_info``), and ``max_episode_steps`` as :class:`gymnasium.wrappers.TimeLimit` would
(``info["final_error"]`` there too; the reward's final term only where the env itself ends
the episode, as for the single env under a ``TimeLimit``).
``reset(seed=s)`` seeds env i with ``s + i``: its trajectory does not depend on N.

:func:`make_vector_env` is the registered ``vector_entry_point``; for another physics it
returns the :class:`gymnasium.vector.SyncVectorEnv` of single envs that ``make_vec`` built
before.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from push_env.config import PushTaskConfig
from push_env.model_world import ModelBatch
from push_env.tasks import Task

__all__ = ["ModelVectorEnv", "make_vector_env"]


def make_vector_env(num_envs: int = 1, **kwargs: Any) -> VectorEnv:
    """The vector env of ``make_vec``: :class:`ModelVectorEnv` for ``physics="model"``, else
    a :class:`gymnasium.vector.SyncVectorEnv` of ``num_envs`` single envs."""
    if kwargs.get("physics") == "model":
        return ModelVectorEnv(num_envs, **kwargs)
    from push_env import ENV_ID

    limit = kwargs.pop("max_episode_steps", None)
    return gym.vector.SyncVectorEnv(
        [lambda: gym.make(ENV_ID, max_episode_steps=limit, **kwargs) for _ in range(num_envs)]
    )


def _mask(info: dict[str, Any], rows: np.ndarray) -> dict[str, Any]:
    """``info`` with a ``_key`` mask (True at ``rows``) beside every key, nested dicts too."""
    out: dict[str, Any] = {}
    for key, value in info.items():
        out[key] = _mask(value, rows) if isinstance(value, dict) else value
        out[f"_{key}"] = rows.copy()
    return out


def _copy(info: dict[str, Any], rows: np.ndarray) -> dict[str, Any]:
    """A copy of ``info``'s values (no masks, no ``final_obs``), zero outside ``rows``."""
    out: dict[str, Any] = {}
    for key, value in info.items():
        if key.startswith("_") or key == "final_obs":
            continue
        if isinstance(value, dict):
            out[key] = _copy(value, rows)
        else:
            keep = rows.reshape(-1, *[1] * (value.ndim - 1))
            out[key] = np.where(keep, value, np.zeros_like(value))
    return out


def _put(info: dict[str, Any], rows: np.ndarray, part: dict[str, Any]) -> None:
    """Write ``part`` (arrays of ``len(rows)`` rows) into ``info``'s arrays at ``rows``."""
    for key, value in part.items():
        if isinstance(value, dict):
            _put(info[key], rows, value)
        elif key in info:
            info[key][rows] = value


class ModelVectorEnv(VectorEnv):
    """N SensorlessPush envs in the model world, stepped together (see the module docstring).

    Keywords are those of ``gym.make("SensorlessPush-v0", ...)`` (``physics="model"``), plus
    ``max_episode_steps`` (truncate after that many pushes) and ``autoreset_mode``.
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(
        self,
        num_envs: int,
        *,
        max_episode_steps: int | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        **kwargs: Any,
    ) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs must be a positive integer, got {num_envs!r}")
        if max_episode_steps is not None and not (
            isinstance(max_episode_steps, int) and max_episode_steps >= 1
        ):
            raise ValueError(
                f"max_episode_steps must be a positive integer, got {max_episode_steps!r}"
            )
        mode = AutoresetMode(autoreset_mode)
        if mode == AutoresetMode.DISABLED:
            raise ValueError("autoreset_mode must be NEXT_STEP or SAME_STEP, got DISABLED")
        kwargs.setdefault("physics", "model")
        self.config = cfg = PushTaskConfig(**kwargs)
        if cfg.physics != "model":
            raise ValueError(f"ModelVectorEnv needs physics='model', got {cfg.physics!r}")
        self.task = Task.make(**kwargs)
        self.batch = ModelBatch(cfg, self.task, num_envs)
        self.num_envs = num_envs
        self.max_episode_steps = max_episode_steps
        self.metadata = {**self.metadata, "autoreset_mode": mode}
        self.single_observation_space = self.task.observation_space
        self.single_action_space = self.task.action_space
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._autoreset = np.zeros(num_envs, dtype=bool)
        self._elapsed = np.zeros(num_envs, dtype=np.int64)

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset every env (or those of ``options["reset_mask"]``); env i is seeded
        ``seed + i`` (or ``seed[i]``), an unseeded env continues its stream."""
        n = self.num_envs
        options = dict(options or {})
        mask = np.asarray(options.pop("reset_mask", np.ones(n, bool)), dtype=bool)
        if options:
            raise ValueError(f"unknown reset options {sorted(options)}; known: reset_mask")
        if mask.shape != (n,):
            raise ValueError(f"reset_mask must have shape ({n},), got {mask.shape}")
        seeds = [seed + i for i in range(n)] if isinstance(seed, int) else seed
        if seeds is not None:
            if len(seeds) != n:
                raise ValueError(f"seed must be an int or {n} seeds, got {seed!r}")
            for i, s in enumerate(seeds):
                if s is not None and mask[i]:
                    self.batch.rngs[i] = seeding.np_random(s)[0]
        rows = np.flatnonzero(mask)
        obs, part = self.batch.reset(rows)
        self._elapsed[rows] = 0
        self._autoreset[rows] = False
        if mask.all():
            return obs, _mask(part, mask)
        return self._merge(obs, part, rows)

    def _merge(
        self, obs: np.ndarray, part: dict[str, Any], rows: np.ndarray
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Full-size observations and info with ``part`` at ``rows`` (masks True there)."""
        n = self.num_envs
        full = np.zeros((n, *obs.shape[1:]), dtype=obs.dtype)
        full[rows] = obs
        mask = np.zeros(n, bool)
        mask[rows] = True

        def grow(d: dict[str, Any]) -> dict[str, Any]:
            out = {}
            for k, v in d.items():
                if isinstance(v, dict):
                    out[k] = grow(v)
                else:
                    out[k] = np.zeros((n, *v.shape[1:]), dtype=v.dtype)
                    out[k][rows] = v
            return out

        return full, _mask(grow(part), mask)

    def step(
        self, actions: Any
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """One push in every env, with Gymnasium's autoreset (see the module docstring)."""
        mode = self.metadata["autoreset_mode"]
        restart = np.flatnonzero(self._autoreset)
        obs, reward, term, trunc, info = self.batch.step(actions)
        self._elapsed += 1
        if self.max_episode_steps is not None:
            trunc = trunc | (self._elapsed >= self.max_episode_steps)
        done = term | trunc
        has_final = done.copy()
        if mode == AutoresetMode.NEXT_STEP and restart.size:
            # the envs that ended last step start again instead (their action is ignored)
            has_final[restart] = False
            r_obs, r_info = self.batch.reset(restart)
            obs[restart] = r_obs
            reward[restart] = 0.0
            term[restart] = trunc[restart] = False
            done[restart] = False
            self._elapsed[restart] = 0
            _put(info, restart, r_info)
        final_error = info.pop("final_error")
        cut = has_final & np.isnan(final_error)  # the time limit ended it: the error there too
        if cut.any():
            end, xy = self.task.path.waypoints[-1], info["true_pose"][:, :2]
            final_error = np.where(cut, np.hypot(xy[:, 0] - end[0], xy[:, 1] - end[1]), final_error)
        stepped = np.ones(self.num_envs, bool)
        stepped[restart] = False  # a reset's info has no reward terms (the single env's)
        terms = info.pop("reward_terms")
        out = _mask(info, np.ones(self.num_envs, bool))
        out["reward_terms"] = _mask(
            {k: np.where(stepped, v, 0.0) for k, v in terms.items()}, stepped
        )
        out["_reward_terms"] = stepped
        out["final_error"], out["_final_error"] = np.where(has_final, final_error, 0.0), has_final
        if mode == AutoresetMode.SAME_STEP and done.any():
            rows = np.flatnonzero(done)
            final_obs = np.full(self.num_envs, None, dtype=object)
            for i in rows:
                final_obs[i] = obs[i].copy()
            out["final_obs"], out["_final_obs"] = final_obs, done.copy()
            out["final_info"] = _mask(_copy(out, done), done)
            out["_final_info"] = done.copy()
            r_obs, r_info = self.batch.reset(rows)
            obs[rows] = r_obs
            self._elapsed[rows] = 0
            _put(out, rows, r_info)
            self._autoreset[:] = False
        else:
            self._autoreset = done
        return obs, reward, term, trunc, out
