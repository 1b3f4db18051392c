"""The model world's outputs, bit for bit: SHA-256 digests of whole trajectories, pinned.

Each case steps 16 envs 200 times with seeded random actions and hashes every array the
vector env returns (observations, rewards, terminations, truncations, every info key with its
mask, ``final_obs`` and ``final_info``), resets and autoresets included, on either backend of
the disc model (:mod:`push_env.mechanics.models._kernels`). A speed change to the
model world must leave every digest as it is; a change of results must re-pin them on purpose.
"""

from __future__ import annotations

import hashlib
from typing import Any

import gymnasium as gym
import numpy as np
import pytest

import calibrate  # noqa: F401  (registers the model world's push models)
import push_env
from calibrate.task_models import forget_task_models
from push_env.mechanics.models import _kernels
from push_env.randomize import randomize_preset

N_ENVS, N_STEPS = 16, 200
SHORT_PATH = ((0.0, 0.0), (0.25, 0.0), (0.4, 0.1))  # [m] short enough to be reached

CASES: dict[str, dict[str, Any]] = {
    "nominal": {"max_episode_steps": 40},
    "all_same_step": {
        "randomize": randomize_preset("all"),
        "autoreset_mode": "SameStep",
        "max_episode_steps": 30,
        "push_length_action": True,
    },
    "all_concave_true": {
        "randomize": randomize_preset("all"),
        "shape": "z_shape",
        "observation": "true",
        "max_episode_steps": 50,
    },
    "discrete_short_path": {
        "randomize": {**randomize_preset("com"), **randomize_preset("actuation")},
        "shape": "triangle",
        "path": SHORT_PATH,
        "action_type": "discrete",
        "n_push_lengths": 3,
        "reward_mode": "path",
        "autoreset_mode": "SameStep",
    },
    "patches_progress": {
        "randomize": {**randomize_preset("patches"), **randomize_preset("floor")},
        "path": SHORT_PATH,
        "reward_mode": "progress",
        "push_length_action": True,
    },
}

# SHA-256 of each case's trajectory (see trajectory_digest), recorded before the model world
# was optimized for speed: every later version must give these bits.
PINNED = {
    "nominal": "92ad27f720821ac487f511630ee447ed22a2a7b991d0a7e21a8510c8f6a8174c",
    "all_same_step": "7a1784e4929e56131b5d2673b00adf7802dc3241f49a4deff012aa285f58f87f",
    "all_concave_true": "e3786ebd15938a277cb35f7ca55e428380592acc5de2b3d73b21543553338361",
    "discrete_short_path": "8a8b0b0c1b99cd13759bd90247d4ea82d9c9cdf3ca658e85138465775184c849",
    "patches_progress": "8ad6ed5403c8c49d9c196e0b6a1dbcd4a9a53f30cf6a2ba469eee6346eab1c8d",
}


def _feed(h: Any, value: Any, name: str) -> None:
    """Hash ``value`` (arrays, nested dicts, object arrays of arrays or None) under ``name``."""
    h.update(name.encode())
    if isinstance(value, dict):
        for key in sorted(value):
            _feed(h, value[key], f"{name}/{key}")
        return
    arr = np.asarray(value)
    if arr.dtype == object:
        for i, v in enumerate(arr.reshape(-1)):
            _feed(h, b"None" if v is None else v, f"{name}[{i}]")
        return
    h.update(f"{arr.dtype.str}{arr.shape}".encode())
    h.update(np.ascontiguousarray(arr).tobytes())


def trajectory_digest(case: dict[str, Any], seed: int = 0) -> str:
    """SHA-256 of everything ``N_STEPS`` steps of ``N_ENVS`` model-world envs return (random
    actions of ``seed``), with a partial reset (``reset_mask``) half-way."""
    envs = gym.make_vec(
        push_env.ENV_ID,
        num_envs=N_ENVS,
        physics="model",
        vectorization_mode="vector_entry_point",
        **case,
    )
    envs.action_space.seed(seed)
    rng = np.random.default_rng(seed)
    h = hashlib.sha256()
    obs, info = envs.reset(seed=seed)
    _feed(h, obs, "obs")
    _feed(h, info, "info")
    for step in range(N_STEPS):
        if step == N_STEPS // 2:
            mask = rng.random(N_ENVS) < 0.5
            obs, info = envs.reset(options={"reset_mask": mask})
            _feed(h, obs, "obs")
            _feed(h, info, "info")
        out = envs.step(envs.action_space.sample())
        for name, value in zip(("obs", "reward", "term", "trunc", "info"), out, strict=True):
            _feed(h, value, name)
    envs.close()
    return h.hexdigest()


@pytest.mark.parametrize("backend", _kernels.BACKENDS)
@pytest.mark.parametrize("name", sorted(CASES))
def test_model_world_trajectory_is_bit_identical(name, backend):
    forget_task_models()  # the tables are built by the disc model: on this backend too
    with _kernels.use_backend(backend):
        assert trajectory_digest(CASES[name]) == PINNED[name]
