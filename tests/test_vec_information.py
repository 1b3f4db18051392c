"""The batched ``belief+spread`` of the model world equals the one-env wrapper's on the same
observations and pushes (the features an agent is evaluated on in pymunk)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import calibrate  # noqa: F401  (registers the model world's push models)
import push_env
from agents.vec_information import SpreadVectorObservation
from agents.wrappers import PlannerInformation, information_env_kwargs
from push_env.randomize import PRESETS


def _venv(n: int, mode: AutoresetMode, **task):
    kw = information_env_kwargs("spread", None, **task)
    return gym.make_vec(
        push_env.ENV_ID,
        num_envs=n,
        vectorization_mode="vector_entry_point",
        physics="model",
        autoreset_mode=mode,
        max_episode_steps=12,
        **kw,
    )


@pytest.mark.parametrize("mode", [AutoresetMode.SAME_STEP, AutoresetMode.NEXT_STEP])
def test_the_batched_spread_is_the_one_env_wrappers(mode):
    n = 3
    inner = _venv(n, mode, randomize=PRESETS["all"])
    venv = SpreadVectorObservation(inner)
    assert venv.single_observation_space.shape[0] == inner.single_observation_space.shape[0] + 3
    one = [PlannerInformation(inner.unwrapped.task) for _ in range(n)]
    obs, _ = venv.reset(seed=5)
    raw = obs[:, :-3]
    for i in range(n):
        np.testing.assert_allclose(obs[i], one[i].start(raw[i]), rtol=1e-6, atol=1e-7)
    rng = np.random.default_rng(0)
    restart = np.zeros(n, bool)
    grew = False
    for _ in range(30):
        actions = rng.uniform(-1, 1, (n, 2)).astype(np.float32)
        obs, _, term, trunc, info = venv.step(actions)
        done = term | trunc
        for i in range(n):
            if restart[i]:  # NEXT_STEP: this step reset env i
                want = one[i].start(obs[i, :-3])
            elif mode == AutoresetMode.SAME_STEP and done[i]:
                final = info["final_obs"][i]
                np.testing.assert_allclose(
                    final, one[i].step(actions[i], final[:-3]), rtol=1e-6, atol=1e-7
                )
                want = one[i].start(obs[i, :-3])
            else:
                want = one[i].step(actions[i], obs[i, :-3])
            np.testing.assert_allclose(obs[i], want, rtol=1e-6, atol=1e-7)
            grew |= bool(np.any(obs[i, -3:] > 1.5))
        restart = done if mode == AutoresetMode.NEXT_STEP else np.zeros(n, bool)
    assert grew  # the particles did spread (the test compares more than the start)


def test_a_planner_with_process_noise_is_refused():
    from agents.base_planner import BasePlanner

    data = BasePlanner.current("robust").to_dict()
    data.pop("digest", None)  # a record of another planner: its digest is computed anew
    data["settings"] = {**data["settings"], "process_noise": [1e-3, 0.0]}
    noisy = BasePlanner.from_dict(data)
    with pytest.raises(ValueError, match="process noise"):
        SpreadVectorObservation(_venv(2, AutoresetMode.SAME_STEP), noisy)
