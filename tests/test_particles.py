"""The particle planner chooses the same pushes, bit for bit: one short episode of ``robust``
(continuous contacts and strokes) and one on discrete contacts and strokes, each pinned in
tests/data/particles_actions.json. Regenerate it only for a deliberate change of the planner:
``PYTHONPATH=. python tests/test_particles.py`` (from the repository root)."""

from __future__ import annotations

import json
from pathlib import Path

import gymnasium as gym
import numpy as np

import push_env
from baselines import registry

PINNED = Path(__file__).resolve().parent / "data" / "particles_actions.json"
# name -> (env keywords beyond robust's, reset seed)
EPISODES = {
    "box-continuous": ({"shape": "box"}, 3),
    "box-discrete-64x4": (
        {"shape": "box", "action_type": "discrete", "n_actions": 64, "n_push_lengths": 4},
        0,
    ),
}


def episode_actions(name: str) -> list:
    """Every action ``robust`` takes in one episode of ``EPISODES[name]``."""
    kwargs, seed = EPISODES[name]
    spec = registry.make("robust")
    env = gym.make(push_env.ENV_ID, **spec.env_kwargs(**kwargs))
    planner = spec.build(env.unwrapped.task)
    obs, _ = env.reset(seed=seed)
    actions, done = [], False
    while not done:
        a, _ = planner.predict(obs, episode_start=np.array([not actions]))
        actions.append(np.asarray(a).tolist())  # float32 and int64 are exact in JSON
        obs, _, terminated, truncated, _ = env.step(a)
        done = terminated or truncated
    env.close()
    return actions


def test_robust_chooses_the_pinned_pushes_bit_for_bit():
    pinned = json.loads(PINNED.read_text())
    assert set(pinned) == set(EPISODES)
    for name, actions in pinned.items():
        got = episode_actions(name)
        assert len(got) == len(actions), (name, len(got), len(actions))
        for k, (a, b) in enumerate(zip(got, actions, strict=True)):
            assert a == b, f"{name}: push {k} is {a}, pinned {b}"


if __name__ == "__main__":
    PINNED.write_text(json.dumps({n: episode_actions(n) for n in EPISODES}, indent=None) + "\n")
